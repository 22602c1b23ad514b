#!/usr/bin/python3
"""Pictures of the catalogue's routes for docs/testing.md: the road network's lanes around the ego's path of a run
of each entry (adas-cosim test --out DIR), the path drawn over them from its start (a dot) to its end (a cross).

    /usr/bin/python3 scenarios/tools/catalogue_pictures.py RESULTS_DIR [--build build] [--out docs/catalogue]

RESULTS_DIR is the --out folder of `adas-cosim test` (RESULTS_DIR/<entry>/adas/results.csv); the nets come from
BUILD/sumo_nets/<net>/<net>.net.xml.
"""
import argparse
import csv
import pathlib
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import gen_catalogue  # noqa: E402


def lanes(net):
    for lane in ET.parse(net).getroot().iter("lane"):
        pts = [tuple(map(float, p.split(",")[:2])) for p in lane.get("shape", "").split()]
        if len(pts) >= 2:
            yield pts


def path_of(results):
    with open(results, newline="") as f:
        r = csv.reader(f)
        h = next(r)
        ix, iy = h.index("vehicle.x"), h.index("vehicle.y")
        return [(float(row[ix]), float(row[iy])) for row in r if row]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", help="the --out folder of adas-cosim test")
    ap.add_argument("--build", default=str(ROOT / "build"), help="the build folder (its sumo_nets/)")
    ap.add_argument("--out", default=str(ROOT / "docs" / "catalogue"), help="where the PNGs go")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for entry, (net, what, _) in gen_catalogue.ENTRIES.items():
        results = pathlib.Path(args.results) / entry / "adas" / "results.csv"
        if not results.exists():
            print(f"{results}: not found, {entry} left out", file=sys.stderr)
            continue
        path = path_of(results)
        xs, ys = [p[0] for p in path], [p[1] for p in path]
        margin = 60.0
        x0, x1, y0, y1 = min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin
        fig, ax = plt.subplots(figsize=(6, 4))
        for pts in lanes(pathlib.Path(args.build) / "sumo_nets" / net / f"{net}.net.xml"):
            if any(x0 <= x <= x1 and y0 <= y <= y1 for x, y in pts):
                ax.plot([p[0] for p in pts], [p[1] for p in pts], color="0.75", linewidth=0.6)
        ax.plot(xs, ys, color="tab:red", linewidth=1.4)
        ax.plot(xs[0], ys[0], "o", color="tab:red")
        ax.plot(xs[-1], ys[-1], "x", color="black")
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.set_title(f"{entry}: {net}", fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        fig.tight_layout()
        fig.savefig(out / f"{entry}.png", dpi=70)
        plt.close(fig)
        print(out / f"{entry}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())

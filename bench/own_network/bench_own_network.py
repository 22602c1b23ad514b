#!/usr/bin/python3
"""Traffic + vehicle + driver on road networks the project did not draw, beside plain `sumo` on the same files
(issue 22; docs/own-network.md "Speed").

For each net (the OSM town of tests/nets, a netgenerate grid) it makes the scenario once with `adas-cosim scenario`
(driver only, random background traffic), then times, best of --repeat rounds:
  sumo     `sumo -c <the scenario's .sumocfg> --end STOP` (the same net and demand, no ego, no coupling);
  cosim    `adas-cosim run <the .ssd> --stop STOP`: SUMO (libsumo, 20 ms steps), the ODE car and the route driver
           coupled at the 2 ms base step, with everything recorded in results.csv.
Writes JSON (every number and the machine) and prints a markdown table: wall seconds, real-time factor (simulated
per wall second) and the cost of the coupling as cosim / sumo.

  bench/own_network/bench_own_network.py [--cosim build/bin/adas-cosim] [--stop 120] [--repeat 3]
                                         [--out bench/results/own_network.json]
"""
import argparse
import datetime
import json
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
NETGENERATE_GRID = ["netgenerate", "--grid", "--grid.number", "5", "--grid.length", "200", "--default.lanenumber", "2",
                    "--tls.guess", "true", "--no-turnarounds", "true", "--offset.disable-normalization", "true"]


def timed(cmd, env):
    """Wall seconds of one run; raises with its output when it fails."""
    t0 = time.perf_counter()
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(" ".join(str(c) for c in cmd) + f"\nexited {r.returncode}\n{r.stdout}\n{r.stderr}")
    return wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cosim", default=str(ROOT / "build" / "bin" / "adas-cosim"))
    ap.add_argument("--stop", type=float, default=120.0, help="simulated seconds per run (default 120)")
    ap.add_argument("--repeat", type=int, default=3, help="rounds; the best is kept (default 3)")
    ap.add_argument("--out", default=str(ROOT / "bench" / "results" / "own_network.json"))
    args = ap.parse_args()
    env = dict(os.environ, SUMO_HOME=os.environ.get("SUMO_HOME", "/usr/share/sumo"))
    results = []
    with tempfile.TemporaryDirectory(prefix="adas-bench-own-") as tmp:
        tmp = pathlib.Path(tmp)
        grid = tmp / "grid.net.xml"
        subprocess.run(NETGENERATE_GRID + ["-o", str(grid)], check=True, capture_output=True, env=env)
        for name, source in [("small_town (OSM)", ["--osm", ROOT / "tests" / "nets" / "small_town.osm"]),
                             ("grid (netgenerate)", ["--net", grid])]:
            out = tmp / name.split()[0]
            subprocess.run([str(c) for c in [args.cosim, "scenario", *source, "--out", out, "-q"]], check=True,
                           env=env, capture_output=True)
            ssd = next(out.glob("*.ssd"))
            cfg = next(out.glob("*.sumocfg"))
            sumo, cosim = [], []
            for _ in range(args.repeat):
                sumo.append(timed(["sumo", "-c", cfg, "--end", args.stop, "--seed", "42", "--no-step-log", "true",
                                   "--step-length", "0.02", "--duration-log.disable", "true"], env))
                cosim.append(timed([args.cosim, "run", ssd, "--stop", args.stop, "-q", "--out", tmp / "run"], env))
            summary = json.loads((tmp / "run" / "summary.json").read_text())
            vehicles = None
            try:
                import csv
                with open(tmp / "run" / "results.csv") as f:
                    rows = list(csv.DictReader(f))
                vehicles = max(int(float(r["traffic.vehicles"])) for r in rows)
            except (OSError, KeyError, ValueError):
                pass
            results.append({"net": name, "stop_s": args.stop, "sumo_wall_s": min(sumo), "cosim_wall_s": min(cosim),
                            "sumo_rounds_s": sumo, "cosim_rounds_s": cosim, "peak_vehicles": vehicles,
                            "cosim_steps": summary.get("steps"),
                            "cosim_over_sumo": min(cosim) / min(sumo)})
    doc = {"benchmark": "own_network", "date": datetime.date.today().isoformat(), "machine": platform.node(),
           "cpus": os.cpu_count(), "results": results}
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"| net | simulated | vehicles (peak) | sumo wall | sumo RTF | co-simulation wall | co-sim RTF | co-sim / sumo |")
    print("|---|---|---|---|---|---|---|---|")
    for r in results:
        print(f"| {r['net']} | {r['stop_s']:.0f} s | {r['peak_vehicles']} | {r['sumo_wall_s']:.2f} s | "
              f"{r['stop_s'] / r['sumo_wall_s']:.0f}× | {r['cosim_wall_s']:.2f} s | "
              f"{r['stop_s'] / r['cosim_wall_s']:.1f}× | {r['cosim_over_sumo']:.1f} |")
    print(f"(JSON: {out})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

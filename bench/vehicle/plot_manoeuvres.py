#!/usr/bin/python3
"""Plots of bench_manoeuvres' JSON for docs/manoeuvres.md: the steady-state yaw-rate gain and radius against the
linear single-track model (car and truck), and the stopping distances.

    /usr/bin/python3 bench/vehicle/plot_manoeuvres.py bench/vehicle/measured_manoeuvres.json [--out docs/img]
"""
import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", help="bench_manoeuvres --out FILE")
    ap.add_argument("--out", default=str(pathlib.Path(__file__).resolve().parents[2] / "docs" / "img"))
    args = ap.parse_args()
    d = json.loads(pathlib.Path(args.json).read_text())
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.6))
    for v, colour in (("car", "tab:blue"), ("truck", "tab:orange")):
        c = d[v]["steady_state_circular"]
        pts = c["points"]
        delta = c["steer_rad"]
        ay = [p["lateral_accel_m_s2"] for p in pts]
        ax1.plot(ay, [p["yaw_rate_rad_s"] / delta for p in pts], "o-", color=colour, label=f"{v}: ODE model")
        ax1.plot(ay, [p["yaw_rate_single_track_rad_s"] / delta for p in pts], "--", color=colour,
                 label=f"{v}: linear single track")
        ax2.plot(ay, [p["radius_m"] for p in pts], "o-", color=colour, label=v)
    for ax in (ax1, ax2):
        ax.axvline(4.0, color="0.5", linewidth=0.8, linestyle=":")
        ax.set_xlabel("lateral acceleration [m/s²]")
        ax.grid(True, linewidth=0.3)
        ax.legend(fontsize=7)
    ax1.set_ylabel("yaw-rate gain r/δ [1/s]")
    ax1.set_title("steady state, constant steer (linear range left of 4 m/s²)", fontsize=9)
    ax2.set_ylabel("radius [m]")
    ax2.set_title("radius at the steer of a 100 m circle", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "manoeuvres_circular.png", dpi=80)
    plt.close(fig)

    # The double lane change: the gates of ISO 3888-1 for the car and its paths, dry and on ice.
    fig, ax = plt.subplots(figsize=(10, 3))
    w = 1.8  # the car preset's width
    for x0, x1, y, width in ((0, 15, 0, 1.1 * w + 0.25), (45, 70, 3.5, w + 1), (95, 125, 0, 1.3 * w + 0.25)):
        for side in (-1, 1):
            ax.plot([x0, x1], [y + side * width / 2] * 2, color="tab:red", linewidth=2)
    for k, colour in (("dry", "tab:blue"), ("ice", "tab:cyan")):
        r = d["car"]["double_lane_change"][k]
        xs = [p[0] for p in r["path_xy_m"]]
        ys = [p[1] for p in r["path_xy_m"]]
        ax.plot(xs, ys, color=colour, label=f"car, {k}: {'passes' if r['passed'] else 'hits a cone'}")
    ax.set_xlim(-5, 130)
    ax.set_ylim(-4, 9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m] (the CG)")
    ax.set_title("double lane change, ISO 3888-1 course, 60 km/h", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(True, linewidth=0.3)
    fig.tight_layout()
    fig.savefig(out / "manoeuvres_lane_change.png", dpi=80)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 3))
    labels, values = [], []
    for v in ("car", "truck"):
        for k in ("dry", "wet"):
            b = d[v]["braking"][k]
            labels.append(f"{v} {k}\nfrom {b['from_m_s'] * 3.6:.0f} km/h")
            values.append(b["stopping_distance_m"])
    ax.bar(labels, values, color=["tab:blue", "tab:cyan", "tab:orange", "gold"])
    ax.axhspan(33, 45, color="0.85", label="passenger cars with ABS, dry, from 100 km/h")
    ax.set_ylabel("stopping distance [m]")
    ax.legend(fontsize=7)
    ax.tick_params(axis="x", labelsize=7)
    fig.tight_layout()
    fig.savefig(out / "manoeuvres_braking.png", dpi=80)
    plt.close(fig)
    print(out / "manoeuvres_circular.png", out / "manoeuvres_lane_change.png", out / "manoeuvres_braking.png")


if __name__ == "__main__":
    main()

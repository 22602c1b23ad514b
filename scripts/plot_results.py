#!/usr/bin/python3
"""Plots every numeric column of RESULTS_DIR/results.csv over time into RESULTS_DIR/plot.png (one panel each)."""
import argparse
import csv
import fnmatch
import math
import pathlib
import sys


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("results_dir", type=pathlib.Path, help="a run's output directory (holds results.csv)")
    ap.add_argument("--max-panels", type=int, default=12, help="plot at most this many columns")
    ap.add_argument("--columns", nargs="+", metavar="GLOB", help="plot only columns matching these patterns, in this order")
    args = ap.parse_args()
    csv_path = args.results_dir / "results.csv"
    if not csv_path.is_file():
        print(f"plot_results: {csv_path} not found (run adas-cosim run ... --out {args.results_dir} first)", file=sys.stderr)
        return 1
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with csv_path.open(newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        print(f"plot_results: {csv_path} has no data rows", file=sys.stderr)
        return 1
    header, data = rows[0], rows[1:]
    t = [float(r[0]) for r in data]
    columns = []
    for i, name in enumerate(header[1:], start=1):
        try:
            columns.append((name, [float(r[i]) for r in data]))
        except ValueError:
            continue  # a String column
    if args.columns:
        columns = [c for pattern in args.columns for c in columns if fnmatch.fnmatchcase(c[0], pattern)]
    columns = columns[: args.max_panels]
    if not columns:
        print("plot_results: no numeric columns", file=sys.stderr)
        return 1
    n = len(columns)
    cols = 1 if n < 4 else 2
    rows_n = math.ceil(n / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(7 * cols, 2.2 * rows_n), sharex=True, squeeze=False)
    for ax, (name, ys) in zip(axes.flat, columns):
        ax.plot(t, ys, linewidth=1.2)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in axes.flat[n:]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(f"{args.results_dir.name}", fontsize=10)
    fig.tight_layout()
    out = args.results_dir / "plot.png"
    fig.savefig(out, dpi=110)
    print(f"plot_results: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Plots every numeric column of RESULTS_DIR/results.csv over time into RESULTS_DIR/plot.png (one panel each).

Importable: read_results() is the one results.csv reader of the scripts (scripts/report.py uses it), plot() draws
the panels of one or several runs overlaid.
"""
import argparse
import csv
import fnmatch
import math
import pathlib
import sys


class ResultsError(Exception):
    """A results directory that cannot be read; the message says which and what to do."""


def read_results(results_dir):
    """RESULTS_DIR/results.csv as (times, [(column name, values)]) of its numeric columns, in file order."""
    csv_path = pathlib.Path(results_dir) / "results.csv"
    if not csv_path.is_file():
        raise ResultsError(f"{csv_path} not found: {results_dir} is not a results directory "
                           f"(make one with: adas-cosim run SYSTEM.ssd --out {results_dir})")
    with csv_path.open(newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2 or not rows[0] or rows[0][0] != "time":
        raise ResultsError(f"{csv_path} has no data rows (did the run fail at the start? see its summary.json)")
    header, data = rows[0], rows[1:]
    data = [r for r in data if len(r) == len(header)]  # a run killed mid-write leaves a short last row
    t = [float(r[0]) for r in data]
    columns = []
    for i, name in enumerate(header[1:], start=1):
        try:
            columns.append((name, [float(r[i]) for r in data]))
        except ValueError:
            continue  # a String column
    return t, columns


# Signals whose values are states (docs/signals.md): their panels are labelled with the states' names.
STATE_NAMES = {
    "tls_state": {0: "none", 1: "green", 2: "yellow", 3: "red"},
    "lka_mode": {0: "off", 1: "keep centre", 2: "avoid departure"},
    "lane_select": {0: "ongoing", 1: "incoming"},
}


def state_names(column):
    """The {value: name} of a column whose variable (any component) is a state signal, else None."""
    return STATE_NAMES.get(column.split(".", 1)[-1])


def select(columns, patterns):
    """The columns matching the glob patterns, in the patterns' order."""
    return [c for pattern in patterns for c in columns if fnmatch.fnmatchcase(c[0], pattern)]


def plot(runs, out, title, max_panels=12):
    """One panel per column name of runs = [(label, times, columns)], the runs overlaid; written to out (PNG).
    Returns each panel's y tick labels by column name (what a reader sees on the axis)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = []
    for _, _, columns in runs:
        names += [n for n, _ in columns if n not in names]
    names = names[:max_panels]
    if not names:
        raise ResultsError("no numeric columns to plot")
    n = len(names)
    cols = 1 if n < 4 else 2
    rows_n = math.ceil(n / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(7 * cols, 2.2 * rows_n), sharex=True, squeeze=False)
    for ax, name in zip(axes.flat, names):
        states = state_names(name)
        for k, (label, t, columns) in enumerate(runs):
            ys = dict(columns).get(name)
            if ys is not None:
                ax.plot(t, ys, linewidth=1.2, color=f"C{k}", label=label if len(runs) > 1 else None,
                        drawstyle="steps-post" if states else "default")
        if states:  # a state's name on its level instead of a bare number
            ax.set_yticks(list(states))
            ax.set_yticklabels(list(states.values()), fontsize=7)
            ax.set_ylim(min(states) - 0.4, max(states) + 0.4)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in axes.flat[n:]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    if len(runs) > 1:
        axes.flat[0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return {name: [t.get_text() for t in ax.get_yticklabels()] for ax, name in zip(axes.flat, names)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results_dir", type=pathlib.Path, help="a run's output directory (holds results.csv)")
    ap.add_argument("--max-panels", type=int, default=12, help="plot at most this many columns")
    ap.add_argument("--columns", nargs="+", metavar="GLOB", help="plot only columns matching these patterns, in this order")
    args = ap.parse_args()
    try:
        t, columns = read_results(args.results_dir)
        if args.columns:
            columns = select(columns, args.columns)
        out = args.results_dir / "plot.png"
        plot([(args.results_dir.name, t, columns)], out, args.results_dir.name, args.max_panels)
    except ResultsError as e:
        print(f"plot_results: {e}", file=sys.stderr)
        return 1
    print(f"plot_results: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

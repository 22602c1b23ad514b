#!/usr/bin/python3
"""Accuracy of a co-simulation run against a reference run of the same scenario and seed (docs/benchmarks.md, e).

Compares results.csv files sample by sample (rows matched by their time):
  - lane position: the lateral offset from the lane centre, (vehicle.lane_d_left - vehicle.lane_d_right) / 2, as the
    RMS and the largest absolute difference over the samples where both runs see both lines;
  - gear trace: how many samples of vehicle.gear differ and the time of the first one.
bench/run uses it for runs at quanta of 100..2000 us against a 10 us-quantum reference; it also works on its own:

    scripts/quantum_accuracy.py REFERENCE/results.csv RUN/results.csv [RUN2/results.csv ...] [--json]
"""
import argparse
import csv
import json
import math
import sys

LEFT, RIGHT, GEAR = "vehicle.lane_d_left", "vehicle.lane_d_right", "vehicle.gear"


def read_columns(path, names):
    """Columns `names` (and "time") of a results.csv as float lists; a missing column is an error naming the file."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            raise ValueError(f"{path}: empty file (expected a results.csv with a header line)")
        wanted = ["time"] + [n for n in names if n != "time"]
        missing = [n for n in wanted if n not in header]
        if missing:
            raise ValueError(f"{path}: no column {', '.join(missing)} (record them with adas-cosim run --record)")
        index = [header.index(n) for n in wanted]
        columns = {n: [] for n in wanted}
        for row in reader:
            if len(row) < len(header):
                continue  # a line cut short by an interrupted run
            for n, i in zip(wanted, index):
                columns[n].append(float(row[i]))
    return columns


def lane_offset(left, right):
    """Lateral offset from the lane centre [m], or None when a line is not seen (the sensor's -1)."""
    if left < 0 or right < 0:
        return None
    return (left - right) / 2


def compare(reference, run):
    """Differences of `run` against `reference` (dicts from read_columns) on the samples both have."""
    ref_at = {round(t * 1e6): i for i, t in enumerate(reference["time"])}
    samples = lane_samples = gear_diff = 0
    sq_sum = 0.0
    worst = 0.0
    first_gear = None
    for j, t in enumerate(run["time"]):
        i = ref_at.get(round(t * 1e6))
        if i is None:
            continue
        samples += 1
        a = lane_offset(reference[LEFT][i], reference[RIGHT][i])
        b = lane_offset(run[LEFT][j], run[RIGHT][j])
        if a is not None and b is not None:
            lane_samples += 1
            d = b - a
            sq_sum += d * d
            worst = max(worst, abs(d))
        if reference[GEAR][i] != run[GEAR][j]:
            gear_diff += 1
            if first_gear is None:
                first_gear = t
    if samples == 0:
        raise ValueError("the runs have no sample time in common (different base steps or start times?)")
    return {
        "samples": samples,
        "lane_samples": lane_samples,
        "lane_rms_m": math.sqrt(sq_sum / lane_samples) if lane_samples else 0.0,
        "lane_max_abs_m": worst,
        "gear_samples_differing": gear_diff,
        "gear_first_difference_s": first_gear,
    }


def compare_files(reference_csv, run_csv):
    """compare() on two results.csv files."""
    names = [LEFT, RIGHT, GEAR]
    return compare(read_columns(reference_csv, names), read_columns(run_csv, names))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("reference", help="results.csv of the reference run")
    parser.add_argument("runs", nargs="+", help="results.csv of the runs to compare")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a markdown table")
    args = parser.parse_args(argv)
    try:
        results = [dict(run=r, **compare_files(args.reference, r)) for r in args.runs]
    except (OSError, ValueError) as e:
        print(f"quantum_accuracy: {e}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(results, indent=2))
        return 0
    print("| run | samples | lane position RMS diff [m] | max diff [m] | gear samples differing | first gear difference [s] |")
    print("|---|---|---|---|---|---|")
    for r in results:
        first = "none" if r["gear_first_difference_s"] is None else f"{r['gear_first_difference_s']:.3f}"
        print(f"| {r['run']} | {r['samples']} | {r['lane_rms_m']:.5f} | {r['lane_max_abs_m']:.5f} | "
              f"{r['gear_samples_differing']} | {first} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

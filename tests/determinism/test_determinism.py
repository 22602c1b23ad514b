#!/usr/bin/python3
"""Determinism of the default scenario (scenarios/city_scd.ssd: SUMO traffic, the ODE car, the driver model and the
SCD firmware on two vECUs): the same inputs give bit-identical results whatever the number of master threads
(adas-cosim run --threads) and VP host threads (vp.threads), and when a run is repeated. Every run's results.csv,
CAN trace (can0.log), drive log and OSEK task traces must be byte for byte those of the first run; summary.json
and vp_stats.json must show that the thread counts really differed (docs/failure.md "Determinism").

    test_determinism.py --cosim BIN --fmu-dir DIR --firmware-dir DIR [--stop 5] [--runs 1x1,2x2,2x2,1x2,2x1]

A run is MASTERxVP threads. CTest runs 5 s of the scenario; scripts/determinism.sh the full 60 s.
"""
import argparse
import hashlib
import json
import pathlib
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "support"))
from scenario_build import add_build_options, run_cosim, scd_platform_for_build, scenario_for_build  # noqa: E402

COMPARED = ["results.csv", "can0.log", "drive.log", "scd_ecu1.trace.csv", "scd_ecu2.trace.csv"]


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest() if path.exists() else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_build_options(ap)
    ap.add_argument("--stop", type=float, default=5.0, help="simulated seconds (the scenario has 60)")
    ap.add_argument("--runs", default="1x1,2x2,2x2,1x2,2x1", help="MASTERxVP thread counts, the first is the reference")
    ap.add_argument("--keep", help="keep the runs in this directory instead of a temporary one")
    args = ap.parse_args()
    runs = [tuple(int(n) for n in r.split("x")) for r in args.runs.split(",")]

    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(args.keep) if args.keep else pathlib.Path(tmp)
        tmp.mkdir(parents=True, exist_ok=True)
        ssd = scenario_for_build("city_scd", args.fmu_dir, tmp)
        failures = []
        reference = None
        for i, (master, vp) in enumerate(runs):
            out = tmp / f"run{i}_{master}x{vp}"
            out.mkdir(parents=True, exist_ok=True)
            # the SCD platform with this build's firmware and its task traces in this run's directory
            platform = scd_platform_for_build(args.firmware_dir, out, out / "platform.json")
            cmd = [args.cosim, "run", ssd, "--stop", args.stop, "-q", "--out", out,
                   "--threads", master, "--record-drive", out / "drive.log",
                   "--param", f"vp.platform={platform}", "--param", f"vp.threads={vp}",
                   "--param", f"vp.can_trace={out / 'can0.log'}", "--param", f"vp.stats_file={out / 'vp_stats.json'}"]
            t0 = time.monotonic()
            if not run_cosim(cmd):
                return 1
            wall = time.monotonic() - t0
            summary = json.loads((out / "summary.json").read_text())
            stats = json.loads((out / "vp_stats.json").read_text())
            digests = {name: digest(out / name) for name in COMPARED}
            print(f"run {i}: master {summary['threads']} thread(s), VP {stats['threads']} thread(s) "
                  f"({stats['strategy']}), {summary['steps']} steps, {wall:.1f} s wall, "
                  f"results.csv {digests['results.csv'][:16]}")
            if summary["status"] != "ok" or summary["threads"] != master or stats["threads"] != vp:
                failures.append(f"run {i}: status {summary['status']}, master threads {summary['threads']} "
                                f"(wanted {master}), VP threads {stats['threads']} (wanted {vp})")
            if reference is None:
                reference = (out, digests)
                for name, d in digests.items():
                    if d is None:
                        failures.append(f"run {i}: no {name}")
                if summary["steps"] != round(args.stop / summary["base_step_s"]):
                    failures.append(f"run {i}: {summary['steps']} steps for {args.stop} s")
                continue
            for name, d in digests.items():
                if d != reference[1][name]:
                    first = first_difference(reference[0] / name, out / name)
                    failures.append(f"run {i} ({master}x{vp}): {name} differs from run 0's; {first}")
        for f in failures:
            print("FAIL  " + f)
        if not failures:
            print(f"ok    {len(runs)} runs of {args.stop} s bit-identical: " + ", ".join(COMPARED))
        return 1 if failures else 0


def first_difference(a, b):
    la, lb = a.read_text().splitlines(), b.read_text().splitlines()
    for n, (x, y) in enumerate(zip(la, lb)):
        if x != y:
            return f"first at line {n + 1}:\n  {x[:200]}\n  {y[:200]}"
    return f"{len(la)} lines against {len(lb)}"


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""A stock scenario driven to the end of its route (docs/traffic.md, "The end of the route"): adas-cosim runs
scenarios/<name>.ssd with this build's FMUs (and firmware) for --stop seconds, then scripts/drive_metrics.py says
what happened. The run must end ok, without an ego collision, never off the road, and, with --route-end, with the
ego standing before the end of its route (the driver stops there and stays whatever --stop says).

    test_route_end.py --cosim BIN --fmu-dir DIR --firmware-dir DIR --scenario city_scd --stop 600 [--route-end]
                      [--param COMPONENT.NAME=VALUE ...]

The long CTest set (label long, scripts/test.sh --long) runs every stock scenario with a vehicle for 600 s; the
short forms start near the end of the route.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "support"))
from scenario_build import ROOT, add_build_options, check, run_cosim, sc_platform_for_build, scenario_for_build  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_build_options(ap)
    ap.add_argument("--scenario", required=True, help="a scenario of scenarios/, without .ssd")
    ap.add_argument("--stop", type=float, required=True, help="simulated seconds")
    ap.add_argument("--param", action="append", default=[], help="passed on to adas-cosim run --param")
    ap.add_argument("--route-end", action="store_true",
                    help="the ego must end the run standing before the end of its route")
    ap.add_argument("--flat", action="store_true", help="no road network (flat ground): no on-the-road check")
    ap.add_argument("--vehicle", default="vehicle", help="the ego's component (the scripted ego's: ego)")
    ap.add_argument("--keep", help="copy the results directory here (to look at it afterwards)")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        ssd = scenario_for_build(args.scenario, args.fmu_dir, tmp)
        out = pathlib.Path(args.keep) if args.keep else tmp / "out"
        cmd = [args.cosim, "run", ssd, "--stop", args.stop, "-q", "--out", out]
        sc = re.search(r'name="platform"><ssv:String value="ecu_apps/sc/(\w+)/platform.json"', ssd.read_text())
        if sc:  # the SC firmware of this build, its task traces in tmp
            platform = sc_platform_for_build(sc.group(1), args.firmware_dir, tmp, tmp / "platform.json")
            cmd += ["--param", f"vp.platform={platform}"]
        for p in args.param:
            cmd += ["--param", p]
        if not run_cosim(cmd):
            return 1
        r = subprocess.run([sys.executable, str(ROOT / "scripts" / "drive_metrics.py"), str(out),
                            "--vehicle", args.vehicle],
                           capture_output=True, text=True)
        print(r.stdout, r.stderr)
        if r.returncode != 0:
            return 1
        m = json.loads((out / "metrics.json").read_text())
        e, run = m["ego"], m["run"]
        failures = []
        check(run["status"] == "ok", f"the run ended {run['status']}", failures)
        check(abs(m["simulated_s"] - args.stop) < 0.05, f"{m['simulated_s']:.2f} of {args.stop} s simulated", failures)
        check(e.get("collisions") in (0, None), f"ego collisions: {e.get('collisions')}", failures)
        if not args.flat:
            check(e.get("off_road_time_s", 0.0) == 0.0,
                  f"never off the road (off at {e.get('off_road_starts_s', [])[:5]} s)", failures)
        if args.route_end:
            check(e.get("stopped_at_route_end") is True,
                  f"standing before the end of the route at the end: {e.get('route_left_end_m')} m left "
                  f"since {e.get('route_end_stop_time_s')} s", failures)
            check(e.get("route_left_min_m") is not None and e["route_left_min_m"] > 0,
                  f"never at or past the end (least left {e.get('route_left_min_m')} m)", failures)
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""scenarios/city_stress_scd.ssd end to end, short: adas-cosim runs a few seconds of it (at a lower traffic scale
than the full stress, to stay quick) with this build's FMUs and SCD firmware, then scripts/drive_metrics.py writes
metrics.json, whose values must be those of a real drive in real traffic (docs/stress.md).

    test_city_stress_scd.py --cosim BIN --fmu-dir DIR --firmware-dir DIR [--stop 8] [--scale 0.3]
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "support"))
from scenario_build import ROOT, add_build_options, check, run_cosim, scd_platform_for_build, scenario_for_build  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_build_options(ap)
    ap.add_argument("--stop", type=float, default=8.0, help="simulated seconds")
    ap.add_argument("--scale", type=float, default=0.3, help="traffic.scale (the scenario has 1)")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        # the scenario and the SCD platform pointing at this build's FMUs and firmware, the task traces in tmp
        ssd = scenario_for_build("city_stress_scd", args.fmu_dir, tmp)
        platform = scd_platform_for_build(args.firmware_dir, tmp, tmp / "scd_platform.json")
        out = tmp / "out"
        cmd = [args.cosim, "run", ssd, "--stop", args.stop, "-q", "--out", out,
               "--param", f"traffic.scale={args.scale}", "--param", f"vp.platform={platform}"]
        if not run_cosim(cmd):
            return 1
        r = subprocess.run([sys.executable, str(ROOT / "scripts" / "drive_metrics.py"), str(out)],
                           capture_output=True, text=True)
        print(r.stdout, r.stderr)
        if r.returncode != 0:
            return 1
        m = json.loads((out / "metrics.json").read_text())
        e, t, run = m["ego"], m["traffic"], m["run"]
        failures = []
        check((out / "metrics.md").exists(), "metrics.md written", failures)
        check(run["status"] == "ok", "the run ended ok", failures)
        check(abs(m["simulated_s"] - args.stop) < 1e-6, f"{args.stop} s simulated", failures)
        # the stress demand is 5000 vehicles in the city: a fraction `scale` of it at least
        check(t["peak_vehicles"] > 0.8 * 4600 * args.scale, f"peak vehicles {t['peak_vehicles']}", failures)
        check(t["peak_vehicles"] < 1.3 * 5000 * args.scale, "not more than the demand", failures)
        check(0 < t["mean_vehicles"] <= t["peak_vehicles"], "mean vehicles between 0 and the peak", failures)
        check(1.0 < t["mean_speed_m_s"] < 50 / 3.6 * 1.3, f"city speeds: {t['mean_speed_m_s']:.2f} m/s", failures)
        check(t["teleports"] >= 0 and t["collisions"] >= 0, "teleports and collisions counted", failures)
        check(e["collisions"] == 0, "the ego did not collide", failures)
        check(e["red_light_violations"] == 0, "the driver model stopped at red", failures)
        check(e["min_gap_m"] is None or e["min_gap_m"] >= 0, "the min gap is a gap", failures)
        check(e["lane_departures"] >= 0 and e["lane_departure_time_s"] <= args.stop, "departures counted", failures)
        check(e["distance_m"] > 10, f"the ego drove {e['distance_m']:.0f} m", failures)
        check(e["max_speed_m_s"] < 50 / 3.6 * 1.15, "within the speed limit", failures)
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

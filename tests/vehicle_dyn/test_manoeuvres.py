#!/usr/bin/python3
"""The vehicle against standard manoeuvres (docs/manoeuvres.md), from bench_manoeuvres' JSON: in the linear range
the steady-state yaw-rate and lateral-acceleration gains agree with the linear single-track model within 10 %; the
car passes the ISO 3888-1 double lane change at 60 km/h dry and loses it on ice; braking stops, later on the wet.

    /usr/bin/python3 tests/vehicle_dyn/test_manoeuvres.py --bench build/bin/bench_manoeuvres [-v]
"""
import argparse
import json
import subprocess
import sys
import unittest

BENCH = None


class Manoeuvres(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        r = subprocess.run([BENCH], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        cls.d = json.loads(r.stdout)

    def test_steady_state_gains_match_the_single_track_model_in_the_linear_range(self):
        for v in ("car", "truck"):
            c = self.d[v]["steady_state_circular"]
            self.assertLess(c["max_yaw_rate_gain_error_linear"], 0.10, v)
            self.assertLess(c["max_lateral_accel_gain_error_linear"], 0.10, v)
            linear = [p for p in c["points"] if p["lateral_accel_m_s2"] <= 4.0]
            self.assertGreaterEqual(len(linear), 5, v)
            # Beyond the linear range the tyres saturate: the car's radius grows (understeer grows with load).
        car = self.d["car"]["steady_state_circular"]["points"]
        self.assertGreater(car[-1]["radius_m"], car[0]["radius_m"] * 1.1)

    def test_double_lane_change_dry_passes_ice_loses_grip(self):
        dlc = self.d["car"]["double_lane_change"]
        self.assertTrue(dlc["dry"]["passed"], dlc["dry"])
        self.assertFalse(dlc["ice"]["passed"], dlc["ice"])
        self.assertLess(dlc["ice"]["worst_margin_m"], -1.0, "on ice the car leaves the course by metres")

    def test_braking_dry_and_wet(self):
        for v in ("car", "truck"):
            b = self.d[v]["braking"]
            self.assertGreater(b["wet"]["stopping_distance_m"], b["dry"]["stopping_distance_m"] * 1.2, v)
            # locked wheels (no ABS) slide at ≈ 0.78 of the peak friction: between μ_slide·g and μ_peak·g
            self.assertLess(b["dry"]["mean_deceleration_m_s2"], 9.81, v)
        self.assertGreater(self.d["car"]["braking"]["dry"]["mean_deceleration_m_s2"], 6.0)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", required=True)
    args, rest = ap.parse_known_args()
    BENCH = args.bench
    unittest.main(argv=[sys.argv[0]] + rest)

#!/usr/bin/python3
"""The ADAS metrics and criteria of scripts/drive_metrics.py (docs/testing.md) on synthetic runs written here, so
every number is known: the lane offset and the time to line crossing of a car drifting at a known lateral speed,
lateral jerk, gears and shifts, the time gap, OSEK deadline misses from a synthetic task trace, the CAN load from
vp_stats.json, the comparison with a reference run, and criteria files (groups, skipping, errors with file:line).

    /usr/bin/python3 tests/testing/test_adas_metrics.py [-v]
"""
import csv
import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "drive_metrics.py"
sys.path.insert(0, str(ROOT / "scripts"))
import adas_metrics  # noqa: E402
import drive_metrics  # noqa: E402
import task_trace  # noqa: E402

COLUMNS = ["time", "vehicle.speed", "vehicle.lane_d_left", "vehicle.lane_d_right", "vehicle.accel_lat",
           "vehicle.gear", "vehicle.engine_rpm", "vehicle.clutch_released", "vehicle.lane_index",
           "traffic.leader_gap", "adas.steer_adas", "adas.adas_steer_active", "driver.steer_driver"]
DT = 0.01


def drive(k, drift=0.1, offset_delay=0.0, gear_shift=1.0):
    """Row k of a 20 s drive at 20 m/s in a 3.5 m lane: centred until 5 s, then drifting left at `drift` m/s for
    5 s (offset 0.5 m at 10 s), then holding; lateral acceleration a ramp 0 → 2 m/s² over 1 s at 12 s (jerk 2);
    gears 1 2 3 4 3 2 changing every `gear_shift`·3 s; a leader 30 m ahead (time gap 1.5 s)."""
    t = round(k * DT, 10)
    off = 0.0 if t < 5 + offset_delay else min(drift * (t - 5 - offset_delay), 0.5)
    accel = 0.0 if t < 12 else min(2.0 * (t - 12), 2.0)
    gear = [1, 2, 3, 4, 3, 2][min(int(t / (3 * gear_shift)), 5)]
    return [t, 20.0, 1.75 - off, 1.75 + off, accel, gear, 2000 + 100 * gear, "true", 0, 30.0,
            0.01 if t >= 5 else 0.0, "true", 0.0]


def write_run(d, rows, columns=COLUMNS):
    d = pathlib.Path(d)
    d.mkdir(parents=True, exist_ok=True)
    with open(d / "results.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerows(rows)
    return d


class LaneAndTransmission(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = write_run(pathlib.Path(cls.tmp.name) / "run", [drive(k) for k in range(2001)])
        cls.m = drive_metrics.metrics(cls.dir)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_offset_and_time_to_line_crossing(self):
        lane = self.m["lane"]
        self.assertAlmostEqual(lane["max_abs_offset_m"], 0.5, places=9)
        # Drifting left at 0.1 m/s: the car's side (0.9 m from the measuring point) reaches the left line when
        # d_left = 0.9; the least time is at the end of the drift, d_left = 1.25: 0.35 m / 0.1 m/s.
        self.assertAlmostEqual(lane["min_ttlc_s"], 3.5, delta=0.06)
        self.assertAlmostEqual(lane["min_ttlc_time_s"], 10.0, delta=0.06)

    def test_lateral_jerk_and_steering(self):
        lane = self.m["lane"]
        self.assertAlmostEqual(lane["max_abs_lateral_jerk_m_s3"], 2.0, delta=1e-6)
        self.assertAlmostEqual(lane["max_abs_lateral_accel_m_s2"], 2.0)
        self.assertAlmostEqual(lane["lka_max_abs_steer_rad"], 0.01)
        self.assertAlmostEqual(lane["lka_steering_fraction"], 0.75, delta=0.001)
        self.assertAlmostEqual(lane["lka_active_fraction"], 1.0)
        self.assertEqual(lane["lane_index_changes"], 0)

    def test_gears_and_engine_speed(self):
        tr = self.m["transmission"]
        self.assertEqual(tr["gear_sequence"], [1, 2, 3, 4, 3, 2])
        self.assertEqual((tr["upshifts"], tr["downshifts"], tr["shifts"]), (3, 2, 5))
        self.assertEqual(tr["max_gear"], 4)
        self.assertEqual(tr["min_gear_after_max"], 2)
        self.assertEqual(tr["max_engine_rpm"], 2400)

    def test_time_gap(self):
        self.assertAlmostEqual(self.m["ego"]["min_time_gap_s"], 1.5)

    def test_no_firmware_without_traces(self):
        self.assertNotIn("firmware", self.m)


class Firmware(unittest.TestCase):
    def test_deadline_misses_from_the_alarm_period_and_can_load(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = write_run(pathlib.Path(tmp) / "run", [drive(k) for k in range(11)])
            # Task 1 activated every 2 ms by its alarm: responses 0.5, 2.5 (a miss), 0.5 ms; task 0 waits (no jobs).
            recs = []
            for n, resp in enumerate([500_000, 2_500_000, 500_000]):
                a = n * 2_000_000 if n < 2 else 6_000_000
                recs += [(a, (task_trace.ACTIVATE << 24) | 1), (a, (task_trace.RUN << 24) | 1),
                         (a + resp, (task_trace.TERMINATE << 24) | 1)]
            with open(d / "ecu.trace.csv", "w") as f:
                f.write("time_ns,value\n")
                for t, v in sorted(recs, key=lambda r: r[0]):
                    f.write(f"{t},{v}\n")
            (d / "ecu.names.json").write_text(json.dumps({
                "tasks": [{"id": 0, "name": "Rx"}, {"id": 1, "name": "LKA"}], "isrs": [],
                "alarms": [{"action": "ACTIVATETASK", "task": "LKA", "period_ns": 2_000_000, "name": "A"}]}))
            (d / "vp_stats.json").write_text(json.dumps({"can": {"bus": "can0", "load": 0.42}, "vecus": [{"name": "ecu"}]}))
            fw = drive_metrics.metrics(d)["firmware"]
            self.assertEqual(fw["deadline_misses"], 1)
            self.assertEqual(fw["jobs"], 3)
            lka = [t for t in fw["tasks"] if t["task"] == "LKA"][0]
            self.assertEqual((lka["deadline_ns"], lka["max_response_ns"]), (2_000_000, 2_500_000))
            self.assertAlmostEqual(fw["can_load_max"], 0.42)

    def test_without_an_alarm_a_job_misses_when_it_ends_after_the_next_activation(self):
        tk = task_trace.Task("t")
        tk.activations = [0, 10, 20]
        tk.jobs = [(0, 5), (10, 25), (20, 22)]
        self.assertEqual(tk.deadline_misses(), 1)


class Compare(unittest.TestCase):
    def test_differences_to_a_reference_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            ref = write_run(pathlib.Path(tmp) / "ref", [drive(k) for k in range(2001)])
            # The same drive with the drift 1 s later and gears changing 10 % later.
            run = write_run(pathlib.Path(tmp) / "run", [drive(k, offset_delay=1.0, gear_shift=1.1) for k in range(2001)])
            c = drive_metrics.metrics(run, reference=ref)["compare"]
            self.assertAlmostEqual(c["max_lane_offset_diff_m"], 0.1, places=6)  # 1 s × 0.1 m/s
            # gears differ from 3 s·k to 3.3 s·k for k = 1..5: 0.3+0.6+0.9+1.2+1.5 s
            self.assertAlmostEqual(c["gear_mismatch_s"], 4.5, delta=0.05)
            self.assertAlmostEqual(c["max_speed_diff_m_s"], 0.0)


class Criteria(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self.tmp.name)
        self.run = write_run(self.root / "run", [drive(k) for k in range(2001)])

    def tearDown(self):
        self.tmp.cleanup()

    def criteria(self, text):
        p = self.root / "criteria.txt"
        p.write_text(text)
        return p

    def test_groups_pass_fail_and_skip(self):
        p = self.criteria("# a comment\n[lane keeping]\nmax_lane_offset <= 0.6  # m\nmin_ttlc >= 4\n\n"
                          "[firmware]\ndeadline_misses == 0\n[compare]\nlane_offset_diff <= 0.1\n")
        r = subprocess.run([sys.executable, str(SCRIPT), str(self.run), "--criteria", str(p)], capture_output=True,
                           text=True)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn(f"{p}:4: [lane keeping] failed: min_ttlc = ", r.stderr)
        crit = json.loads((self.run / "metrics.json").read_text())["criteria"]
        self.assertEqual([(c["group"], c["line"], c["status"]) for c in crit],
                         [("lane keeping", 3, "pass"), ("lane keeping", 4, "fail"), ("firmware", 7, "skipped"),
                          ("compare", 9, "skipped")])
        self.assertIn("| lane keeping | `min_ttlc >= 4` | **FAIL**", (self.run / "metrics.md").read_text())

    def test_all_passing_exits_0_and_plots_only_failures(self):
        p = self.criteria("[transmission]\nmax_gear >= 4\nshifts == 5\n")
        r = subprocess.run([sys.executable, str(SCRIPT), str(self.run), "--criteria", str(p), "--plots",
                            str(self.run / "criteria")], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse((self.run / "criteria").exists())

    def test_errors_name_the_file_and_line(self):
        cases = {"max_gear >= 4\n": ":1: 'max_gear >= 4' comes before the first [group] line",
                 "[a]\nmax_geer >= 4\n": ":2: 'max_geer >= 4': no metric max_geer",
                 "[a]\n\nmax_gear\n": ":3: 'max_gear': max_gear is a number: give a threshold",
                 "[a\nmax_gear >= 1\n": ":1: '[a': a group is '[name]'",
                 "# nothing\n": ": no criteria"}
        for text, message in cases.items():
            p = self.criteria(text)
            r = subprocess.run([sys.executable, str(SCRIPT), "--criteria", str(p), "--validate"], capture_output=True,
                               text=True)
            self.assertNotEqual(r.returncode, 0, text)
            self.assertIn(str(p) + message, r.stderr, text)
        p = self.criteria("[a]\nmax_gear >= 4\n[b]\nshifts <= 9\n")
        r = subprocess.run([sys.executable, str(SCRIPT), "--criteria", str(p), "--validate"], capture_output=True,
                           text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 criteria in 2 groups", r.stdout)


if __name__ == "__main__":
    unittest.main()

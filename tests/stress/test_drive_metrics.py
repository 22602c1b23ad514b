#!/usr/bin/python3
"""scripts/drive_metrics.py on a small synthetic results.csv written here: 20 s at 0.1 s with known gap minima, one
lane departure, three stop-line crossings (green, red, yellow), an ego collision and known traffic counts, so every
number of the report is known exactly; and smaller runs for the route (completed or not), the offset from the path,
its oscillation (growing or not) and --check.

    /usr/bin/python3 tests/stress/test_drive_metrics.py [-v]
"""
import csv
import json
import math
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "drive_metrics.py"
sys.path.insert(0, str(ROOT / "scripts"))
import drive_metrics  # noqa: E402

COLUMNS = ["time", "traffic.leader_gap", "traffic.tls_state", "traffic.tls_dist", "traffic.vehicles",
           "traffic.collisions", "traffic.teleports", "traffic.mean_speed", "traffic.ego_collisions",
           "vehicle.x", "vehicle.y", "vehicle.speed", "vehicle.lane_d_left", "vehicle.lane_d_right",
           "vehicle.on_road"]
ROWS = 201  # t = 0, 0.1, ... 20.0; each row stands for 0.1 s


def row(k):
    t = round(0.1 * k, 10)
    # leader: none before 2 s; 10 m, except 1.9 1.6 1.25 1.6 1.9 at 4.8 .. 5.2 s; a -1 (none) at 7 s in between
    gap = -1.0 if k < 20 else 10.0
    if 48 <= k <= 52:
        gap = [1.9, 1.6, 1.25, 1.6, 1.9][k - 48]
    if k == 70:
        gap = -1.0
    # the lane: centred (1.5 m to each line), a departure to the left 10.0 .. 10.9 s (1 s), lines not seen
    # 15.0 .. 15.4 s (no departure)
    d_left = d_right = 1.5
    if 100 <= k <= 109:
        d_left, d_right = 0.5, 2.5
    if 150 <= k <= 154:
        d_left = d_right = -1.0
    # lights: the first light approached, waited at (1 m, red, wobbling) and passed at green at 3.0 s; the next one (200 m)
    # crossed at red at 6.0 s; a light 60 m ahead that is no longer ahead at 10 s (no crossing: too far);
    # a light crossed at yellow at 12.0 s
    if k < 20:
        dist, state = 30 - 1.45 * k, 3
    elif k < 30:
        dist, state = 1.0 + 0.002 * (k % 2), 3 if k < 28 else 1  # standing, the distance wobbles by millimetres
    elif k < 60:
        dist, state = (200.0 - (k - 30) * 6.6, 1) if k < 55 else (2.0, 3)
    elif k < 80:
        dist, state = -1.0, 0
    elif k < 100:
        dist, state = 60.0, 3
    elif k < 120:
        dist, state = 10 - 0.5 * (k - 100), 1 if k < 115 else 2
    else:
        dist, state = -1.0, 0
    vehicles = 0 if k == 0 else 100 if k <= 100 else 300
    mean_speed = 0.0 if k == 0 else 10.0 if k <= 100 else 4.0
    return [t, gap, state, dist, vehicles, min(k // 50, 3), min(k // 80, 2), mean_speed, 1 if t >= 12 else 0,
            float(k), 0.0, 10.0, d_left, d_right, "true"]


def write_run(directory, columns=COLUMNS, summary=True):
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / "results.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for k in range(ROWS):
            full = dict(zip(COLUMNS, row(k)))
            w.writerow([full[c] for c in columns])
    if summary:
        (directory / "summary.json").write_text(json.dumps(
            {"system": "synthetic", "status": "ok", "simulated_s": 20.0, "wall_s": 40.0, "real_time_factor": 2.0,
             "steps": 200, "threads": 2}))


def write_csv(directory, columns, rows):
    """A results.csv of the given columns and rows in directory (made when missing)."""
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / "results.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerows(rows)


class DriveMetrics(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = pathlib.Path(self.tmp.name) / "run"
        write_run(self.dir)

    def tearDown(self):
        self.tmp.cleanup()

    def run_script(self, *args):
        r = subprocess.run([sys.executable, str(SCRIPT), str(self.dir), *args], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        return r

    def test_the_ego_metrics_are_exact(self):
        self.run_script()
        m = json.loads((self.dir / "metrics.json").read_text())
        e = m["ego"]
        self.assertEqual(m["rows"], ROWS)
        self.assertAlmostEqual(m["simulated_s"], 20.0)
        self.assertEqual(e["min_gap_m"], 1.25)              # -1 (none) is not a gap
        self.assertAlmostEqual(e["min_gap_time_s"], 5.0)
        self.assertAlmostEqual(e["time_gap_below_threshold_s"], 0.5)  # 5 rows of 0.1 s below 2 m
        self.assertEqual(e["lane_departures"], 1)           # lines not seen are no departure
        self.assertAlmostEqual(e["lane_departure_time_s"], 1.0)
        self.assertEqual(len(e["lane_departure_starts_s"]), 1)
        self.assertAlmostEqual(e["lane_departure_starts_s"][0], 10.0)
        self.assertEqual(e["stop_lines_crossed"], 3)        # green, red, yellow; the far light dropped is none
        self.assertEqual(e["red_light_violations"], 1)      # waiting at red and leaving at green is none
        self.assertAlmostEqual(e["red_light_violation_times_s"][0], 6.0)
        self.assertEqual(e["yellow_crossings"], 1)
        self.assertEqual(e["collisions"], 1)
        self.assertAlmostEqual(e["distance_m"], 200.0)
        self.assertAlmostEqual(e["mean_speed_m_s"], 10.0)
        self.assertEqual(e["off_road_time_s"], 0.0)
        self.assertEqual(e["on_road_fraction"], 1.0)
        self.assertNotIn("stopped_at_route_end", e)         # no traffic.route_left column
        self.assertNotIn("route", m)                        # no driver.route_* columns

    def test_the_traffic_metrics_are_exact(self):
        self.run_script()
        t = json.loads((self.dir / "metrics.json").read_text())["traffic"]
        self.assertEqual(t["teleports"], 2)
        self.assertEqual(t["collisions"], 3)
        self.assertEqual(t["peak_vehicles"], 300)
        self.assertAlmostEqual(t["peak_vehicles_time_s"], 10.1)
        self.assertAlmostEqual(t["mean_vehicles"], 200.0)   # from the first traffic step on: 100 rows each
        # weighted by vehicles: (100·10 + 300·4) / 400
        self.assertAlmostEqual(t["mean_speed_m_s"], 5.5)

    def test_the_run_comes_from_summary_json_and_the_markdown_names_it(self):
        r = self.run_script()
        m = json.loads((self.dir / "metrics.json").read_text())
        self.assertEqual(m["run"]["real_time_factor"], 2.0)
        self.assertEqual(m["run"]["status"], "ok")
        md = (self.dir / "metrics.md").read_text()
        self.assertEqual(md, r.stdout)
        self.assertIn("# Drive metrics: synthetic", md)
        self.assertIn("| red-light violations | 1 (at 6.0 s) |", md)
        self.assertIn("| lane departures (a line nearer than 0.90 m) | 1, 1.00 s in total |", md)
        self.assertIn("| background vehicles, peak | 300 (at 10.1 s) |", md)

    def test_other_output_files(self):
        out = pathlib.Path(self.tmp.name)
        self.run_script("--json", str(out / "m.json"), "--md", str(out / "m.md"))
        self.assertTrue((out / "m.json").exists())
        self.assertTrue((out / "m.md").exists())
        self.assertFalse((self.dir / "metrics.json").exists())

    def test_thresholds_are_options(self):
        m = drive_metrics.metrics(self.dir, gap_threshold=1.7, half_width=0.4, stop_line_window=0.9)
        self.assertAlmostEqual(m["ego"]["time_gap_below_threshold_s"], 0.3)  # 1.6 1.25 1.6
        self.assertEqual(m["ego"]["lane_departures"], 0)     # 0.5 m from the line is not nearer than 0.4 m
        self.assertEqual(m["ego"]["stop_lines_crossed"], 1)  # only the yellow one came within 0.9 m

    def test_a_run_without_the_newer_traffic_outputs(self):
        old = [c for c in COLUMNS if c not in ("traffic.mean_speed", "traffic.ego_collisions")]
        d = pathlib.Path(self.tmp.name) / "old"
        write_run(d, old, summary=False)
        m = drive_metrics.metrics(d)
        self.assertIsNone(m["ego"]["collisions"])
        self.assertNotIn("mean_speed_m_s", m["traffic"])
        self.assertNotIn("run", m)
        self.assertEqual(m["ego"]["red_light_violations"], 1)
        self.assertIn("| collisions of the ego | – |", drive_metrics.markdown(m))

    def test_off_the_road_and_the_end_of_the_route(self):
        # 10 s at 0.1 s: off the road 2.0 .. 2.4 s; route_left unknown at first, 60 m at 1 s, closing at 0.8 m a row to
        # 4 m at 8 s, then standing there; the run that stops driving at 9.5 s ends 4 m before the end, not standing
        d = pathlib.Path(self.tmp.name) / "end"
        d.mkdir()

        def write(rows):
            with open(d / "results.csv", "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["time", "traffic.route_left", "vehicle.speed", "vehicle.on_road"])
                w.writerows(rows)

        def row_at(k, moving_to=80):
            left = -1.0 if k < 10 or k == 90 else max(60.0 - 0.8 * (k - 10), 4.0)  # 9.0 s: a step unknown
            speed = 8.0 if k < moving_to else 0.0
            return [round(0.1 * k, 10), left, speed, "false" if 20 <= k <= 24 else "true"]

        write([row_at(k) for k in range(101)])
        e = drive_metrics.metrics(d)["ego"]
        self.assertAlmostEqual(e["off_road_time_s"], 0.5)
        self.assertAlmostEqual(e["on_road_fraction"], 9.6 / 10.1)  # 101 rows of 0.1 s, 5 of them off the road
        self.assertEqual(len(e["off_road_starts_s"]), 1)
        self.assertAlmostEqual(e["off_road_starts_s"][0], 2.0)
        self.assertAlmostEqual(e["route_left_min_m"], 4.0)   # -1 is not a distance
        self.assertAlmostEqual(e["route_left_end_m"], 4.0)
        self.assertTrue(e["stopped_at_route_end"])
        self.assertAlmostEqual(e["route_end_stop_time_s"], 8.0)  # the unknown step at 9 s does not interrupt it
        self.assertIn("| stopped at the end of the route | yes, 4.0 m before it since 8.0 s |",
                      drive_metrics.markdown(drive_metrics.metrics(d)))
        write([row_at(k, moving_to=200) for k in range(101)])  # still rolling at the end
        e = drive_metrics.metrics(d)["ego"]
        self.assertFalse(e["stopped_at_route_end"])
        self.assertIsNone(e["route_end_stop_time_s"])
        self.assertFalse(drive_metrics.metrics(d, route_end_window=3.0)["ego"]["stopped_at_route_end"])
        write([row_at(k) for k in range(101)])
        self.assertFalse(drive_metrics.metrics(d, route_end_window=3.0)["ego"]["stopped_at_route_end"])  # 4 m > 3

    def test_the_route_completed_or_not(self):
        # 60 s at 0.5 s on a route of 1500 m: progress 25 m/s from 0, three turns taken at 10, 20 and 30 s
        d = pathlib.Path(self.tmp.name) / "route"
        columns = ["time", "driver.route_length", "driver.route_progress", "driver.turns_done"]

        def rows(end_progress):
            return [[0.5 * k, 1500.0, min(12.5 * k, end_progress), min(k // 20, 3)] for k in range(121)]

        write_csv(d, columns, rows(1480.0))                  # stops 20 m short: within the 30 m margin
        rt = drive_metrics.metrics(d)["route"]
        self.assertEqual(rt["length_m"], 1500.0)
        self.assertEqual(rt["progress_m"], 1480.0)
        self.assertAlmostEqual(rt["completion"], 1480.0 / 1500.0)
        self.assertTrue(rt["completed"])
        self.assertIsNone(rt["done_flag"])                  # no driver.route_done column
        self.assertEqual(rt["turns_done"], 3)
        md = drive_metrics.markdown(drive_metrics.metrics(d))
        self.assertIn("| length / progress at the end | 1500 m / 1480 m (98.7 %) |", md)
        self.assertIn("| completed (within 30 m of the end) | yes |", md)
        self.assertIn("| turns taken | 3 |", md)
        self.assertFalse(drive_metrics.metrics(d, route_complete_margin=10.0)["route"]["completed"])

        write_csv(d, columns, rows(1400.0))                  # 100 m short
        rt = drive_metrics.metrics(d)["route"]
        self.assertFalse(rt["completed"])
        self.assertAlmostEqual(rt["completion"], 1400.0 / 1500.0)
        self.assertIn("| completed (within 30 m of the end) | no |", drive_metrics.markdown(drive_metrics.metrics(d)))

        # the driver's own flag completes it however far the progress says it is; false at the end does not
        write_csv(d, columns + ["driver.route_done"],
                  [r + ["true" if k == 120 else "false"] for k, r in enumerate(rows(1400.0))])
        rt = drive_metrics.metrics(d)["route"]
        self.assertTrue(rt["completed"])
        self.assertTrue(rt["done_flag"])
        self.assertIn("yes (the driver says done)", drive_metrics.markdown(drive_metrics.metrics(d)))
        write_csv(d, columns + ["driver.route_done"], [r + ["false"] for r in rows(1400.0)])
        self.assertFalse(drive_metrics.metrics(d)["route"]["completed"])

        # another name of the driver component
        write_csv(d, ["time", "drv.route_length", "drv.route_progress"], [[0.0, 100.0, 0.0], [1.0, 100.0, 90.0]])
        self.assertNotIn("route", drive_metrics.metrics(d))
        self.assertTrue(drive_metrics.metrics(d, driver="drv")["route"]["completed"])

    def test_the_offset_from_the_path(self):
        # 100 s at 0.1 s: standing 5 s (offset 2 m, not counted), 30 s at 36 km/h (offset ±0.2 m), 30 s at
        # 79.2 km/h (-0.3 m, once -0.5 m, and a lane change of 5 s at 3 m, not counted), 35 s at 108 km/h (0.1 m)
        d = pathlib.Path(self.tmp.name) / "path"

        def at(k):
            if k < 50:
                return 0.0, 2.0, 0
            if k < 350:
                return 10.0, 0.2 if k % 2 else -0.2, 0
            if k < 650:
                return (22.0, 3.0, 1) if 450 <= k < 500 else (22.0, -0.5 if k == 600 else -0.3, 0)
            return 30.0, 0.1, 0
        rows = [[round(0.1 * k, 10)] + list(at(k)) for k in range(1000)]
        write_csv(d, ["time", "vehicle.speed", "driver.path_offset", "driver.lane_changing"], rows)
        p = drive_metrics.metrics(d)["path"]
        self.assertAlmostEqual(p["counted_time_s"], 90.0)
        self.assertAlmostEqual(p["lane_change_time_s"], 5.0)
        self.assertAlmostEqual(p["offset_rms_m"], math.sqrt((300 * 0.04 + 249 * 0.09 + 0.25 + 350 * 0.01) / 900))
        self.assertAlmostEqual(p["offset_max_m"], 0.5)
        b = p["by_speed_km_h"]
        self.assertAlmostEqual(b["below_60"]["rms_m"], 0.2)
        self.assertAlmostEqual(b["below_60"]["max_m"], 0.2)
        self.assertAlmostEqual(b["below_60"]["time_s"], 30.0)
        self.assertAlmostEqual(b["60_100"]["rms_m"], math.sqrt((249 * 0.09 + 0.25) / 250))
        self.assertAlmostEqual(b["60_100"]["max_m"], 0.5)
        self.assertAlmostEqual(b["60_100"]["time_s"], 25.0)
        self.assertAlmostEqual(b["above_100"]["rms_m"], 0.1)
        self.assertAlmostEqual(b["above_100"]["time_s"], 35.0)
        md = drive_metrics.markdown(drive_metrics.metrics(d))
        self.assertIn("| … below 60 km/h | 0.20 m / 0.20 m over 30.0 s |", md)
        self.assertIn("| … 100 km/h and more | 0.10 m / 0.10 m over 35.0 s |", md)
        # without the lane-change column the lane change counts
        write_csv(d, ["time", "vehicle.speed", "driver.path_offset"], [r[:3] for r in rows])
        p = drive_metrics.metrics(d)["path"]
        self.assertAlmostEqual(p["offset_max_m"], 3.0)
        self.assertAlmostEqual(p["counted_time_s"], 95.0)
        self.assertEqual(p["lane_change_time_s"], 0.0)

    def oscillation(self, amplitude, speed=25.0, seconds=60):
        """The oscillation report of a weave of period 4 s with the given amplitude (a function of time)."""
        d = pathlib.Path(self.tmp.name) / "weave"
        rows = []
        for k in range(10 * seconds):
            t = round(0.1 * k, 10)
            rows.append([t, speed, amplitude(t) * math.sin(2 * math.pi * t / 4.0)])
        write_csv(d, ["time", "vehicle.speed", "driver.path_offset"], rows)
        return drive_metrics.metrics(d)["path"]["oscillation"]

    def test_a_growing_oscillation(self):
        o = self.oscillation(lambda t: 0.05 * math.exp(t / 20.0))
        self.assertEqual(len(o["peaks_m"]), 6)              # 60 s in windows of 10 s
        # the peak of each window is the crest at 9 s into it
        for i, peak in enumerate(o["peaks_m"]):
            self.assertAlmostEqual(peak, 0.05 * math.exp((10 * i + 9) / 20.0), places=6)
        self.assertEqual(o["longest_rising_run"], 6)
        self.assertTrue(o["growing"])
        self.assertIn("**growing**: peaks 0.08 0.13 0.21 0.35 0.58 0.96 m", drive_metrics.markdown(
            drive_metrics.metrics(pathlib.Path(self.tmp.name) / "weave")))

    def test_a_steady_oscillation_and_what_else_does_not_grow(self):
        o = self.oscillation(lambda t: 0.3)
        self.assertEqual(len(o["peaks_m"]), 6)
        for peak in o["peaks_m"]:
            self.assertAlmostEqual(peak, 0.3, places=6)
        self.assertFalse(o["growing"])
        # a step from 0.1 m to 0.4 m grows by 300 % but rises over two windows only
        o = self.oscillation(lambda t: 0.1 if t < 30 else 0.4)
        self.assertGreater(o["last_peaks_mean_m"], 1.5 * o["first_peaks_mean_m"])
        self.assertEqual(o["longest_rising_run"], 2)
        self.assertFalse(o["growing"])
        # growing by 400 %, steadily, but only from 0.01 to 0.05 m: less than 0.1 m
        o = self.oscillation(lambda t: 0.01 * math.exp(t / 37.0))
        self.assertEqual(o["longest_rising_run"], 6)
        self.assertFalse(o["growing"])
        # at 20 m/s or less there is no window
        o = self.oscillation(lambda t: 0.05 * math.exp(t / 20.0), speed=20.0)
        self.assertEqual(o["peaks_m"], [])
        self.assertFalse(o["growing"])
        # 59 s: the last 9 s are no window
        self.assertEqual(len(self.oscillation(lambda t: 0.3, seconds=59)["peaks_m"]), 5)

    def checked_run(self, progress=1500.0, collisions=0, growing=False):
        """60 s at 25 m/s on the road along a route of 1500 m, weaving (period 4 s) 0.3 m or growing to 1 m."""
        d = pathlib.Path(self.tmp.name) / "checked"
        rows = []
        for k in range(600):
            t = round(0.1 * k, 10)
            amplitude = 0.05 * math.exp(t / 20.0) if growing else 0.3
            rows.append([t, 25.0, "true", collisions if t >= 30 else 0, -1.0, 0, 1500.0, progress * k / 599,
                         amplitude * math.sin(2 * math.pi * t / 4.0)])
        write_csv(d, ["time", "vehicle.speed", "vehicle.on_road", "traffic.ego_collisions", "traffic.tls_dist",
                      "traffic.tls_state", "driver.route_length", "driver.route_progress", "driver.path_offset"],
                  rows)
        return d

    E2E_CHECKS = ["route_completed", "max_offset<=0.5", "rms_offset<=0.25", "off_road_s<=0",
                  "red_light_violations<=0", "ego_collisions<=0", "not_growing"]

    def run_checks(self, d, checks):
        args = [x for c in checks for x in ("--check", c)]
        return subprocess.run([sys.executable, str(SCRIPT), str(d), *args], capture_output=True, text=True)

    def test_checks_that_pass(self):
        d = self.checked_run()
        r = self.run_checks(d, self.E2E_CHECKS + ["completion>=0.99", "route_length>=1000"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr, "")
        checks = json.loads((d / "metrics.json").read_text())["checks"]
        self.assertEqual([c["check"] for c in checks], self.E2E_CHECKS + ["completion>=0.99", "route_length>=1000"])
        self.assertTrue(all(c["passed"] for c in checks))
        rms = next(c for c in checks if c["metric"] == "rms_offset")
        self.assertAlmostEqual(rms["value"], 0.3 / math.sqrt(2), places=3)   # a sine's RMS
        self.assertEqual(rms["wanted"], "<= 0.25")
        self.assertIn("| `max_offset<=0.5` | pass: max_offset = 0.3, wanted <= 0.5 |", r.stdout)
        self.assertIn("| `route_completed` | pass: route_completed = yes, wanted yes |", r.stdout)

    def test_checks_that_fail_are_listed(self):
        d = self.checked_run(progress=1000.0, collisions=1, growing=True)
        r = self.run_checks(d, self.E2E_CHECKS + ["lane_departures<=0", "max_offset<0.96", "max_offset>0.9"])
        self.assertEqual(r.returncode, 1)
        csv_path = d / "results.csv"
        failed = r.stderr.splitlines()
        self.assertEqual(failed, [
            f"{csv_path}: check failed: route_completed = no, wanted yes",
            f"{csv_path}: check failed: max_offset = {0.05 * math.exp(59 / 20.0):g}, wanted <= 0.5",
            f"{csv_path}: check failed: rms_offset = "
            f"{json.loads((d / 'metrics.json').read_text())['path']['offset_rms_m']:g}, wanted <= 0.25",
            f"{csv_path}: check failed: ego_collisions = 1, wanted <= 0",
            f"{csv_path}: check failed: not_growing = no, wanted yes",
            f"{csv_path}: check failed: lane_departures = not measured (no such columns in results.csv), "
            "wanted <= 0"])
        checks = {c["check"]: c for c in json.loads((d / "metrics.json").read_text())["checks"]}
        self.assertTrue(checks["off_road_s<=0"]["passed"])
        self.assertTrue(checks["red_light_violations<=0"]["passed"])
        self.assertTrue(checks["max_offset<0.96"]["passed"])       # 0.956
        self.assertTrue(checks["max_offset>0.9"]["passed"])
        self.assertIn("| `not_growing` | **FAIL**: not_growing = no, wanted yes |", r.stdout)
        # the metrics are written all the same
        self.assertFalse(json.loads((d / "metrics.json").read_text())["route"]["completed"])

    def test_a_check_that_does_not_parse_is_a_usage_error(self):
        d = self.checked_run()
        for bad, said in (("max_offset", "is a number: give a threshold"), ("route_completed<=1", "is yes/no"),
                          ("offset<=1", "no metric offset"), ("max_offset=<1", "not NAME or NAME<=NUMBER")):
            r = self.run_checks(d, [bad])
            self.assertEqual(r.returncode, 2, bad)
            self.assertIn(said, r.stderr)
        self.assertEqual(self.run_checks(d, [" max_offset <= 5e-1 "]).returncode, 0)

    def test_a_directory_without_results_is_an_error(self):
        r = subprocess.run([sys.executable, str(SCRIPT), str(pathlib.Path(self.tmp.name) / "nothing")],
                           capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("results.csv: not found", r.stderr)


if __name__ == "__main__":
    unittest.main()

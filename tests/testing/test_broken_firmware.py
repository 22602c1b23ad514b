#!/usr/bin/python3
"""Deliberately broken firmware fails the right criteria and nothing else (docs/testing.md, docs/calibration.md).

The catalogue's lane_drift drive on the SCD firmware, 20 s, broken by calibration (no rebuild: the VP writes the
values into the images when it loads them): the LKA's gains with the wrong sign, the LKA off, the ATC's shift
thresholds swapped, the LKA task made to overrun its 2 ms period. Each must fail exactly its criterion group while
the unbroken firmware passes them all. Also a sweep over a calibration value, whose summary shows its effect.

    /usr/bin/python3 tests/testing/test_broken_firmware.py --cosim build/bin/adas-cosim [-v]
"""
import argparse
import csv
import pathlib
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "catalogue" / "lane_drift" / "scd.ssd"
COSIM = None

CRITERIA = """# test_broken_firmware.py
[lane keeping]
lane_departures == 0
lka_active_fraction >= 0.1
[transmission]
shifts <= 6
max_gear >= 3
[safety]
ego_collisions == 0
[firmware]
deadline_misses == 0
can_load <= 0.8
"""

# entry → (vp.calibration, the groups that must fail)
CASES = {
    "unbroken": ("", set()),
    "lka_gain_sign": ("ecu2.lka_distance_gain=-1 ecu2.lka_angle_gain=-1", {"lane keeping"}),
    "lka_off": ("ecu2.lka_enable=0", {"lane keeping"}),
    "atc_thresholds_swapped": ("ecu1.atc_upshift_rpm=1500 ecu1.atc_downshift_rpm=3500", {"transmission"}),
    # ≈ 5 ms of busy loop in every 2 ms LKA job
    "lka_task_overrun": ("ecu2.lka_test_load=100000", {"firmware"}),
}


def scenario_text(calibration):
    text = SCENARIO.read_text().replace('"../../../', f'"{ROOT}/')
    if calibration:
        text = text.replace('<ssv:Parameter name="platform">',
                            f'<ssv:Parameter name="calibration"><ssv:String value="{calibration}"/></ssv:Parameter>'
                            '<ssv:Parameter name="platform">', 1)
    return text


class BrokenFirmware(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        root = pathlib.Path(cls.tmp.name)
        for name, (calibration, _) in CASES.items():
            d = root / "entries" / name
            d.mkdir(parents=True)
            (d / "scd.ssd").write_text(scenario_text(calibration))
            (d / "criteria.txt").write_text(CRITERIA)
        cls.out = root / "out"
        cls.r = subprocess.run([COSIM, "test", str(root / "entries"), "--sc", "scd", "-j", "2", "--stop", "20",
                                "--no-plots", "--out", str(cls.out)], capture_output=True, text=True, timeout=900)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_each_breakage_fails_its_group_and_nothing_else(self):
        self.assertEqual(self.r.returncode, 1, self.r.stdout + self.r.stderr)
        suites = {s.get("name"): s for s in ET.parse(self.out / "junit.xml").getroot().findall("testsuite")}
        self.assertEqual(set(suites), set(CASES))
        for name, (_, failing) in CASES.items():
            with self.subTest(name):
                cases = suites[name].findall("testcase")
                self.assertEqual(len(cases), 4)
                failed = {c.get("name") for c in cases if c.find("failure") is not None or c.find("error") is not None}
                self.assertEqual(failed, failing, self.r.stdout)

    def test_the_overrun_is_seen_in_the_task_trace(self):
        import json
        fw = json.loads((self.out / "lka_task_overrun" / "scd" / "metrics.json").read_text())["firmware"]
        lka = [t for t in fw["tasks"] if t["task"] == "LKA"][0]
        self.assertGreater(lka["max_response_ns"], lka["deadline_ns"])
        self.assertGreater(lka["deadline_misses"], 100)
        ok = json.loads((self.out / "unbroken" / "scd" / "metrics.json").read_text())["firmware"]
        self.assertEqual(ok["deadline_misses"], 0)


class CalibrationSweep(unittest.TestCase):
    def test_a_gain_sweep_without_a_rebuild_shows_its_effect(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = subprocess.run([COSIM, "sweep", str(SCENARIO), "--vary", "vp.ecu2.lka_distance_gain=1,4", "--stop", "15",
                                "-j", "2", "--out", tmp], capture_output=True, text=True, timeout=600)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(pathlib.Path(tmp) / "summary.csv", newline="") as f:
                rows = {row["vp.ecu2.lka_distance_gain"]: row for row in csv.DictReader(f)}
            self.assertEqual(set(rows), {"1", "4"})
            a, b = float(rows["1"]["max_abs_lane_offset_m"]), float(rows["4"]["max_abs_lane_offset_m"])
            self.assertGreater(abs(a - b), 0.05, rows)


class ParamShortForm(unittest.TestCase):
    def test_component_vecu_name_adds_to_the_calibration_and_errors_name_the_vecu(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = subprocess.run([COSIM, "run", str(SCENARIO), "--stop", "0.1", "-q", "--out", tmp,
                                "--param", "vp.calibration=ecu2.lka_enable=0", "--param", "vp.ecu9.lka_enable=0"],
                               capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 1, r.stdout)
            self.assertIn("the platform has no vECU 'ecu9' (it has ecu1, ecu2)", r.stderr)
            r = subprocess.run([COSIM, "run", str(SCENARIO), "--stop", "0.1", "-q", "--out", tmp,
                                "--param", "vp.ecu2.lka_max_steer=0.9"], capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 1, r.stdout)
            self.assertIn("ecu2: calibration: lka_max_steer = 0.9 is outside its range [0, 0.6] rad", r.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--cosim", required=True)
    args, rest = ap.parse_known_args()
    COSIM = args.cosim
    unittest.main(argv=[sys.argv[0]] + rest)

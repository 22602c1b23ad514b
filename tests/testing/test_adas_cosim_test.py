#!/usr/bin/python3
"""adas-cosim test end to end (docs/testing.md): a catalogue entry made here from the catalogue's lane_change
scenarios (model in the loop and SCD firmware, real FMUs), run for a few seconds: the verdict table, the exit code,
JUnit XML read back with Python's XML parser (one test case per configuration × criterion group), report.md with
the plot of a failing criterion, the firmware compared with the model in the loop, a run that fails, bad input
(missing configuration, a bad criteria file) and --list with --seeds.

    /usr/bin/python3 tests/testing/test_adas_cosim_test.py --cosim build/bin/adas-cosim [-v]
"""
import argparse
import pathlib
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[2]
CATALOGUE = ROOT / "scenarios" / "catalogue"
COSIM = None

PASSING = """# made by test_adas_cosim_test.py
[lane keeping]
max_lane_index == 1      # the lane change to the incoming lane has begun at 10 s
[safety]
ego_collisions == 0
[firmware]
deadline_misses == 0
can_load <= 0.9
[compare]
gear_mismatch_s <= 1
lane_offset_diff <= 0.2
"""


def make_entry(parent, name, criteria, configs=("adas", "scd")):
    """An entry folder with the catalogue's lane_change scenarios, their repository paths made absolute."""
    d = pathlib.Path(parent) / name
    d.mkdir(parents=True)
    for c in configs:
        text = (CATALOGUE / "lane_change" / f"{c}.ssd").read_text()
        (d / f"{c}.ssd").write_text(text.replace('"../../../', f'"{ROOT}/'))
    (d / "lane_change.man").write_text((CATALOGUE / "lane_change" / "lane_change.man").read_text())
    (d / "criteria.txt").write_text(criteria)
    return d


def cosim_test(*args):
    return subprocess.run([COSIM, "test", *map(str, args)], capture_output=True, text=True, timeout=600)


class AdasCosimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.root = pathlib.Path(cls.tmp.name)
        entries = cls.root / "entries"
        make_entry(entries, "change", PASSING)
        make_entry(entries, "change_strict", PASSING.replace("max_lane_index == 1", "max_lane_index == 0"))
        cls.out = cls.root / "out"
        cls.r = cosim_test(entries, "--sc", "adas,scd", "-j", "2", "--stop", "12", "--out", cls.out)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_code_and_verdict_table(self):
        self.assertEqual(self.r.returncode, 1, self.r.stdout + self.r.stderr)  # change_strict fails
        out = self.r.stdout
        self.assertIn("4 test drives of 2 entries", out)
        self.assertRegex(out, r"PASS  change/adas +lane keeping pass   safety pass   firmware skip   compare skip")
        self.assertRegex(out, r"PASS  change/scd +lane keeping pass   safety pass   firmware pass   compare pass")
        self.assertRegex(out, r"FAIL  change_strict/scd +lane keeping FAIL")
        self.assertIn("change_strict/criteria.txt:3: [lane keeping] max_lane_index = 1, wanted == 0", out)

    def test_junit_has_a_case_per_configuration_and_group(self):
        tree = ET.parse(self.out / "junit.xml")
        suites = tree.getroot()
        self.assertEqual(suites.tag, "testsuites")
        self.assertEqual((suites.get("tests"), suites.get("failures"), suites.get("errors")), ("16", "2", "0"))
        by_name = {s.get("name"): s for s in suites.findall("testsuite")}
        self.assertEqual(set(by_name), {"change", "change_strict"})
        cases = [(c.get("classname"), c.get("name")) for c in by_name["change"].findall("testcase")]
        self.assertEqual(cases, [(f"change.{c}", g) for c in ("adas", "scd")
                                 for g in ("lane keeping", "safety", "firmware", "compare")])
        skipped = [(c.get("classname"), c.get("name")) for c in by_name["change"].findall("testcase")
                   if c.find("skipped") is not None]
        self.assertEqual(skipped, [("change.adas", "firmware"), ("change.adas", "compare")])
        failures = [c for c in by_name["change_strict"].findall("testcase") if c.find("failure") is not None]
        self.assertEqual([c.get("classname") for c in failures], ["change_strict.adas", "change_strict.scd"])
        self.assertIn("max_lane_index = 1, wanted == 0", failures[0].find("failure").get("message"))

    def test_report_marks_the_failing_criterion_with_its_plot(self):
        report = (self.out / "report.md").read_text()
        self.assertIn("4 test drives, 2 passed, 2 failed.", report)
        self.assertIn("| lane keeping | `max_lane_index == 0` | **FAIL**: max_lane_index = 1, wanted == 0 |", report)
        plot = self.out / "change_strict" / "scd" / "criteria" / "3_max_lane_index.png"
        self.assertTrue(plot.is_file())
        self.assertIn("(change_strict/scd/criteria/3_max_lane_index.png)", report)

    def test_firmware_is_compared_with_the_model_in_the_loop(self):
        import json
        m = json.loads((self.out / "change" / "scd" / "metrics.json").read_text())
        self.assertEqual(m["compare"]["reference"], str(self.out / "change" / "adas"))
        self.assertLessEqual(m["compare"]["gear_mismatch_s"], 1)
        self.assertEqual(m["firmware"]["deadline_misses"], 0)
        self.assertGreater(m["firmware"]["jobs"], 6000)  # two 2 ms tasks for 12 s


class BadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_missing_configuration_is_named_before_anything_runs(self):
        e = make_entry(self.root, "only_mil", PASSING, configs=("adas",))
        r = cosim_test(e, "--sc", "adas,scb", "--out", self.root / "out")
        self.assertEqual(r.returncode, 1)
        self.assertIn(f"{e}: no scb.ssd (this entry has adas); choose others with --sc", r.stderr)
        self.assertFalse((self.root / "out").exists())

    def test_a_bad_criteria_file_is_named_with_its_line(self):
        e = make_entry(self.root, "bad", "[lane keeping]\nmax_lane_offset <= 0.3\nmax_lane_ofset <= 0.3\n")
        r = cosim_test(e, "--sc", "adas", "--out", self.root / "out")
        self.assertEqual(r.returncode, 1)
        self.assertIn(f"{e}/criteria.txt:3: 'max_lane_ofset <= 0.3': no metric max_lane_ofset", r.stderr)
        self.assertFalse((self.root / "out" / "bad").exists(), "nothing ran")

    def test_a_failing_run_is_an_error_of_every_group(self):
        e = make_entry(self.root, "broken", PASSING)
        r = cosim_test(e, "--sc", "adas", "--stop", "1", "--param", "vehicle.no_such_parameter=1",
                       "--out", self.root / "out")
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("lane keeping ERROR", r.stdout)
        suites = ET.parse(self.root / "out" / "junit.xml").getroot()
        self.assertEqual(suites.get("errors"), "4")

    def test_list_with_seeds(self):
        e = make_entry(self.root, "seeded", PASSING)
        r = cosim_test(e, "--seeds", "1,2", "--list", "--out", self.root / "out")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("4 test drives", r.stdout)
        for name in ("seeded/adas-seed1", "seeded/scd-seed1", "seeded/adas-seed2", "seeded/scd-seed2"):
            self.assertIn(name, r.stdout)
        self.assertIn("--param traffic.seed=2 --param driver.seed=2", r.stdout)
        self.assertFalse((self.root / "out").exists())


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--cosim", required=True)
    args, rest = ap.parse_known_args()
    COSIM = args.cosim
    unittest.main(argv=[sys.argv[0]] + rest)

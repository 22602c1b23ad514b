#!/usr/bin/python3
"""adas-cosim resim end to end (docs/resim.md): a drive recorded here (the catalogue's lane_drift, 12 s, as SCD
firmware and as the model in the loop), then re-simulated open loop: its recorded ADAS inputs played back into the
same firmware (every output identical), into the firmware with another LKA gain (the differences show, and where),
into the model in the loop; and its CAN log played onto the ECUs' bus instead of the residual bus (outputs and the
whole bus trace identical); its ego trajectory followed by the vehicle (from the run's results.csv, a plain CSV and
SUMO FCD). Bad input: a recording without an ADAS component, CAN replay into the model in the loop.

    /usr/bin/python3 tests/testing/test_resim.py --cosim build/bin/adas-cosim [-v]
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
COSIM = None


def cosim(*args, timeout=600):
    return subprocess.run([COSIM, *map(str, args)], capture_output=True, text=True, timeout=timeout)


class Resim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.root = pathlib.Path(cls.tmp.name)
        for c in ("scd", "adas"):
            r = cosim("run", ROOT / "scenarios" / "catalogue" / "lane_drift" / f"{c}.ssd", "--stop", "12", "-q",
                      "--out", cls.root / c)
            assert r.returncode == 0, r.stderr

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def outputs(self, out):
        return json.loads((out / "resim.json").read_text())

    def test_the_same_firmware_reproduces_the_recording_exactly(self):
        out = self.root / "same"
        r = cosim("resim", self.root / "scd", "--out", out, "--expect-identical")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        j = self.outputs(out)
        self.assertTrue(j["identical"])
        self.assertEqual(j["mode"], "signals")
        self.assertEqual(j["outputs"]["steer_adas"]["rows"], 6001)
        self.assertIn("Every output is identical to the recording.", r.stdout)
        header = (out / "resim.csv").read_text().splitlines()[0]
        self.assertEqual(header, "time,recorded_steer_adas,recomputed_steer_adas,diff_steer_adas,recorded_adas_steer_active,"
                                 "recomputed_adas_steer_active,diff_adas_steer_active,recorded_gear_cmd,recomputed_gear_cmd,"
                                 "diff_gear_cmd")

    def test_a_gain_change_shows_where_the_outputs_differ(self):
        out = self.root / "gain"
        r = cosim("resim", self.root / "scd", "--out", out, "--param", "vp.ecu2.lka_distance_gain=1.5")
        self.assertEqual(r.returncode, 0, r.stderr)
        s = self.outputs(out)["outputs"]["steer_adas"]
        self.assertFalse(s["identical"])
        self.assertGreater(s["differing_rows"], 100)
        self.assertGreater(s["max_abs_difference"], 1e-3)
        # The drift reaches the take-over distance after a few seconds: nothing differs before the LKA acts.
        self.assertGreater(s["first_difference_s"], 2.0)
        self.assertLessEqual(s["intervals_s"][0][0], s["max_abs_difference_time_s"])
        self.assertTrue(self.outputs(out)["outputs"]["gear_cmd"]["identical"], "the ATC is not affected")
        self.assertIn("`steer_adas` differs in", (out / "resim.md").read_text())
        r = cosim("resim", self.root / "scd", "--out", out, "--param", "vp.ecu2.lka_distance_gain=1.5",
                  "--expect-identical")
        self.assertEqual(r.returncode, 1)

    def test_the_model_in_the_loop_reproduces_its_recording(self):
        out = self.root / "mil"
        r = cosim("resim", self.root / "adas", "--out", out, "--expect-identical")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(self.outputs(out)["configuration"], "adas")

    def test_a_can_log_replay_drives_the_ecus_to_the_same_outputs_and_frames(self):
        out = self.root / "can"
        r = cosim("resim", self.root / "scd", "--can", "--out", out, "--expect-identical")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        j = self.outputs(out)
        self.assertEqual(j["mode"], "can_log")
        self.assertTrue(j["identical"])
        # The ECUs' answers and the replayed frames: the bus trace is the recording's, byte for byte.
        self.assertEqual((out / "can0.log").read_bytes(), (self.root / "scd" / "can0.log").read_bytes())

    def test_trajectory_replay_along_the_recorded_pose(self):
        # The run's own results.csv as the trajectory (the driver's inputs replayed along): the vehicle follows the
        # recorded pose exactly, and its lane camera measures what it measured then.
        out = self.root / "traj"
        r = cosim("resim", self.root / "scd", "--trajectory", "--net", "country", "--out", out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        j = self.outputs(out)
        self.assertEqual(j["mode"], "trajectory")
        self.assertLess(j["outputs"]["steer_adas"]["max_abs_difference"], 1e-6, "the same camera readings on the same pose")
        self.assertTrue(j["outputs"]["adas_steer_active"]["identical"])
        # A bare trajectory (time,x,y,yaw,speed) and the same as SUMO FCD (front bumper, compass angle, 100 ms):
        # the outputs are computed along it (no recorded outputs to compare), and both agree.
        import csv
        import math
        rows = list(csv.DictReader(open(self.root / "scd" / "results.csv")))
        with open(self.root / "traj.csv", "w") as f:
            f.write("time,x,y,yaw,speed\n")
            for x in rows:
                f.write(f"{x['time']},{x['vehicle.x']},{x['vehicle.y']},{x['vehicle.yaw']},{x['vehicle.speed']}\n")
        with open(self.root / "fcd.xml", "w") as f:
            f.write("<fcd-export>\n")
            for i, x in enumerate(rows):
                if i % 50:
                    continue
                yaw = float(x["vehicle.yaw"])
                fx, fy = float(x["vehicle.x"]) + 1.9 * math.cos(yaw), float(x["vehicle.y"]) + 1.9 * math.sin(yaw)
                f.write(f'<timestep time="{float(x["time"]):.2f}"><vehicle id="ego" x="{fx:.2f}" y="{fy:.2f}" '
                        f'angle="{(90 - math.degrees(yaw)) % 360:.2f}" speed="{float(x["vehicle.speed"]):.2f}"/></timestep>\n')
            f.write("</fcd-export>\n")
        steer = {}
        for name in ("traj.csv", "fcd.xml"):
            o = self.root / ("out_" + name)
            r = cosim("resim", self.root / name, "--trajectory", "--net", "country", "--sc", "scd", "--out", o)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertIn("no recorded ADAS outputs to compare with", r.stdout)
            self.assertEqual(self.outputs(o)["rows"], 6001)
            steer[name] = [float(x["vp.steer_adas"]) for x in csv.DictReader(open(o / "results.csv"))]
        self.assertLess(max(abs(a - b) for a, b in zip(steer["traj.csv"], steer["fcd.xml"])), 0.03)
        r = cosim("resim", self.root / "traj.csv", "--trajectory", "--out", self.root / "bad3")
        self.assertEqual(r.returncode, 1)
        self.assertIn("--trajectory needs --net", r.stderr)

    def test_bad_input(self):
        r = cosim("resim", self.root / "adas", "--can", "--out", self.root / "bad")
        self.assertEqual(r.returncode, 1)
        self.assertIn("CAN log replay needs a firmware configuration", r.stderr)
        plain = self.root / "plain"
        plain.mkdir()
        (plain / "results.csv").write_text("time,vehicle.speed\n0,0\n0.002,0.1\n")
        r = cosim("resim", plain, "--out", self.root / "bad2")
        self.assertEqual(r.returncode, 1)
        self.assertIn("no column <component>.steer_adas", r.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--cosim", required=True)
    args, rest = ap.parse_known_args()
    COSIM = args.cosim
    unittest.main(argv=[sys.argv[0]] + rest)

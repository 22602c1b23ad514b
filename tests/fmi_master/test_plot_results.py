#!/usr/bin/python3
"""scripts/plot_results.py: the overview's panels of state signals carry the states' names (tls_state 0…3 was
plotted as a bare number), other panels keep numbers."""
import pathlib
import sys
import tempfile
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts"))
import plot_results  # noqa: E402


class StatePanels(unittest.TestCase):
    def test_traffic_light_and_lka_mode_are_named(self):
        t = [0.0, 1.0, 2.0, 3.0]
        columns = [("traffic.tls_state", [0, 1, 2, 3]), ("driver.lka_mode", [0, 1, 1, 2]), ("vehicle.speed", [0, 5, 10, 15])]
        with tempfile.TemporaryDirectory() as d:
            out = pathlib.Path(d) / "plot.png"
            labels = plot_results.plot([("run", t, columns)], out, "run")
            self.assertTrue(out.is_file())
        self.assertEqual(labels["traffic.tls_state"], ["none", "green", "yellow", "red"])
        self.assertEqual(labels["driver.lka_mode"], ["off", "keep centre", "avoid departure"])
        self.assertNotIn("red", labels["vehicle.speed"])

    def test_state_names_follow_the_variable_whatever_the_component(self):
        self.assertEqual(plot_results.state_names("sumo.tls_state")[3], "red")
        self.assertIsNone(plot_results.state_names("traffic.tls_dist"))


if __name__ == "__main__":
    unittest.main()

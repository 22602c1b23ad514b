#!/usr/bin/python3
"""Writes the scenarios of the test-drive catalogue, scenarios/catalogue/<entry>/<configuration>.ssd (docs/testing.md):
each entry in the five system configurations, the model in the loop (adas.ssd: the adas FMU) and SCA-SCD (vp.fmu
with ecu_apps/sc/<sc>/platform.json), wired as the stock scenarios (gen_sc_scenarios.py, DESIGN §4). The criteria
(criteria.txt) and manoeuvre files beside them are written by hand.

    /usr/bin/python3 scenarios/tools/gen_catalogue.py          (from the repository root; rewrites the files)
    /usr/bin/python3 scenarios/tools/gen_catalogue.py --check  (exit 1 if a file differs from what it writes)
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import gen_sc_scenarios as sc  # noqa: E402

R, I, S = "Real", "Integer", "String"
# n2_5 → n7_5 east, then south to n7_3, east to n8_3, south to n8_2 (docs/driver.md "Route mode")
CITY_ROUTE = ("n2_5-n3_5 n3_5-n4_5 n4_5-n5_5 n5_5-n6_5 n6_5-n7_5 n7_5-n7_4 n7_4-n7_3 n7_3-n8_3 n8_3-n8_2")
HANDS_OFF = {"steer_gain": (R, "0"), "heading_gain": (R, "0")}  # the driver's aim is straight ahead: LKA steers alone

# entry → its net, what it shows (a comment in each file) and the variant (gen_sc_scenarios.scenario)
ENTRIES = {
    "country_curves": ("country", "Country S-curves at 60-85 km/h (85 % of the limits) with the driver's hands off: LKA steers alone.", {
        "vehicle": {"start_pos": (R, "300")}, "driver": dict(HANDS_OFF, max_accel=(R, "3.0"), speed_factor=(R, "0.85")),
        "stop": "100",
        "where": "the country road (main_e0, 300 m in, from standstill)"}),
    "lane_drift": ("country", "Driver inattention: the driver's aim drifts 1 m off the centre and back every 30 s; LKA "
                              "in mode 2 (avoid departure) takes over before the line.", {
        "driver": {"lka_mode_default": (I, "2"), "drift_amplitude": (R, "1.0"), "drift_period": (R, "30"),
                   "noise_std": (R, "0"), "speed_factor": (R, "0.55")},
        "stop": "45", "where": "the country road (main_e0, 20 m in, from standstill to 50 km/h)"}),
    "lane_change": ("country", "A lane change and LKA's lane-change mode (lane_select 1: the left line is the "
                               "reference): into the incoming lane at 10 s, LKA keeps it from 15 s, back at 19 s.", {
        "driver": {"manoeuvres": (S, "lane_change.man"), "speed_factor": (R, "0.55")}, "stop": "30",
        "where": "the country road (main_e0, 20 m in, from standstill to 50 km/h)"}),
    "rain_curves": ("country", "The country S-curves in heavy rain (10 mm/h: 64 % of the dry friction) at 75 % of the limits, hands off.", {
        "vehicle": {"start_pos": (R, "300"), "precipitation": (R, "10")},
        "driver": dict(HANDS_OFF, max_accel=(R, "3.0"), speed_factor=(R, "0.75")),
        "stop": "100", "where": "the country road (main_e0, 300 m in, from standstill)"}),
    "crosswind": ("country", "A crosswind gust of 3 kN from the right for 3 s at 80 km/h (docs/vehicle.md "
                             "\"Disturbances\"), the driver's hands off: LKA holds the lane.", {
        "vehicle": {"wind_gust": (R, "-3000"), "wind_gust_start": (R, "12"), "wind_gust_duration": (R, "3")},
        "driver": dict(HANDS_OFF, max_accel=(R, "3.0"), speed_factor=(R, "0.8")), "stop": "25",
        "where": "the country road (main_e0, 20 m in, from standstill)"}),
    "road_camber": ("country", "A road falling 4 % to the right (road camber 0.04 rad), the driver's hands off: "
                               "LKA counter-steers the drift.", {
        "vehicle": {"road_camber": (R, "0.04")},
        "driver": dict(HANDS_OFF, max_accel=(R, "3.0"), speed_factor=(R, "0.8")), "stop": "25",
        "where": "the country road (main_e0, 20 m in, from standstill)"}),
    "split_friction": ("country", "Braking to a stop from 80 km/h with ice under the left wheels (friction 0.2 of "
                                  "the right's) from 12 s, no other traffic, the driver's hands off: LKA holds the lane against the yaw.", {
        "vehicle": {"split_friction_left": (R, "0.2"), "split_friction_start": (R, "12")},
        "driver": dict(HANDS_OFF, max_accel=(R, "3.0"), speed_factor=(R, "0.8"), manoeuvres=(S, "brake.man")),
        # no background traffic: a follower of an ego stopping hard on the open road runs into it (SUMO's drivers
        # do not expect a full stop there), which is not what this drive tests
        "traffic": {"scale": "0"}, "stop": "30", "where": "the country road (main_e0, 20 m in, from standstill)"}),
    "city_route": ("city", "A city route with three junction turns, lights and traffic, the driver in route mode, the "
                           "ATC calibrated for the city (up at 2300, down at 1100 1/min): 1st to 4th gear and back.", {
        "traffic_extra": {"ego_route": (S, CITY_ROUTE)},
        "driver": {"net": (S, "../../../build/sumo_nets/city/city.net.xml"), "route": (S, CITY_ROUTE),
                   "front_axle_offset": (R, "1.05"), "max_steer": (R, "0.6")},
        "adas": {"atc_upshift_rpm": (R, "2300"), "atc_downshift_rpm": (R, "1100")},
        "calibration": "atc_upshift_rpm=2300 atc_downshift_rpm=1100",
        "connections": [("vehicle", "x", "driver", "x"), ("vehicle", "y", "driver", "y"),
                        ("traffic", "yield_dist", "driver", "yield_dist")],
        "record": "+driver.path_offset +driver.route_length +driver.route_progress +driver.route_done "
                  "+driver.lane_changing +driver.turns_done",
        "stop": "230", "where": "the city network (edge n2_5-n3_5, 10 m in, from standstill)"}),
    "city_stop_and_go": ("city", "City traffic with lights: stop and go behind the traffic, ATC up and down.", {
        "stop": "60"}),
    "city_snow": ("city", "The city drive on packed snow (30 % of the dry friction): braking for lights and the "
                          "traffic, ATC and LKA on low friction.", {
        "vehicle": {"surface_friction": (R, "0.3")}, "driver": {"speed_factor": (R, "0.7"), "comfort_decel": (R, "1.2")},
        "stop": "60"}),
    "stress": ("city", "Mixed-traffic stress: the city's stress demand (over 4000 vehicles), SUMO every 100 ms.", {
        "traffic": {"scale": "1", "step_length": "0.1"}, "traffic_multiple": 50, "stop": "30"}),
}


def files():
    out = {}
    for entry, (net, what, variant) in ENTRIES.items():
        v = dict(variant, what=what)
        for config in sc.CONFIGS:
            path = f"scenarios/catalogue/{entry}/{config}.ssd"
            text = sc.scenario(net, config, f"{entry}_{config}", v, root="../../..", path=path)
            out[path] = text.replace("Generated by scenarios/tools/gen_sc_scenarios.py",
                                     "Generated by scenarios/tools/gen_catalogue.py")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", default=str(pathlib.Path(__file__).resolve().parents[2]),
                    help="the repository root (default: this script's)")
    ap.add_argument("--check", action="store_true", help="only compare; exit 1 if a file is missing or differs")
    args = ap.parse_args()
    root = pathlib.Path(args.root)
    return sc.write_or_check({root / rel: text for rel, text in files().items()}, args.check,
                             "scenarios/tools/gen_catalogue.py")


if __name__ == "__main__":
    sys.exit(main())

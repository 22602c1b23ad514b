#!/usr/bin/python3
"""End to end on a road network the project did not draw (issue 22; docs/own-network.md): one command from the map
to a drive, `adas-cosim run --osm|--opendrive|--net FILE --sc SC`, then scripts/drive_metrics.py --check on its
results: the route (at least 1 km, at least 3 junction turns, chosen by SUMO's router) completed, never off the road,
no red-light violation, no collision of the ego, the lateral offset from the route's path small (RMS at most 0.25 m
for the driver alone, 0.15 m with LKA on the vECUs), and on the motorway at 120 km/h at most 0.5 m with no growing
oscillation.

  tests/nets/test_own_network.py --cosim build/bin/adas-cosim --fmu-dir build/fmus --firmware-dir build/firmware \
      --case grid --sc none [--work DIR]

Cases: grid, spider, random_1, random_2 (netgenerate, made here), small_town, small_roads (the OSM and OpenDRIVE
files of tests/nets/), motorway (tests/nets/motorway.osm: the Landstraße, the on-ramp, 2.6 km of motorway at
120 km/h, the off-ramp and back),
foreign_sumocfg (a SUMO configuration as another project would have it: a netgenerate spider with its own demand
from randomTrips.py, no ego vehicle type, run with --sumocfg).
"""
import argparse
import os
import pathlib
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "support"))
import scenario_build  # noqa: E402

GEN = ["--tls.guess", "true", "--no-turnarounds", "true", "--offset.disable-normalization", "true"]
NETGENERATE = {
    "grid": ["--grid", "--grid.number", "5", "--grid.length", "200", "--default.lanenumber", "2"],
    "spider": ["--spider", "--spider.arm-number", "6", "--spider.circle-number", "4", "--spider.space-radius", "150",
               "--spider.omit-center", "--default.lanenumber", "1"],
    "random_1": ["--rand", "--rand.iterations", "200", "--seed", "1", "--default.lanenumber", "1"],
    "random_2": ["--rand", "--rand.iterations", "200", "--seed", "2", "--default.lanenumber", "1"],
}
FILES = {
    "small_town": ["--osm", HERE / "small_town.osm"],
    "small_roads": ["--opendrive", HERE / "small_roads.xodr"],
    # the Landstraße, the on-ramp, 2.6 km of motorway, the off-ramp and the local road back to the Landstraße
    # (4.7 km, 4 turns; tests/nets/README.md), at 120 km/h
    "motorway": ["--osm", HERE / "motorway.osm", "--ego-speed", "120", "--ego-route",
                 "1002#0,1003,1000#1-AddedOnRampEdge,1000#1,1000#1-AddedOffRampEdge,1004,1005,1002#3"],
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    scenario_build.add_build_options(ap)
    ap.add_argument("--case", required=True, choices=sorted(list(NETGENERATE) + list(FILES) + ["foreign_sumocfg"]))
    ap.add_argument("--sc", default="none", choices=["none", "adas", "scd"])
    ap.add_argument("--work", help="keep everything in this folder (default: a temporary one)")
    args = ap.parse_args()
    env = dict(os.environ, SUMO_HOME=os.environ.get("SUMO_HOME", "/usr/share/sumo"))
    with tempfile.TemporaryDirectory(prefix="adas-own-net-") as tmp:
        work = pathlib.Path(args.work or tmp)
        work.mkdir(parents=True, exist_ok=True)
        if args.case == "foreign_sumocfg":
            net = work / "town.net.xml"
            subprocess.run(["netgenerate", *NETGENERATE["spider"], *GEN, "-o", str(net)], check=True, env=env,
                           capture_output=True)
            subprocess.run(["/usr/bin/python3", "/usr/share/sumo/tools/randomTrips.py", "-n", str(net), "-o",
                            str(work / "town.trips.xml"), "--period", "4", "--end", "600", "--seed", "3", "--validate",
                            "--route-file", str(work / "town.rou.xml")],
                           check=True, env=env, capture_output=True, cwd=work)
            (work / "town.sumocfg").write_text(
                '<configuration>\n  <input>\n    <net-file value="town.net.xml"/>\n'
                '    <route-files value="town.trips.xml"/>\n  </input>\n</configuration>\n')
            source = ["--sumocfg", work / "town.sumocfg"]
        elif args.case in NETGENERATE:
            net = work / f"{args.case}.net.xml"
            subprocess.run(["netgenerate", *NETGENERATE[args.case], *GEN, "-o", str(net)], check=True, env=env,
                           capture_output=True)
            source = ["--net", net]
        else:
            source = FILES[args.case]
        out = work / f"{args.case}_{args.sc}"
        cmd = [args.cosim, "run", *source, "--sc", args.sc, "--out", out, "-q", "--fmu-dir", args.fmu_dir]
        if args.sc == "scd":
            platform = scenario_build.scd_platform_for_build(args.firmware_dir, out, work / "scd_platform.json")
            cmd += ["--platform", platform]
        print(" ".join(str(c) for c in cmd), flush=True)
        r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, env=env)
        if r.returncode != 0:
            print(r.stdout, r.stderr, sep="\n")
            print(f"FAIL  adas-cosim run exited {r.returncode}")
            return 1
        rms = 0.15 if args.sc != "none" else 0.25
        checks = ["route_completed", "off_road_s<=0", "red_light_violations<=0", "ego_collisions<=0",
                  f"rms_offset<={rms}", "not_growing"]
        checks += ["route_length>=1000", "turns_done>=3"]
        if args.case == "motorway":
            checks += ["max_offset_above_100<=0.5", "route_length>=4000"]
        m = subprocess.run([sys.executable, HERE.parent.parent / "scripts" / "drive_metrics.py", out,
                            *[a for c in checks for a in ("--check", c)]], capture_output=True, text=True)
        print(m.stdout, m.stderr, sep="\n")
        print(("ok    " if m.returncode == 0 else "FAIL  ") + f"{args.case} with --sc {args.sc}: " + ", ".join(checks))
        return m.returncode


if __name__ == "__main__":
    sys.exit(main())

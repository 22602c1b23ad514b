#!/usr/bin/python3
"""Writes the ADAS system-configuration scenarios scenarios/{city,country}_{adas,sca,scb,scc,scd}.ssd
(docs/adas-apps.md, "System configurations"): SUMO traffic, the ODE car, the driver model (driver.fmu, model mode,
LKA mode 1) and the ADAS functions, either as the native adas FMU (model in the loop) or as vp.fmu running the
firmware of one configuration (ecu_apps/sc/<sc>/platform.json). The wiring is the same in all ten (DESIGN §4).
Also the mixed-traffic stress scenario scenarios/city_stress_scd.ssd (docs/stress.md): city_scd with the city's
stress demand, SUMO stepping every 100 ms.

    /usr/bin/python3 scenarios/tools/gen_sc_scenarios.py          (from the repository root; rewrites the files)
    /usr/bin/python3 scenarios/tools/gen_sc_scenarios.py --check  (exit 1 if a file differs from what it writes)
"""
import argparse
import pathlib
import sys

NETS = {
    "country": {
        "traffic": [("sumocfg", "String", "country"), ("seed", "Integer", "42"), ("scale", "Real", "0.1"),
                    ("step_length", "Real", "0.02"), ("ego_front_offset", "Real", "1.9")],
        "vehicle": [("vehicle", "String", "car"), ("net", "String", "country"), ("start_edge", "String", "main_e0"),
                    ("start_lane", "Integer", "0"), ("start_pos", "Real", "20"), ("precipitation", "Real", "0"),
                    ("visibility", "Real", "1000")],
        "ego_pos": ("x", "y"),  # the vehicle's reference point; traffic adds ego_front_offset
        "tls": False,
        "stop": "15",
        "where": "the country road (main_e0, 20 m in)",
        # A brisk start (IDM a = 3 m/s², default 1.5): the 15 s test drive reaches 4th gear (ATC: 3500 1/min up).
        "driver": [("max_accel", "Real", "3.0")],
    },
    "city": {
        "traffic": [("sumocfg", "String", "city"), ("seed", "Integer", "42"), ("scale", "Real", "0.1"),
                    ("step_length", "Real", "0.02")],
        "vehicle": [("vehicle", "String", "car"), ("net", "String", "city"), ("start_edge", "String", "n2_5-n3_5"),
                    ("start_lane", "Integer", "0"), ("start_pos", "Real", "10")],
        "ego_pos": ("front_x", "front_y"),
        "tls": True,
        "stop": "60",
        "where": "the city network (edge n2_5-n3_5 as scenarios/city_driver.ssd)",
        "driver": [],
    },
}

# Variants of a <net>_<sc> scenario: traffic parameters replaced, the traffic FMU's step multiple, the stop time.
STRESS = {
    "city_stress_scd": {
        "net": "city", "sc": "scd",
        # the city's stress demand: about 4600 vehicles at once, over 5000 from 45 s on as the insertion backlog and
        # the flows fill the network (docs/stress.md); SUMO costs ≈ 50 ms a step at this level, so it steps every
        # 100 ms (docs/traffic.md "Performance"). 90 s: the ego, queued at the red light n3_5, crosses it at ≈ 61 s.
        "traffic": {"scale": "1", "step_length": "0.1"},
        "traffic_multiple": 50,
        "stop": "90",
        "what": "Mixed-traffic stress (docs/stress.md): the city's stress demand, SUMO every 100 ms.",
    },
}

CONFIGS = {
    "adas": "model in the loop: the LKA and ATC C modules as the native adas FMU",
    "sca": "SCA: LKA and ATC bare metal on one vECU (CAN receive interrupt)",
    "scb": "SCB: LKA and ATC as OSEK tasks on one vECU",
    "scc": "SCC: ATC bare metal on ecu1, LKA bare metal on ecu2 (lka_mode forwarded in ATC_Status)",
    "scd": "SCD: ATC and LKA as OSEK tasks on two vECUs, with inter-vECU CAN traffic",
}

# The ADAS component's inputs and outputs (the vp row of the signal contract, DESIGN §4).
ADAS_IN = [("vehicle", s) for s in ("lane_d_left", "lane_d_right", "lane_width", "road_width", "veh_road_angle",
                                    "seg_rel_yaw", "engine_rpm", "clutch_released")] + \
          [("driver", s) for s in ("throttle", "lka_mode", "lane_select")]
ADAS_OUT = [("steer_adas", "vehicle"), ("adas_steer_active", "vehicle"), ("gear_cmd", "vehicle")]


def params(name, values, indent):
    pad = " " * indent
    lines = [f'{pad}<ssd:ParameterBindings>', f'{pad}  <ssd:ParameterBinding>', f'{pad}    <ssd:ParameterValues>',
             f'{pad}      <ssv:ParameterSet version="1.0" name="{name}">', f'{pad}        <ssv:Parameters>']
    for pname, ptype, value in values:
        lines.append(f'{pad}          <ssv:Parameter name="{pname}"><ssv:{ptype} value="{value}"/></ssv:Parameter>')
    lines += [f'{pad}        </ssv:Parameters>', f'{pad}      </ssv:ParameterSet>', f'{pad}    </ssd:ParameterValues>',
              f'{pad}  </ssd:ParameterBinding>', f'{pad}</ssd:ParameterBindings>']
    return lines


def step_multiple(n, indent):
    pad = " " * indent
    return [f'{pad}<ssd:Annotations>',
            f'{pad}  <ssc:Annotation type="org.adas-cosim.component"><adas:Component stepMultiple="{n}"/></ssc:Annotation>',
            f'{pad}</ssd:Annotations>']


def merged(values, overrides):
    """`values` ([(name, type, value)]) with `overrides` ({name: (type, value)}) replacing or appended in order."""
    out = [(p, overrides[p][0], overrides[p][1]) if p in overrides else (p, ty, v) for p, ty, v in values]
    out += [(p, ty, v) for p, (ty, v) in overrides.items() if p not in {x for x, _, _ in values}]
    return out


def component(name, fmu, values, multiple=None, root=".."):
    lines = [f'      <ssd:Component name="{name}" source="{root}/build/fmus/{fmu}.fmu">']
    if values:
        lines += params(name, values, 8)
    if multiple:
        lines += step_multiple(multiple, 8)
    lines.append('      </ssd:Component>')
    return lines


def connection(a, ac, b, bc):
    return (f'      <ssd:Connection startElement="{a}" startConnector="{ac}" endElement="{b}" '
            f'endConnector="{bc}"/>')


def scenario(net, sc, name=None, variant=None, root="..", path=None):
    """The .ssd text of `net` in configuration `sc`. variant: "traffic" {param: value} replaces traffic parameters;
    "vehicle", "driver" and "adas" {param: (type, value)} replace or add the component's parameters ("adas" only for
    the model in the loop); "stop", "traffic_multiple", "what" (a comment line), "where" (the start, for the comment); "traffic_extra" {param:
    (type, value)} added to the traffic's; "calibration" the vp.fmu's (docs/calibration.md); "connections" more
    (from, output, to, input); "record" the master's record annotation. `root` is the repository root
    relative to the file, `path` the file's path in the repository (for the comment)."""
    n = NETS[net]
    name = name or f"{net}_{sc}"
    variant = variant or {}
    traffic = [(p, ty, variant.get("traffic", {}).get(p, v)) for p, ty, v in n["traffic"]]
    stop = variant.get("stop", n["stop"])
    adas = "adas" if sc == "adas" else "vp"
    path = path or f"scenarios/{name}.ssd"
    run = f"build/bin/adas-cosim run {path}"
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<!-- Generated by scenarios/tools/gen_sc_scenarios.py: edit the generator, not this file.']
    if "what" in variant:
        lines.append(f'     {variant["what"]}')
    lines += [f'     {CONFIGS[sc]} (docs/adas-apps.md "System configurations"), on {variant.get("where", n["where"])}:',
             '     SUMO traffic, the ODE car, the driver model (driver.fmu: throttle, brake, its own steering that LKA',
             '     overrides while active, lka_mode 1, lane_select) and the ADAS functions, which steer the car',
             '     (steer_adas, adas_steer_active) and command its gears (gear_cmd).',
             f'         {run}         (results/{name}/results.csv)',
             '     Runs from any working directory' + (': vp.platform is relative to this file (docs/paths.md). -->' if adas == "vp" else ' (docs/paths.md). -->'),
             f'<ssd:SystemStructureDescription version="1.0" name="{name}"',
             '    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"',
             '    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"',
             '    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"',
             '    xmlns:adas="http://adas-cosim.org/SSP/1">',
             f'  <ssd:System name="{name}">',
             '    <ssd:Elements>']
    traffic += [(p, ty, v) for p, (ty, v) in variant.get("traffic_extra", {}).items()]
    lines += component("traffic", "traffic", traffic, variant.get("traffic_multiple", 10), root)
    lines += component("vehicle", "vehicle", merged(n["vehicle"], variant.get("vehicle", {})), None, root)
    lines += component("driver", "driver", merged([("mode", "String", "model"), ("seed", "Integer", "42"),
                                                   ("scenario", "String", name), ("wheelbase", "Real", "2.65"),
                                                   ("preview", "Real", "10"), ("lka_mode_default", "Integer", "1")]
                                                  + n["driver"], variant.get("driver", {})), 5, root)
    if adas == "adas":
        lines += component("adas", "adas", merged([], variant.get("adas", {})), None, root)
    else:
        vp = [("platform", "String", f"{root}/ecu_apps/sc/{sc}/platform.json")]
        if variant.get("calibration"):
            vp.append(("calibration", "String", variant["calibration"]))
        lines += component("vp", "vp", vp, 1, root)
    lines += ['    </ssd:Elements>', '    <ssd:Connections>']
    px, py = n["ego_pos"]
    c = [("vehicle", px, "traffic", "ego_x"), ("vehicle", py, "traffic", "ego_y"),
         ("vehicle", "yaw", "traffic", "ego_yaw"), ("vehicle", "speed", "traffic", "ego_speed"),
         ("traffic", "leader_gap", "driver", "leader_gap"), ("traffic", "leader_speed", "driver", "leader_speed"),
         ("traffic", "speed_limit", "driver", "speed_limit"), ("traffic", "route_left", "driver", "route_left")]
    if n["tls"]:
        c += [("traffic", "tls_state", "driver", "tls_state"), ("traffic", "tls_dist", "driver", "tls_dist")]
    c += [("vehicle", s, "driver", s) for s in ("speed", "lane_d_left", "lane_d_right", "lane_width",
                                                "veh_road_angle", "road_angle_valid", "lane_index", "yaw",
                                                "engine_rpm", "gear", "clutch_released")]
    c += [("driver", s, "vehicle", s) for s in ("throttle", "brake", "steer_driver")]
    c += [(src, s, adas, s) for src, s in ADAS_IN]
    c += [(adas, s, dst, s) for s, dst in ADAS_OUT]
    c += variant.get("connections", [])
    lines += [connection(*x) for x in c]
    lines += ['    </ssd:Connections>', '  </ssd:System>',
              f'  <ssd:DefaultExperiment startTime="0" stopTime="{stop}">',
              '    <ssd:Annotations>',
              '      <ssc:Annotation type="org.adas-cosim.master"><adas:Master baseStep="2ms"'
              + (f' record="{variant["record"]}"' if variant.get("record") else "") + '/></ssc:Annotation>',
              '    </ssd:Annotations>', '  </ssd:DefaultExperiment>', '</ssd:SystemStructureDescription>']
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(pathlib.Path(__file__).resolve().parent.parent),
                    help="directory to write the .ssd files to (default: scenarios/)")
    ap.add_argument("--check", action="store_true", help="only compare; exit 1 if a file is missing or differs")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    files = {f"{net}_{sc}": scenario(net, sc) for net in NETS for sc in CONFIGS}
    files.update({name: scenario(v["net"], v["sc"], name, v) for name, v in STRESS.items()})
    return write_or_check({out / f"{name}.ssd": text for name, text in files.items()}, args.check,
                          "scenarios/tools/gen_sc_scenarios.py")


def write_or_check(files, check, generator):
    """Writes {path: text}, or with `check` only compares: 1 (listing them) when a file is missing or differs."""
    stale = []
    for path, text in files.items():
        if check:
            if not path.exists() or path.read_text() != text:
                stale.append(str(path))
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
    if stale:
        print(f"not up to date (run {generator}):", *stale, sep="\n  ", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

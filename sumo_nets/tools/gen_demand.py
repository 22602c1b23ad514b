#!/usr/bin/python3
"""Writes the background demand of a network: long random routes, a population that is on the road at t = 0 and
flows that keep it there. Run by the build after netconvert (sumo_nets/CMakeLists.txt):

    gen_demand.py NET.net.xml OUT.rou.xml --vtypes vtypes.add.xml --population 500 --seed 1 --mix car=0.78,...

Design (docs/sumo-nets.md, "Demand"):
- about `--routes` routes, pooled per vehicle class of the mix, each a random walk along the net's connections (straight 60 %, right and left 20 % each; no
  U-turns) of at least `--route-length` metres, or up to a dead end. When the net has fringe edges (starting at a
  dead end) routes start there, else anywhere.
- `--population` vehicles (each defined once) depart at t = 0 at a random free place of a random edge of their route
  (departEdge="random" departPos="random_free"), so a run starts in steady traffic instead of an empty net.
- vehicle types are drawn from `--mix` (ids of --vtypes) per vehicle, routes from the pool of its class.
- flows (one per type and route of its class) replace the vehicles that arrive:
  total rate = population / (mean route length / `--speed`), split by the mix.
The file describes the *stress* level; SUMO's --scale takes a fraction of it (0.01 light, 0.1 normal, 1 stress).
Scaling down keeps each vehicle with probability `scale`; scaling up would duplicate vehicles onto the same edge and
position (SUMO resolves departEdge="random" once per vehicle definition), hence the stress level as the base.
SUMO's --seed then picks which vehicles are kept, departure edges and positions, the probabilistic flows and the
drivers' speed factors. This file itself depends only on --seed.
"""
import argparse
import random
import xml.etree.ElementTree as ET

TURN_WEIGHTS = {"s": 0.6, "r": 0.2, "l": 0.2, "R": 0.2, "L": 0.2}


def load(net_file):
    """Edges (length, lanes, vClasses allowed on some lane), successors with their turn direction, fringe edges."""
    root = ET.parse(net_file).getroot()
    length, lanes, from_node, allowed = {}, {}, {}, {}
    for e in root.iter("edge"):
        if e.get("function") == "internal":
            continue
        ls = list(e.iter("lane"))
        eid = e.get("id")
        length[eid] = float(ls[0].get("length"))
        lanes[eid] = len(ls)
        from_node[eid] = e.get("from")
        allowed[eid] = [(set(l.get("allow", "").split()), set(l.get("disallow", "").split())) for l in ls]
    dead_ends = {j.get("id") for j in root.iter("junction") if j.get("type") == "dead_end"}
    succ = {e: {} for e in length}
    for c in root.iter("connection"):
        a, b = c.get("from"), c.get("to")
        if a in length and b in length and c.get("dir") != "t":
            succ[a][b] = c.get("dir")
    fringe = sorted(e for e in length if from_node[e] in dead_ends)
    return length, lanes, succ, fringe, allowed


def permits(allowed_lanes, vclass):
    for allow, disallow in allowed_lanes:
        if (not allow or vclass in allow) and vclass not in disallow:
            return True
    return False


def walk(rng, start, length, succ, target, ok):
    """A random route from `start` of at least `target` metres along edges `ok` accepts (or up to a dead end)."""
    route = [start]
    total = length[start]
    while total < target:
        options = [(e, d) for e, d in sorted(succ[route[-1]].items()) if ok(e)]
        if not options:
            break
        weights = [TURN_WEIGHTS.get(d, 0.1) for _, d in options]
        nxt = rng.choices([e for e, _ in options], weights)[0]
        route.append(nxt)
        total += length[nxt]
    return route, total


def parse_mix(text):
    mix = []
    for part in text.split(","):
        name, p = part.split("=")
        mix.append((name.strip(), float(p)))
    return mix


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("net")
    p.add_argument("out")
    p.add_argument("--population", type=int, required=True, help="vehicles on the road at t = 0 (at SUMO --scale 1, the stress level)")
    p.add_argument("--routes", type=int, default=200)
    p.add_argument("--route-length", type=float, default=6000.0, help="minimum route length [m]")
    p.add_argument("--speed", type=float, default=8.0, help="expected mean travel speed [m/s] for the flow rates")
    p.add_argument("--mix", required=True, help="vType=probability,... (ids from vtypes.add.xml)")
    p.add_argument("--vtypes", required=True, help="the vtypes.add.xml that defines the types of --mix")
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()

    rng = random.Random(args.seed)
    length, lanes, succ, fringe, allowed = load(args.net)
    mix = parse_mix(args.mix)
    types, probs = [m[0] for m in mix], [m[1] for m in mix]
    vclass = vtype_classes(args.vtypes)
    for t in types:
        if t not in vclass:
            p.error("--mix names vType '%s', which %s does not define" % (t, args.vtypes))

    # One pool of routes per vehicle class of the mix, each valid for its class (heavy vehicles avoid the streets
    # that are closed to them). Every route of a pool gets a share of the pool's vehicles and a flow.
    classes = sorted({vclass[t] for t in types})
    share = {c: sum(p_ for t, p_ in mix if vclass[t] == c) / sum(probs) for c in classes}
    pools, total_length, n_routes = {}, 0.0, 0
    for c in classes:
        ok = (lambda c: lambda e: permits(allowed[e], c))(c)
        starts = [e for e in (fringe if fringe else sorted(length)) if ok(e)]
        weights = [length[e] * lanes[e] for e in starts]
        n = max(4, round(args.routes * share[c]))
        pools[c] = [walk(rng, rng.choices(starts, weights)[0], length, succ, args.route_length, ok) for _ in range(n)]
        total_length += sum(r[1] for r in pools[c])
        n_routes += n
    mean_length = total_length / n_routes
    rate = args.population / (mean_length / args.speed)   # vehicles per second at --scale 1

    route_ids = {}
    with open(args.out, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write('<!-- Generated by sumo_nets/tools/gen_demand.py (seed %d): %d routes of %.0f m on average, '
                '%d vehicles at t = 0, flows of %.3f veh/s in total (at scale 1). -->\n'
                % (args.seed, n_routes, mean_length, args.population, rate))
        f.write('<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
                'xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">\n')
        for c in classes:
            route_ids[c] = []
            for k, (edges, _) in enumerate(pools[c]):
                rid = "%s_%d" % (c, k)
                route_ids[c].append(rid)
                f.write('    <route id="%s" edges="%s"/>\n' % (rid, " ".join(edges)))
        for k in range(args.population):
            t = rng.choices(types, probs)[0]
            # random speeds fit more vehicles in at once than "max" (a standing vehicle needs no braking distance)
            f.write('    <vehicle id="p%d" type="%s" route="%s" depart="0" departEdge="random" '
                    'departPos="random_free" departLane="best" departSpeed="random"/>\n'
                    % (k, t, rng.choice(route_ids[vclass[t]])))
        # flows: per type and route of its class, sharing the class's part of the rate by the type's probability
        k = 0
        for t, p_ in mix:
            c = vclass[t]
            per_flow = rate * (p_ / sum(probs)) / len(route_ids[c])
            for rid in route_ids[c]:
                f.write('    <flow id="f%d" type="%s" route="%s" begin="0" end="86400" probability="%.6f" '
                        'departPos="%s" departLane="best" departSpeed="max"/>\n'
                        % (k, t, rid, per_flow, "base" if fringe else "random_free"))
                k += 1
        f.write('</routes>\n')


def vtype_classes(vtypes_file):
    return {v.get("id"): v.get("vClass", "passenger") for v in ET.parse(vtypes_file).getroot().iter("vType")}


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Finds in a SUMO .net.xml a route a test drive can use, and has SUMO's own router confirm it.

    /usr/bin/python3 tests/nets/check_nets.py NET [--min-length 1000] [--min-turns 3] [--vclass passenger]
        [--from-type T] [--to-type T] [--via-type T] [--via-edge E]... [--no-duarouter] [--keep DIR]

A route is a fastest path (Dijkstra on free-flow travel time, length / speed limit: duarouter's weights but for its
junction costs) between two edges that a passenger car may use, over connections whose lanes it may use. A turn is a
connection whose direction is l, r, L or R (left, right, partly left, partly right; not s or t) at a junction where
the edge before it has more than one successor: bends of a road through a node without a choice are not turns. A
route passes no junction twice. Every pair of edges is tried; the shortest route with at least --min-length metres
and --min-turns turns (and an edge of each --from-type / --to-type / --via-type / --via-edge where given; types
match as substrings, e.g. highway.motorway_link) is printed. Then duarouter routes a trip between its first and last
edge; the check passes when the route duarouter writes meets the same conditions. Exit status 0 when it does, 1 when
no route qualifies or duarouter's does not.

Needs SUMO_HOME (default /usr/share/sumo) for sumolib and duarouter on the PATH.
"""
import argparse
import heapq
import os
import pathlib
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

SUMO_HOME = os.environ.get("SUMO_HOME", "/usr/share/sumo")
sys.path.insert(0, os.path.join(SUMO_HOME, "tools"))
import sumolib  # noqa: E402

TURNS = ("l", "r", "L", "R")


def graph(net, vclass):
    """Edges a vehicle of vclass may use and, for each, its successors with the direction of the connection."""
    usable = {e.getID(): e for e in net.getEdges() if e.getFunction() != "internal" and e.allows(vclass)}
    succ = {}
    for eid, e in usable.items():
        out = []
        for to, conns in e.getOutgoing().items():
            if to.getID() not in usable:
                continue
            ok = [c for c in conns if c.getFromLane().allows(vclass) and c.getToLane().allows(vclass)]
            if ok:
                out.append((to.getID(), ok[0].getDirection()))
        succ[eid] = out
    return usable, succ


def travel_time(e):
    return e.getLength() / max(e.getSpeed(), 0.1)


def describe(path, usable, succ):
    """Length, turns (edge before, direction, junction) and edge types of a path of edge ids."""
    length = sum(usable[e].getLength() for e in path)
    turns = []
    for a, b in zip(path, path[1:]):
        d = dict(succ[a]).get(b)
        if d is None:
            return None  # not connected for this vehicle class
        if d in TURNS and len(succ[a]) > 1:
            turns.append((a, d, usable[a].getToNode().getID()))
    return {"edges": path, "length_m": length, "turns": turns}


def qualifies(r, usable, args):
    if r is None or r["length_m"] < args.min_length or len(r["turns"]) < args.min_turns:
        return False
    nodes = [usable[r["edges"][0]].getFromNode()] + [usable[e].getToNode() for e in r["edges"]]
    if len(set(n.getID() for n in nodes)) < len(nodes):
        return False  # passes a junction twice: a loop round a block, not a drive from A to B
    types = [usable[e].getType() for e in r["edges"]]
    if args.from_type and args.from_type not in types[0]:
        return False
    if args.to_type and args.to_type not in types[-1]:
        return False
    if args.via_type and not any(args.via_type in t for t in types):
        return False
    if any(e not in r["edges"] for e in args.via_edge):
        return False
    return True


def find_route(usable, succ, args):
    """The shortest qualifying fastest path over all pairs of edges, and how many pairs qualified."""
    best, count = None, 0
    for source in sorted(usable):
        if args.from_type and args.from_type not in usable[source].getType():
            continue
        cost, prev = {source: 0.0}, {source: None}
        queue = [(0.0, source)]
        while queue:
            c, e = heapq.heappop(queue)
            if c > cost[e]:
                continue
            for to, _ in succ[e]:
                nc = c + travel_time(usable[to])
                if nc < cost.get(to, float("inf")):
                    cost[to], prev[to] = nc, e
                    heapq.heappush(queue, (nc, to))
        for target in cost:
            if target == source:
                continue
            path, e = [], target
            while e is not None:
                path.append(e)
                e = prev[e]
            r = describe(path[::-1], usable, succ)
            if qualifies(r, usable, args):
                count += 1
                if best is None or r["length_m"] < best["length_m"]:
                    best = r
    return best, count


def duarouter(net_path, route, vclass, keep):
    """The edges duarouter routes a trip from the route's first to its last edge over."""
    d = pathlib.Path(keep) if keep else pathlib.Path(tempfile.mkdtemp(prefix="check_nets_"))
    d.mkdir(parents=True, exist_ok=True)
    trips, out = d / "trips.xml", d / "out.rou.xml"
    trips.write_text(f'<routes>\n    <vType id="car" vClass="{vclass}"/>\n'
                     f'    <trip id="check" type="car" depart="0" from="{route["edges"][0]}" '
                     f'to="{route["edges"][-1]}"/>\n</routes>\n')
    cmd = ["duarouter", "--net-file", str(net_path), "--route-files", str(trips), "-o", str(out),
           "--no-step-log", "true"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0 or not out.exists():
        raise SystemExit(f"{' '.join(cmd)}: failed ({r.returncode})\n{r.stderr}")
    edges = ET.parse(out).getroot().find("vehicle/route").get("edges").split()
    return edges, cmd


def text(r):
    turns = ", ".join(f"{d} at {j}" for _, d, j in r["turns"]) or "none"
    return (f"{r['edges'][0]} -> {r['edges'][-1]}: {r['length_m']:.0f} m, {len(r['turns'])} turns ({turns}), "
            f"{len(r['edges'])} edges\n  " + " ".join(r["edges"]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("net", help="a SUMO .net.xml")
    ap.add_argument("--min-length", type=float, default=1000.0, help="metres (default 1000)")
    ap.add_argument("--min-turns", type=int, default=3, help="turns at junctions (default 3)")
    ap.add_argument("--vclass", default="passenger", help="SUMO vehicle class (default passenger)")
    ap.add_argument("--from-type", help="the first edge's type contains this (e.g. highway.secondary)")
    ap.add_argument("--to-type", help="the last edge's type contains this")
    ap.add_argument("--via-type", help="some edge's type contains this (e.g. highway.motorway_link)")
    ap.add_argument("--via-edge", action="append", default=[], help="the route passes this edge (repeatable)")
    ap.add_argument("--no-duarouter", action="store_true", help="do not confirm the route with duarouter")
    ap.add_argument("--keep", help="write trips.xml and out.rou.xml for duarouter here (default: a temp dir)")
    args = ap.parse_args(argv)
    net = sumolib.net.readNet(args.net)
    usable, succ = graph(net, args.vclass)
    best, count = find_route(usable, succ, args)
    name = pathlib.Path(args.net).name
    if best is None:
        print(f"{name}: FAIL: no route of >= {args.min_length:.0f} m with >= {args.min_turns} turns "
              f"({len(usable)} usable edges)")
        return 1
    print(f"{name}: {count} qualifying routes; the shortest: {text(best)}")
    if args.no_duarouter:
        return 0
    edges, cmd = duarouter(args.net, best, args.vclass, args.keep)
    if edges == best["edges"]:
        print(f"{name}: duarouter routes the trip over the same edges")
        return 0
    theirs = describe(edges, usable, succ)
    ok = qualifies(theirs, usable, args)
    print(f"{name}: duarouter routes it differently, {'still' if ok else 'NOT'} qualifying: "
          + (text(theirs) if theirs else " ".join(edges)))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

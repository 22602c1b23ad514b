#!/usr/bin/python3
"""Turns the ego route (route id "ego") into the lane-centre path a scripted ego drives, as CSV:

    gen_ego_path.py NET.net.xml EGO.rou.xml OUT.csv

Columns: s (m along the path), x, y (net coordinates, m), v (m/s: the speed limit of the lane there; on a junction
the speed netconvert gives the turn). Points are at most 2 m apart. Lanes are chosen backwards from the last edge
(rightmost lane) so that every turn uses a lane that has the connection; where the lane a connection ends in is not
the lane the next connection starts from, the path changes lanes over the middle third of that edge. The path ends
--end-margin metres before the end of the route, so that an ego parked at its end does not stand at a junction.
"""
import argparse
import math
import xml.etree.ElementTree as ET

STEP = 2.0


def points(shape):
    return [tuple(float(v) for v in p.split(",")[:2]) for p in shape.split()]


def resample(pts, step):
    out = [pts[0]]
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        d = math.hypot(x1 - x0, y1 - y0)
        n = max(1, int(math.ceil(d / step)))
        for k in range(1, n + 1):
            out.append((x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n))
    return out


def length(pts):
    return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))


def at(pts, s):
    """Point at arc length s along pts."""
    acc = 0.0
    for a, b in zip(pts, pts[1:]):
        d = math.hypot(b[0] - a[0], b[1] - a[1])
        if acc + d >= s and d > 0:
            f = (s - acc) / d
            return (a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f)
        acc += d
    return pts[-1]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("net")
    p.add_argument("routes")
    p.add_argument("out")
    p.add_argument("--route-id", default="ego")
    p.add_argument("--end-margin", type=float, default=15.0, help="stop this far before the route's end [m]")
    args = p.parse_args()

    net = ET.parse(args.net).getroot()
    lanes = {}  # lane id -> (shape, speed)
    for e in net.iter("edge"):
        for l in e.iter("lane"):
            lanes[l.get("id")] = (points(l.get("shape")), float(l.get("speed")))
    cons = {}   # (from edge, to edge) -> [(fromLane, toLane, via)]
    internal_next = {}  # internal lane -> next internal lane (via chain)
    for c in net.iter("connection"):
        a = c.get("from")
        if a.startswith(":"):
            if c.get("via"):
                internal_next["%s_%s" % (a, c.get("fromLane"))] = c.get("via")
            continue
        cons.setdefault((a, c.get("to")), []).append((int(c.get("fromLane")), int(c.get("toLane")), c.get("via")))

    route = None
    for r in ET.parse(args.routes).getroot().iter("route"):
        if r.get("id") == args.route_id:
            route = r.get("edges").split()
    if not route:
        p.error("%s has no route with id '%s'" % (args.routes, args.route_id))

    # lane choice backwards: lane[k] = lane driven on edge k; arrive[k] = lane a connection delivers onto edge k
    n = len(route)
    lane = [0] * n
    arrive = [0] * n
    via = [None] * n
    for k in range(n - 2, -1, -1):
        options = cons.get((route[k], route[k + 1]))
        if not options:
            p.error("route '%s': edge %s has no connection to %s in %s" % (args.route_id, route[k], route[k + 1],
                                                                          args.net))
        same = [o for o in options if o[1] == lane[k + 1]]
        fl, tl, v = min(same or options)
        lane[k], arrive[k + 1], via[k] = fl, tl, v
    arrive[0] = lane[0]

    path, speeds = [], []

    def add(pts, v):
        pts = resample(pts, STEP)
        if path and math.hypot(pts[0][0] - path[-1][0], pts[0][1] - path[-1][1]) < 1e-6:
            pts = pts[1:]
        path.extend(pts)
        speeds.extend([v] * len(pts))

    for k, e in enumerate(route):
        shape, v = lanes["%s_%d" % (e, lane[k])]
        if arrive[k] != lane[k]:
            # lane change in the middle third of the edge: blend the two lane centres
            other, _ = lanes["%s_%d" % (e, arrive[k])]
            total = min(length(shape), length(other))
            s = 0.0
            pts = []
            while s <= total:
                w = min(1.0, max(0.0, (s - total / 3) / (total / 3)))
                a, b = at(other, s), at(shape, s)
                pts.append((a[0] * (1 - w) + b[0] * w, a[1] * (1 - w) + b[1] * w))
                s += STEP
            pts.append(at(shape, total))
            add(pts, v)
        else:
            add(shape, v)
        lane_id = via[k]
        while lane_id:
            ishape, iv = lanes[lane_id]
            add(ishape, iv)
            lane_id = internal_next.get(lane_id)

    # drop the last --end-margin metres
    total = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(path, path[1:]))
    keep = len(path)
    acc = total
    while keep > 2 and acc > total - args.end_margin:
        acc -= math.hypot(path[keep - 1][0] - path[keep - 2][0], path[keep - 1][1] - path[keep - 2][1])
        keep -= 1
    del path[keep:], speeds[keep:]

    with open(args.out, "w") as f:
        f.write("# ego path of route '%s' in %s: s [m], x [m], y [m], v [m/s] (gen_ego_path.py)\n"
                % (args.route_id, args.net.split("/")[-1]))
        s = 0.0
        prev = path[0]
        for (x, y), v in zip(path, speeds):
            s += math.hypot(x - prev[0], y - prev[1])
            prev = (x, y)
            f.write("%.3f,%.3f,%.3f,%.3f\n" % (s, x, y, v))


if __name__ == "__main__":
    main()

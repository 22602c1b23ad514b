#!/usr/bin/python3
"""Renders a SUMO .net.xml (lanes, junctions by type, polygons, an optional ego route) to a PNG with matplotlib.

    /usr/bin/python3 sumo_nets/tools/render_net.py build/sumo_nets/city/city.net.xml docs/img/city.png \
        --poly build/sumo_nets/city/city.poly.xml --route build/sumo_nets/city/city.ego.rou.xml

Lanes are drawn to scale, coloured by speed limit; junction markers: traffic light, priority, right-before-left.
"""
import argparse
import xml.etree.ElementTree as ET

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402


def points(shape):
    return [tuple(float(v) for v in p.split(",")[:2]) for p in shape.split()]


def speed_colour(v):
    kmh = v * 3.6
    if kmh <= 31:
        return "#2a9d8f"     # 30
    if kmh <= 51:
        return "#264653"     # 50
    if kmh <= 71:
        return "#e9c46a"     # 70
    if kmh <= 81:
        return "#f4a261"     # 80
    return "#e76f51"         # 100


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("net")
    p.add_argument("png")
    p.add_argument("--poly", help="additional file with <poly> elements (buildings)")
    p.add_argument("--route", help="route file whose route 'ego' is drawn")
    p.add_argument("--title", default="")
    p.add_argument("--size", type=float, default=10.0, help="figure width in inches")
    p.add_argument("--bbox", help="x0,y0,x1,y1: draw only this window (a zoom)")
    args = p.parse_args()

    net = ET.parse(args.net).getroot()
    lanes, colours, widths = [], [], []
    lane_shapes = {}
    for edge in net.iter("edge"):
        internal = edge.get("function") == "internal"
        for lane in edge.iter("lane"):
            pts = points(lane.get("shape"))
            lane_shapes[lane.get("id")] = pts
            lanes.append(pts)
            colours.append("#9a9a9a" if internal else speed_colour(float(lane.get("speed"))))
            widths.append(float(lane.get("width", "3.2")))

    xs = [x for pts in lanes for x, _ in pts]
    ys = [y for pts in lanes for _, y in pts]
    if args.bbox:
        x0, y0, x1, y1 = (float(v) for v in args.bbox.split(","))
        xs, ys = [x0, x1], [y0, y1]
    span = max(max(xs) - min(xs), max(ys) - min(ys))
    w_in = args.size
    h_in = w_in * (max(ys) - min(ys) + 0.1 * span) / (max(xs) - min(xs) + 0.1 * span)
    fig, ax = plt.subplots(figsize=(w_in, max(3.0, h_in)), dpi=150)
    pts_per_m = w_in * 72 / (1.1 * (max(xs) - min(xs)))

    if args.poly:
        polys, fills = [], []
        for poly in ET.parse(args.poly).getroot().iter("poly"):
            polys.append(points(poly.get("shape")))
            fills.append(tuple(float(c) for c in poly.get("color", "0.6,0.6,0.6").split(",")[:3]))
        ax.add_collection(PolyCollection(polys, facecolors=fills, edgecolors="none", zorder=1))

    ax.add_collection(LineCollection(lanes, colors=colours, linewidths=[max(1.2, w * pts_per_m) for w in widths],
                                     capstyle="butt", zorder=2))

    if args.route:
        for route in ET.parse(args.route).getroot().iter("route"):
            if route.get("id") != "ego":
                continue
            edges = route.get("edges").split()
            path = []
            for e in edges:
                pts = lane_shapes.get(e + "_0")
                if pts:
                    path.extend(pts)
            if path:
                ax.plot([x for x, _ in path], [y for _, y in path], color="#d62828", linewidth=1.0, zorder=4,
                        linestyle=(0, (4, 2)), label="ego route")
                ax.annotate("start", path[0], color="#d62828", fontsize=8, zorder=5,
                            xytext=(4, 4), textcoords="offset points")

    markers = {"traffic_light": ("o", "#d62828", "traffic light"),
               "priority": ("s", "#555555", "priority"),
               "right_before_left": ("D", "#1d3557", "right before left"),
               "dead_end": ("x", "#000000", "dead end")}
    seen = set()
    for j in net.iter("junction"):
        t = j.get("type")
        if t == "internal" or t not in markers:
            continue
        m, c, label = markers[t]
        ax.plot(float(j.get("x")), float(j.get("y")), marker=m, color=c, markersize=3.2 if t != "traffic_light" else 4.5,
                linestyle="none", zorder=3, label=None if t in seen else label)
        seen.add(t)

    handles, labels = ax.get_legend_handles_labels()
    for kmh, c in ((30, "#2a9d8f"), (50, "#264653"), (70, "#e9c46a"), (80, "#f4a261"), (100, "#e76f51")):
        if any(col == c for col in colours):
            handles.append(Line2D([0], [0], color=c, linewidth=3))
            labels.append("%d km/h" % kmh)
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, framealpha=0.9)
    ax.set_aspect("equal")
    pad = 0.0 if args.bbox else 0.05 * span
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if args.title:
        ax.set_title(args.title)
    ax.grid(True, linewidth=0.3, alpha=0.4)
    fig.tight_layout()
    fig.savefig(args.png)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Writes the foreign road-network inputs of tests/nets/ (README.md there): small_town.osm, motorway.osm and
small_roads.xodr.

The committed files are this script's output; edit the script, not them, and run
    /usr/bin/python3 tests/nets/write_inputs.py [--out tests/nets]
The layouts are tables below in metres (x east, y north); the script only does the arithmetic a person drawing
them would do with a calculator: points along arcs and spirals, metres to degrees, the poses where one OpenDRIVE
geometry ends and the next begins. Nothing here is read from or shared with sumo_nets/.
"""
import argparse
import math
import os

# ---------------------------------------------------------------------------------------------------------------
# OpenStreetMap (API 0.6 XML)

M_PER_DEG_LAT = 111320.0  # close enough for a file whose coordinates only have to look like a town


class Osm:
    """Nodes and ways of one OSM file; nodes by name, ids counted up from `first_id` as an editor would."""

    def __init__(self, lat0, lon0, first_id):
        self.lat0, self.lon0 = lat0, lon0
        self.m_per_deg_lon = M_PER_DEG_LAT * math.cos(math.radians(lat0))
        self.nodes = {}        # name -> (id, lat, lon, tags)
        self.order = []
        self.ways = []
        self.next_id = first_id

    def node(self, name, x, y, **tags):
        if name in self.nodes:
            raise ValueError(f"node {name} twice")
        lat = self.lat0 + y / M_PER_DEG_LAT
        lon = self.lon0 + x / self.m_per_deg_lon
        self.nodes[name] = (self.next_id, lat, lon, tags)
        self.order.append(name)
        self.next_id += 1
        return name

    def points(self, prefix, xy):
        """Unnamed shape nodes along a line: prefix_0, prefix_1, ..."""
        return [self.node(f"{prefix}_{i}", x, y) for i, (x, y) in enumerate(xy)]

    def way(self, names, **tags):
        self.ways.append((names, tags))

    def text(self, generator):
        ids = [self.nodes[n] for n in self.order]
        lats, lons = [i[1] for i in ids], [i[2] for i in ids]
        out = ["<?xml version='1.0' encoding='UTF-8'?>",
               f'<osm version="0.6" generator="{generator}">',
               f'  <bounds minlat="{min(lats):.7f}" minlon="{min(lons):.7f}" maxlat="{max(lats):.7f}" '
               f'maxlon="{max(lons):.7f}"/>']
        for n in self.order:
            i, lat, lon, tags = self.nodes[n]
            head = f'  <node id="{i}" visible="true" version="1" lat="{lat:.7f}" lon="{lon:.7f}"'
            if not tags:
                out.append(head + "/>")
                continue
            out.append(head + ">")
            out += [f'    <tag k="{k.replace("_", ":")}" v="{v}"/>' for k, v in tags.items()]
            out.append("  </node>")
        way_id = 1000 * (self.next_id // 1000 + 1)
        for k, (names, tags) in enumerate(self.ways):
            out.append(f'  <way id="{way_id + k}" visible="true" version="1">')
            out += [f'    <nd ref="{self.nodes[n][0]}"/>' for n in names]
            out += [f'    <tag k="{t.replace("_", ":")}" v="{v}"/>' for t, v in tags.items()]
            out.append("  </way>")
        out.append("</osm>")
        return "\n".join(out) + "\n"


def arc_points(cx, cy, r, a0, a1, step_deg):
    """Points on a circle around (cx, cy) from angle a0 to a1 (degrees, counter-clockwise from east), ends left
    out, about every step_deg."""
    n = max(1, int(round(abs(a1 - a0) / step_deg)))
    return [(cx + r * math.cos(math.radians(a0 + (a1 - a0) * k / n)),
             cy + r * math.sin(math.radians(a0 + (a1 - a0) * k / n))) for k in range(1, n)]


def small_town():
    """About 1.5 km x 1 km around 50.78 N 6.06 E: a primary main street with a signalised crossing, a secondary
    ring road in the south that forks (a Y) into a curved tertiary road (radius 80 m) back to the main street,
    residential streets in the north, a one-way street whose second lane ends, a give-way sign."""
    m = Osm(50.78, 6.06, 1)
    W, J1, J2, J3, E = (m.node("W", 0, 500), m.node("J1", 300, 500),
                        m.node("J2", 700, 500, highway="traffic_signals"), m.node("J3", 1100, 500),
                        m.node("E", 1500, 500))
    SW, J4, J5, F = m.node("SW", 0, 100), m.node("J4", 300, 100), m.node("J5", 700, 100), m.node("F", 950, 100)
    N0, N1, J7, N3, NE = (m.node("N0", 0, 900), m.node("N1", 300, 900), m.node("J7", 700, 900),
                          m.node("N3", 1100, 900), m.node("NE", 1500, 900))
    # the give-way sign on Kirchweg 20 m before the main street, for traffic going north (the way's direction)
    G = m.node("G", 300, 480, highway="give_way", direction="forward")
    LD = m.node("LD", 700, 700)  # Bahnhofstraße north: two lanes up to here, one after
    # the south branch of the fork: 15 degrees right of east for 100 m, then east
    s1 = m.node("S1", 950 + 100 * math.cos(math.radians(15)), 100 - 100 * math.sin(math.radians(15)))
    SE = m.node("SE", 1500, 100 - 100 * math.sin(math.radians(15)))
    # the north branch: 15 degrees left of east, straight, then a left arc of 80 m radius to north, then north
    # to J3; the straight's length puts the arc's end on x = 1100
    r, h = 80.0, math.radians(15)
    straight = (1100 - 950 - r * (1 - math.sin(h))) / math.cos(h)
    ax, ay = 950 + straight * math.cos(h), 100 + straight * math.sin(h)
    cx, cy = ax - r * math.sin(h), ay + r * math.cos(h)   # the arc's centre, left of the heading
    a_start = m.node("B0", ax, ay)
    arc = m.points("Barc", arc_points(cx, cy, r, -90 + 15, 0, 5))
    a_end = m.node("B1", cx + r, cy)
    m.way([W, J1, J2, J3, E], highway="primary", name="Hauptstraße", maxspeed="50", lanes="2")
    m.way([J4, G, J1, N1], highway="residential", name="Kirchweg", maxspeed="30")
    m.way([J5, J2], highway="tertiary", name="Bahnhofstraße", maxspeed="50", lanes="2")
    m.way([J2, LD], highway="tertiary", name="Bahnhofstraße", maxspeed="50", oneway="yes", lanes="2")
    m.way([LD, J7], highway="tertiary", name="Bahnhofstraße", maxspeed="50", oneway="yes", lanes="1")
    m.way([SW, J4, J5, F, s1, SE], highway="secondary", name="Südring", maxspeed="70", lanes="2")
    m.way([F, a_start] + arc + [a_end, J3], highway="tertiary", name="Bogenstraße", maxspeed="50", lanes="2")
    m.way([N0, N1, J7, N3, NE], highway="residential", name="Nordstraße", maxspeed="30")
    m.way([J3, N3], highway="residential", name="Gartenweg", maxspeed="30")
    return m.text("written for the adas tests (tests/nets/write_inputs.py)")


def polyline(start, heading_deg, pieces, step=50.0):
    """Points of a centre line from `start` heading `heading_deg`: pieces ("line", length) or ("arc", radius,
    degrees, + left / - right), sampled about every `step` metres. Returns the points and the headings there."""
    x, y = start
    h = math.radians(heading_deg)
    pts, hs = [(x, y)], [h]
    for p in pieces:
        if p[0] == "line":
            n = max(1, int(round(p[1] / step)))
            for _ in range(n):
                x, y = x + p[1] / n * math.cos(h), y + p[1] / n * math.sin(h)
                pts.append((x, y))
                hs.append(h)
        else:
            r, turn = p[1], math.radians(p[2])
            n = max(1, int(round(r * abs(turn) / step)))
            side = 1 if turn > 0 else -1
            cx, cy = x - side * r * math.sin(h), y + side * r * math.cos(h)
            for k in range(1, n + 1):
                hk = h + turn * k / n
                pts.append((cx + side * r * math.sin(hk), cy - side * r * math.cos(hk)))
                hs.append(hk)
            h += turn
            x, y = pts[-1]
    return pts, hs


def offset(pts, hs, d):
    """The polyline moved d metres to the left of its heading."""
    return [(x - d * math.sin(h), y + d * math.cos(h)) for (x, y), h in zip(pts, hs)]


def bezier(p0, p1, p2, p3, n):
    """Points of a cubic Bézier curve, the ends left out."""
    out = []
    for k in range(1, n):
        t = k / n
        a, b, c, d = (1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t * t * (1 - t), t ** 3
        out.append((a * p0[0] + b * p1[0] + c * p2[0] + d * p3[0], a * p0[1] + b * p1[1] + c * p2[1] + d * p3[1]))
    return out


def motorway():
    """A dual-carriageway motorway of 4.06 km near 50.80 N 6.10 E (3 lanes each way, 130 km/h, curves of 1200 m
    and 1000 m radius) and a secondary road parallel to it 250 m to the south; an on-ramp from that road onto the
    eastbound carriageway, an off-ramp from it to a local road back to the parallel road, and a half diamond for
    the westbound carriageway at a road that bridges the motorway (no shared node where it crosses)."""
    m = Osm(50.80, 6.10, 1)
    centre, hs = polyline((0, 0), 0, [("line", 1500), ("arc", 1200, 12), ("line", 800), ("arc", 1000, -12),
                                      ("line", 1300)])
    east = offset(centre, hs, -12.0)   # right-hand traffic: the eastbound carriageway is on the south side
    west = offset(centre, hs, 12.0)
    ramps = {18: "merge", 64: "diverge"}     # sample points of the eastbound carriageway where its ramps meet it
    east_names = [m.node(f"EB_{ramps.get(k, k)}", x, y) for k, (x, y) in enumerate(east)]
    ramps = {18: "merge", 29: "diverge"}     # and of the westbound one (x = 900 and 1450)
    west_names = [m.node(f"WB_{ramps.get(k, k)}", x, y) for k, (x, y) in enumerate(west)]
    # the parallel road, two-way; the on-ramp leaves it at x = 300 and merges at EB_merge (x = 900) with the
    # carriageway's heading
    mx, my = east[18]
    L0, L_ramp, L_bridge = m.node("L0", -400, -250), m.node("L_ramp", 300, -250), m.node("L_bridge", 1200, -250)
    on_ramp = m.points("ON", bezier((300, -250), (500, -200), (650, my), (mx, my), 16))
    # the off-ramp leaves at EB_diverge and ends 380 m on and 60 m to the right, where a local road goes back
    # south to the parallel road
    dx, dy = east[64]
    dh = hs[64]
    ex, ey = dx + 380 * math.cos(dh) + 60 * math.sin(dh), dy + 380 * math.sin(dh) - 60 * math.cos(dh)
    off_ramp = m.points("OFF", bezier((dx, dy), (dx + 150 * math.cos(dh), dy + 150 * math.sin(dh)),
                                      (ex - 120, ey), (ex, ey), 12))
    X = m.node("X", ex, ey)
    L_local, L1 = m.node("L_local", ex + 150, -250), m.node("L1", ex + 400, -250)
    # the bridge road at x = 1200 and the westbound ramps meeting it at NB_j, 120 m north of the motorway
    BR_s, BR_n = m.node("BR_s", 1200, -40), m.node("BR_n", 1200, 40)
    NB_j, N_end = m.node("NB_j", 1200, 120), m.node("N_end", 1200, 450)
    wx, wy = west[29]
    wb_off = m.points("WOFF", bezier((wx, wy), (wx - 100, wy), (1300, 120), (1200, 120), 8))
    wx, wy = west[18]
    wb_on = m.points("WON", bezier((1200, 120), (1100, 120), (1050, wy), (wx, wy), 8))
    m.way(east_names, highway="motorway", ref="A 99", oneway="yes", lanes="3", maxspeed="130")
    m.way(list(reversed(west_names)), highway="motorway", ref="A 99", oneway="yes", lanes="3", maxspeed="130")
    m.way([L0, L_ramp, L_bridge, L_local, L1], highway="secondary", name="Landstraße", maxspeed="70", lanes="2")
    m.way([L_ramp] + on_ramp + ["EB_merge"], highway="motorway_link", oneway="yes", lanes="1", maxspeed="80")
    m.way(["EB_diverge"] + off_ramp + [X], highway="motorway_link", oneway="yes", lanes="1", maxspeed="80")
    m.way([X, L_local], highway="tertiary", name="Gewerbestraße", maxspeed="50", lanes="2")
    m.way([L_bridge, BR_s], highway="tertiary", name="Brückenstraße", maxspeed="50", lanes="2")
    m.way([BR_s, BR_n], highway="tertiary", name="Brückenstraße", maxspeed="50", lanes="2", bridge="yes",
          layer="1")
    m.way([BR_n, NB_j, N_end], highway="tertiary", name="Brückenstraße", maxspeed="50", lanes="2")
    m.way(["WB_diverge"] + wb_off + [NB_j], highway="motorway_link", oneway="yes", lanes="1", maxspeed="60")
    m.way([NB_j] + wb_on + ["WB_merge"], highway="motorway_link", oneway="yes", lanes="1", maxspeed="80")
    return m.text("written for the adas tests (tests/nets/write_inputs.py)")


# ---------------------------------------------------------------------------------------------------------------
# OpenDRIVE 1.4

def advance(x, y, h, kind, length, k0=0.0, k1=0.0):
    """The pose after a geometry: line, arc (curvature k0) or spiral (k0 to k1), by Simpson's rule."""
    n = 2000

    def kappa(s):
        return k0 + (k1 - k0) * s / length if kind == "spiral" else k0 if kind == "arc" else 0.0

    def heading(s):
        return h + (k0 * s + (k1 - k0) * s * s / (2 * length) if kind == "spiral" else kappa(0) * s)

    ds = length / n
    sx = sy = 0.0
    for i in range(n + 1):
        w = 1 if i in (0, n) else 4 if i % 2 else 2
        a = heading(i * ds)
        sx += w * math.cos(a)
        sy += w * math.sin(a)
    return x + sx * ds / 3, y + sy * ds / 3, heading(length)


class Road:
    """Reference line from (x, y, heading) built of pieces; lanes by lane section."""

    def __init__(self, rid, name, x, y, h, junction="-1"):
        self.id, self.name, self.junction = rid, name, junction
        self.geoms = []
        self.x, self.y, self.h = x, y, h
        self.s = 0.0
        self.pred = self.succ = None
        self.sections = []       # (s, left lanes, right lanes): lanes as (id, width record(s), mark, links)
        self.elevation = [(0.0, 0.0, 0.0, 0.0, 0.0)]
        self.lane_offset = [(0.0, 0.0, 0.0, 0.0, 0.0)]

    def add(self, kind, length, k0=0.0, k1=0.0):
        self.geoms.append((self.s, self.x, self.y, self.h, length, kind, k0, k1))
        self.x, self.y, self.h = advance(self.x, self.y, self.h, kind, length, k0, k1)
        self.s += length
        return self

    def xml(self):
        o = [f'  <road name="{self.name}" length="{self.s:.6f}" id="{self.id}" junction="{self.junction}">']
        if self.pred or self.succ:
            o.append("    <link>")
            for tag, link in (("predecessor", self.pred), ("successor", self.succ)):
                if link:
                    cp = f' contactPoint="{link[2]}"' if link[2] else ""
                    o.append(f'      <{tag} elementType="{link[0]}" elementId="{link[1]}"{cp}/>')
            o.append("    </link>")
        o.append('    <type s="0.0" type="town"><speed max="50" unit="km/h"/></type>')
        o.append("    <planView>")
        for s, x, y, h, length, kind, k0, k1 in self.geoms:
            o.append(f'      <geometry s="{s:.6f}" x="{x:.6f}" y="{y:.6f}" hdg="{h:.9f}" length="{length:.6f}">')
            if kind == "line":
                o.append("        <line/>")
            elif kind == "arc":
                o.append(f'        <arc curvature="{k0:.9f}"/>')
            else:
                o.append(f'        <spiral curvStart="{k0:.9f}" curvEnd="{k1:.9f}"/>')
            o.append("      </geometry>")
        o.append("    </planView>")
        o.append("    <elevationProfile>")
        o += [f'      <elevation s="{s:.6f}" a="{a:.6f}" b="{b:.9f}" c="{c:.12f}" d="{d:.15f}"/>'
              for s, a, b, c, d in self.elevation]
        o.append("    </elevationProfile>")
        o.append("    <lateralProfile/>")
        o.append("    <lanes>")
        o += [f'      <laneOffset s="{s:.6f}" a="{a:.6f}" b="{b:.9f}" c="{c:.12f}" d="{d:.15f}"/>'
              for s, a, b, c, d in self.lane_offset]
        for s, left, right, centre_mark in self.sections:
            o.append(f'      <laneSection s="{s:.6f}">')
            if left:
                o.append("        <left>")
                o += lanes_xml(left)
                o.append("        </left>")
            o.append("        <center>")
            o.append('          <lane id="0" type="none" level="false">')
            o.append(mark_xml(centre_mark))
            o.append("          </lane>")
            o.append("        </center>")
            if right:
                o.append("        <right>")
                o += lanes_xml(right)
                o.append("        </right>")
            o.append("      </laneSection>")
        o.append("    </lanes>")
        o.append("  </road>")
        return o


def mark_xml(mark):
    kind, colour = mark
    lane_change = {"solid": "none", "broken": "both", "solid solid": "none", "none": "both"}[kind]
    width = "0.12" if kind != "none" else "0.0"
    return (f'            <roadMark sOffset="0.0" type="{kind}" weight="standard" color="{colour}" '
            f'width="{width}" laneChange="{lane_change}"/>')


def lanes_xml(lanes):
    o = []
    for lane in lanes:
        lid, kind, widths, mark, links = lane
        o.append(f'          <lane id="{lid}" type="{kind}" level="false">')
        if links:
            o.append("            <link>")
            if links[0] is not None:
                o.append(f'              <predecessor id="{links[0]}"/>')
            if links[1] is not None:
                o.append(f'              <successor id="{links[1]}"/>')
            o.append("            </link>")
        for off, a, b, c, d in widths:
            o.append(f'            <width sOffset="{off:.6f}" a="{a:.6f}" b="{b:.9f}" c="{c:.12f}" '
                     f'd="{d:.15f}"/>')
        o.append(mark_xml(mark))
        o.append("          </lane>")
    return o


def const(w):
    return [(0.0, w, 0.0, 0.0, 0.0)]


def cubic_step(v0, v1, length):
    """a + c s² + d s³ going from v0 to v1 over `length` with zero slope at both ends."""
    dv = v1 - v0
    return (v0, 0.0, 3 * dv / length ** 2, -2 * dv / length ** 3)


def two_way(road, w_left, w_right, left_mark=("solid", "standard"), right_mark=("solid", "standard"),
            centre=("broken", "standard")):
    road.sections.append((0.0, [(1, "driving", const(w_left), left_mark, None)],
                          [(-1, "driving", const(w_right), right_mark, None)], centre))


JUNCTION_ARM = 15.0  # m from a junction's centre to where its arms' roads begin (right turns: 13.25 m radius)
LANE_W = 3.5


def small_roads():
    """Seven roads and three junctions (A: 4-way at the origin, B: T at (800, 0), C: T at (1200, 0)), right-hand
    traffic, one driving lane each way:
      1 west leg        (-400, 0) -> A, a line at a 1.5 % down-grade towards A, shoulders (not imported)
      2 south leg       A -> 300 m south, a line
      3 A -> B          a line with a right lane added after A (width 0 -> 3.5 m) and dropped before B
                        (3.5 m -> 0) and a laneOffset that moves the lanes 0.5 m left and back in between
      4 A -> B north    north from A, spiral-arc-spiral (radius 200 m) right, east, the same right, south into
                        B: about 1.4 km with a crest of 7 m (a grade of at most 1.5 %)
      5 B -> C          a line, 3.75 m lanes
      6 south leg of C  line, spiral-arc-spiral (radius 100 m, 45 degrees left), line; 3.25 m lanes
      7 east leg of C   line, arc (radius 300 m, 20 degrees left), line
    Junctions join their arms with one connecting road per turn (a line of 30 m straight on, a quarter circle
    of 15 m radius for a turn); no U-turns."""
    d = JUNCTION_ARM
    roads = []
    r1 = Road("1", "west leg", -400.0, 0.0, 0.0).add("line", 400 - d)
    r1.elevation = [(0.0, 0.015 * r1.s, -0.015, 0.0, 0.0)]
    r1.succ = ("junction", "1", None)
    shoulder = [(0.0, 1.0, 0.0, 0.0, 0.0)]
    r1.sections.append((0.0, [(2, "shoulder", shoulder, ("none", "standard"), None),
                              (1, "driving", const(LANE_W), ("solid", "standard"), None)],
                        [(-1, "driving", const(LANE_W), ("solid", "standard"), None),
                         (-2, "shoulder", shoulder, ("none", "standard"), None)], ("solid", "yellow")))
    roads.append(r1)

    r2 = Road("2", "south leg", 0.0, -d, -math.pi / 2).add("line", 300)
    r2.pred = ("junction", "1", None)
    two_way(r2, LANE_W, LANE_W)
    roads.append(r2)

    r3 = Road("3", "A-B", d, 0.0, 0.0).add("line", 800 - 2 * d)
    r3.pred, r3.succ = ("junction", "1", None), ("junction", "2", None)
    left = [(1, "driving", const(LANE_W), ("solid", "standard"), None)]
    grow, shrink = cubic_step(0.0, LANE_W, 60.0), cubic_step(LANE_W, 0.0, 100.0)
    r3.sections += [
        (0.0, left, [(-1, "driving", const(LANE_W), ("solid", "standard"), None)], ("solid", "standard")),
        (30.0, left, [(-1, "driving", const(LANE_W), ("broken", "standard"), None),
                      (-2, "driving", [(0.0, grow[0], grow[1], grow[2], grow[3])], ("solid", "standard"), None)],
         ("solid", "standard")),
        (90.0, left, [(-1, "driving", const(LANE_W), ("broken", "standard"), None),
                      (-2, "driving", const(LANE_W), ("solid", "standard"), None)], ("solid", "standard")),
        (500.0, left, [(-1, "driving", const(LANE_W), ("broken", "standard"), None),
                       (-2, "driving", [(0.0, shrink[0], shrink[1], shrink[2], shrink[3])],
                        ("solid", "standard"), None)], ("solid", "standard")),
        (600.0, left, [(-1, "driving", const(LANE_W), ("solid", "standard"), None)], ("broken", "standard"))]
    up, down = cubic_step(0.0, 0.5, 50.0), cubic_step(0.5, 0.0, 50.0)
    r3.lane_offset = [(0.0, 0.0, 0.0, 0.0, 0.0), (150.0, up[0], up[1], up[2], up[3]), (200.0, 0.5, 0, 0, 0),
                      (300.0, down[0], down[1], down[2], down[3]), (350.0, 0.0, 0.0, 0.0, 0.0)]
    roads.append(r3)

    # road 4: the middle straight is as long as needed for the end to come out at B's north arm (800, d)
    k, ls = 1 / 200.0, 50.0
    arc_len = 200.0 * (math.pi / 2 - k * ls)   # each spiral turns k * ls / 2

    def build4(middle):
        r = Road("4", "A-B north", 0.0, d, math.pi / 2).add("line", 150)
        r.add("spiral", ls, 0.0, -k).add("arc", arc_len, -k).add("spiral", ls, -k, 0.0).add("line", middle)
        r.add("spiral", ls, 0.0, -k).add("arc", arc_len, -k).add("spiral", ls, -k, 0.0).add("line", 150)
        return r
    r4 = build4(100.0)
    r4 = build4(100.0 + (800.0 - r4.x))
    half = r4.s / 2
    up, down = cubic_step(0.0, 7.0, half), cubic_step(7.0, 0.0, half)
    r4.elevation = [(0.0,) + up, (half,) + down]
    r4.pred, r4.succ = ("junction", "1", None), ("junction", "2", None)
    two_way(r4, LANE_W, LANE_W)
    roads.append(r4)

    r5 = Road("5", "B-C", 800 + d, 0.0, 0.0).add("line", 400 - 2 * d)
    r5.pred, r5.succ = ("junction", "2", None), ("junction", "3", None)
    two_way(r5, 3.75, 3.75)
    roads.append(r5)

    r6 = Road("6", "south leg of C", 1200.0, -d, -math.pi / 2).add("line", 150)
    r6.add("spiral", 40, 0.0, 0.01).add("arc", 100 * (math.pi / 4 - 0.4), 0.01).add("spiral", 40, 0.01, 0.0)
    r6.add("line", 200)
    r6.pred = ("junction", "3", None)
    two_way(r6, 3.25, 3.25)
    roads.append(r6)

    r7 = Road("7", "east leg of C", 1200 + d, 0.0, 0.0).add("line", 100).add("arc", 300 * math.radians(20), 1 / 300)
    r7.add("line", 150)
    r7.pred = ("junction", "3", None)
    two_way(r7, LANE_W, LANE_W)
    roads.append(r7)

    # arms: (road, contact point at the junction, the lane driving in, the lane driving out, heading into the
    # junction, the arm's point)
    def arm(road, contact):
        if contact == "end":
            return (road.id, "end", -1, 1, road.h, (road.x, road.y))
        x0, y0, h0 = road.geoms[0][1], road.geoms[0][2], road.geoms[0][3]
        return (road.id, "start", 1, -1, h0 + math.pi, (x0, y0))
    junctions = [("1", "A", [arm(r1, "end"), arm(r2, "start"), arm(r3, "start"), arm(r4, "start")]),
                 ("2", "B", [arm(r3, "end"), arm(r4, "end"), arm(r5, "start")]),
                 ("3", "C", [arm(r5, "end"), arm(r6, "start"), arm(r7, "start")])]
    connecting, junction_xml = [], []
    next_id = 100
    for jid, jname, arms in junctions:
        junction_xml.append(f'  <junction name="{jname}" id="{jid}">')
        n_conn = 0
        for a in arms:
            for b in arms:
                if a is b:
                    continue
                h_in, h_out = a[4], b[4] + math.pi   # leaving through b: opposite to b's way in
                turn = math.remainder(h_out - h_in, 2 * math.pi)
                (xa, ya) = a[5]
                c = Road(str(next_id), f"{jname} {a[0]}-{b[0]}", xa, ya, math.remainder(h_in, 2 * math.pi), jid)
                if abs(turn) < 0.1:
                    c.add("line", 2 * d)
                else:
                    side = 1 if turn > 0 else -1
                    c.add("arc", d * math.pi / 2, side / d)
                c.pred = ("road", a[0], a[1])
                c.succ = ("road", b[0], b[1])
                c.sections.append((0.0, [], [(-1, "driving", const(LANE_W), ("none", "standard"),
                                              (a[2], b[3]))], ("none", "standard")))
                err = math.hypot(c.x - b[5][0], c.y - b[5][1])
                if err > 1e-3:
                    raise SystemExit(f"junction {jname}: connecting road {a[0]}->{b[0]} misses by {err:.3f} m")
                connecting.append(c)
                junction_xml.append(f'    <connection id="{n_conn}" incomingRoad="{a[0]}" connectingRoad="{c.id}" '
                                    f'contactPoint="start">')
                junction_xml.append(f'      <laneLink from="{a[2]}" to="-1"/>')
                junction_xml.append("    </connection>")
                n_conn += 1
                next_id += 1
        junction_xml.append("  </junction>")
    every = roads + connecting
    xs = [g[1] for r in every for g in r.geoms] + [r.x for r in every]
    ys = [g[2] for r in every for g in r.geoms] + [r.y for r in every]
    out = ['<?xml version="1.0" encoding="UTF-8"?>', "<OpenDRIVE>",
           f'  <header revMajor="1" revMinor="4" name="small_roads" version="1.00" date="2026-12-22" '
           f'north="{max(ys):.3f}" south="{min(ys):.3f}" east="{max(xs):.3f}" west="{min(xs):.3f}" '
           f'vendor="adas tests (tests/nets/write_inputs.py)"/>']
    for r in every:
        out += r.xml()
    out += junction_xml
    out.append("</OpenDRIVE>")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)), help="directory to write into")
    args = ap.parse_args()
    for name, text in (("small_town.osm", small_town()), ("motorway.osm", motorway()),
                       ("small_roads.xodr", small_roads())):
        with open(os.path.join(args.out, name), "w", encoding="utf-8") as f:
            f.write(text)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""What happened to the ego and to the traffic in a run (docs/stress.md, "The event report").

Reads RESULTS_DIR/results.csv (and summary.json when there is one) as `adas-cosim run` writes them and computes

  ego      min gap to its leader (traffic.leader_gap, -1 = none ignored), time with a gap below --gap-threshold,
           lane departures (a seen lane line nearer than --half-width to the measuring point, from
           vehicle.lane_d_left/right: count and total time), red-light violations (the stop line crossed while the
           light was red: tls_dist goes from at most --stop-line-window metres to none (-1) or jumps up to the next
           light, and tls_state was 3 just before), collisions (traffic.ego_collisions), distance, speeds, time off
           the road and the fraction of the time on it (vehicle.on_road);
  route    the driver's route: its length (driver.route_length), the progress along it in the last row
           (driver.route_progress), the fraction done, whether it was completed (progress at most
           --route-complete-margin short of the length, or driver.route_done true in the last row), the turns taken
           (driver.turns_done in the last row);
  path     the lateral offset from the route's path (driver.path_offset, m, left positive) while the ego moves
           faster than 1 m/s (vehicle.speed) and is not changing lanes (driver.lane_changing 1, when there is that
           column): RMS (time-weighted) and max |offset|, overall and per speed band (below 60 km/h, 60 to 100,
           100 and more); and whether it oscillates with a growing amplitude (`growing`): the time at more than
           20 m/s (again without lane changes) is cut into consecutive windows of 10 s of such time (a last,
           shorter one left out) and the peak |offset| of each is taken; growing when there are at least three
           windows, the mean of the last third of the peaks (at least one) exceeds that of the first third by more
           than 50 % and by more than 0.1 m, and somewhere at least three consecutive windows have strictly
           increasing peaks;
  traffic  teleports and collisions (the run's totals), peak and mean background vehicles, the mean speed of the
           background vehicles (traffic.mean_speed weighted by traffic.vehicles over time);
  run      status, simulated and wall time, real-time factor (summary.json).

Each row of results.csv stands for the time until the next row. Writes RESULTS_DIR/metrics.json and
RESULTS_DIR/metrics.md unless --json / --md name other files; prints the markdown.

  scripts/drive_metrics.py RESULTS_DIR [--json OUT] [--md OUT] [--traffic traffic] [--vehicle vehicle]
                           [--driver driver] [--route-end-window 20] [--route-complete-margin 30]
                           [--check CHECK]...

Checks (for end-to-end tests): each --check is a metric's name, alone for a yes/no metric that must be yes, or
followed by <=, <, >=, > or == and a number; e.g.
  --check route_completed --check 'max_offset<=0.5' --check 'rms_offset<=0.25' --check 'off_road_s<=0'
  --check 'red_light_violations<=0' --check 'ego_collisions<=0' --check not_growing
A metric the run did not measure (its columns are not in results.csv) fails its check. The exit status is 1 when a
check fails, each failure printed to stderr as "results.csv: check failed: NAME = VALUE, wanted OP THRESHOLD";
the checks and their results are in metrics.json ("checks") and metrics.md. Names:
  yes/no   route_completed, not_growing (the path offset's oscillation), stopped_at_route_end
  numbers  completion (0..1), route_length [m], turns_done, rms_offset, max_offset [m], rms_offset_below_60,
           max_offset_below_60, rms_offset_60_100, max_offset_60_100, rms_offset_above_100, max_offset_above_100 [m, by km/h],
           off_road_s, on_road_fraction, red_light_violations, ego_collisions, lane_departures, min_gap [m],
           distance [m], teleports
"""
import argparse
import csv
import json
import math
import operator
import pathlib
import re
import sys

import adas_metrics

RED = 3
JUMP = 2.0  # [m] tls_dist growing by more than this is the next light, not the same one


def read_header(path):
    with open(path, newline="") as f:
        return next(csv.reader(f), [])


def read_columns(path, wanted):
    """The columns of results.csv that exist among `wanted`, as lists of floats (true/false as 1/0)."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise SystemExit(f"{path}: empty file (was the run stopped before its first step?)")
        index = {name: i for i, name in enumerate(header)}
        if "time" not in index:
            raise SystemExit(f"{path}: no 'time' column (not a results.csv of adas-cosim run)")
        present = [c for c in wanted if c in index]
        cols = {c: [] for c in present}
        for line, row in enumerate(reader, start=2):
            if not row:
                continue
            for c in present:
                v = row[index[c]]
                try:
                    cols[c].append(1.0 if v == "true" else 0.0 if v == "false" else float(v))
                except ValueError:
                    raise SystemExit(f"{path}:{line}: column {c}: '{v}' is not a number")
    return cols


def durations(time):
    """How long each row stands for: until the next row; the last row as long as the one before it."""
    n = len(time)
    if n < 2:
        return [0.0] * n
    dt = [time[i + 1] - time[i] for i in range(n - 1)]
    dt.append(dt[-1])
    return dt


def intervals(flags, time, dt):
    """Maximal runs of True: (start time, duration) each."""
    out = []
    start = None
    length = 0.0
    for f, t, d in zip(flags, time, dt):
        if f:
            if start is None:
                start, length = t, 0.0
            length += d
        elif start is not None:
            out.append((start, length))
            start = None
    if start is not None:
        out.append((start, length))
    return out


def gap_metrics(gap, time, dt, threshold):
    seen = [(g, t) for g, t in zip(gap, time) if g >= 0]
    if not seen:
        return {"min_gap_m": None, "min_gap_time_s": None, "time_gap_below_threshold_s": 0.0,
                "gap_threshold_m": threshold}
    g_min, t_min = min(seen)
    below = float(sum(d for g, d in zip(gap, dt) if 0 <= g < threshold))
    return {"min_gap_m": g_min, "min_gap_time_s": t_min, "time_gap_below_threshold_s": below,
            "gap_threshold_m": threshold}


def departure_metrics(d_left, d_right, time, dt, half_width):
    def near(d):
        return 0 <= d < half_width
    flags = [near(l) or near(r) for l, r in zip(d_left, d_right)]
    runs = intervals(flags, time, dt)
    return {"lane_departures": len(runs), "lane_departure_time_s": float(sum(d for _, d in runs)),
            "lane_departure_starts_s": [t for t, _ in runs], "half_width_m": half_width}


def red_light_metrics(tls_dist, tls_state, time, window):
    """Stop lines crossed: tls_dist was in [0, window] and then is -1 or larger (the next light). Red crossings are
    violations; yellow ones are counted apart."""
    violations, yellow, crossed = [], 0, 0
    prev_d, prev_s = None, None
    for d, s, t in zip(tls_dist, tls_state, time):
        # the next light: none, or farther by more than a jitter of the distance (standing at the line it wobbles
        # by millimetres)
        if prev_d is not None and 0 <= prev_d <= window and (d < 0 or d > prev_d + JUMP):
            crossed += 1
            if prev_s == RED:
                violations.append(t)
            elif prev_s == 2:
                yellow += 1
        prev_d, prev_s = d, s
    return {"stop_lines_crossed": crossed, "red_light_violations": len(violations),
            "red_light_violation_times_s": violations, "yellow_crossings": yellow, "stop_line_window_m": window}


def off_road_metrics(on_road, time, dt):
    runs = intervals([v == 0 for v in on_road], time, dt)
    total = sum(dt)
    on = sum(d for v, d in zip(on_road, dt) if v != 0)
    return {"off_road_time_s": float(sum(d for _, d in runs)), "off_road_starts_s": [t for t, _ in runs],
            "on_road_fraction": on / total if total > 0 else (1.0 if on_road and on_road[0] != 0 else 0.0)}


def route_metrics(length, progress, done, turns, margin):
    """The route as the driver reports it in the last row (columns that are missing are None): completed when the
    progress is at least `margin` short of the length, or when the driver says it is done."""
    L, P, D = last(length), last(progress), last(done)
    by_progress = L is not None and P is not None and P >= L - margin
    completed = None if L is None and D is None else bool(by_progress or (D is not None and D != 0))
    return {"length_m": L, "progress_m": P, "completion": P / L if L and P is not None and L > 0 else None,
            "completed": completed, "done_flag": None if D is None else D != 0, "turns_done": as_int(last(turns)),
            "complete_margin_m": margin}


def route_end_metrics(route_left, speed, time, window):
    """The end of the route: the least distance left (-1, unknown, ignored), the distance left in the last row, and
    whether the run ends with the ego standing (below 0.1 m/s) at most `window` before the end, since when (rows with
    the distance unknown do not interrupt the standstill: SUMO teleports an ego that stood 300 s, docs/traffic.md)."""
    seen = [r for r in route_left if r >= 0]
    at_end = [0 <= r <= window and abs(v) < 0.1 for r, v in zip(route_left, speed)]
    stopped = bool(at_end) and at_end[-1]
    since = None
    if stopped:
        k = len(at_end) - 1
        while k > 0 and abs(speed[k - 1]) < 0.1 and (at_end[k - 1] or route_left[k - 1] < 0):
            k -= 1
        since = time[k]
    return {"route_left_min_m": min(seen) if seen else None,
            "route_left_end_m": route_left[-1] if route_left and route_left[-1] >= 0 else None,
            "stopped_at_route_end": stopped, "route_end_stop_time_s": since, "route_end_window_m": window}


SPEED_BANDS = (("below_60", 0.0, 60.0), ("60_100", 60.0, 100.0), ("above_100", 100.0, math.inf))  # km/h, [from, to)


def offset_stats(rows):
    """RMS (time-weighted) and max |offset| of (offset, duration) rows, and their time."""
    t = sum(d for _, d in rows)
    if not rows or t <= 0:
        return {"rms_m": None, "max_m": None, "time_s": 0.0}
    return {"rms_m": math.sqrt(sum(o * o * d for o, d in rows) / t), "max_m": max(abs(o) for o, _ in rows),
            "time_s": float(t)}


def path_metrics(offset, speed, changing, dt, min_speed=1.0):
    """The offset from the route's path while moving faster than min_speed and not changing lanes (speed or
    changing None: no such column, every row counts)."""
    n = len(offset)
    moving = [speed is None or abs(speed[k]) > min_speed for k in range(n)]
    lane_change = [changing is not None and changing[k] != 0 for k in range(n)]
    counted = [k for k in range(n) if moving[k] and not lane_change[k]]
    out = offset_stats([(offset[k], dt[k]) for k in counted])
    out = {"offset_rms_m": out["rms_m"], "offset_max_m": out["max_m"], "counted_time_s": out["time_s"],
           "lane_change_time_s": float(sum(dt[k] for k in range(n) if moving[k] and lane_change[k])),
           "min_speed_m_s": min_speed, "by_speed_km_h": {}}
    if speed is not None:
        for name, lo, hi in SPEED_BANDS:
            out["by_speed_km_h"][name] = offset_stats([(offset[k], dt[k]) for k in counted
                                                       if lo <= abs(speed[k]) * 3.6 < hi])
    return out


def oscillation_metrics(offset, speed, changing, dt, min_speed=20.0, window=10.0, growth=0.5, min_rise=0.1,
                        rising_windows=3):
    """Peaks of |offset| in consecutive windows of `window` seconds of the time above min_speed (lane changes
    left out), and whether they grow (the module's docstring, "path")."""
    peaks, acc, peak = [], 0.0, 0.0
    for k, o in enumerate(offset):
        if speed[k] <= min_speed or (changing is not None and changing[k] != 0):
            continue
        acc += dt[k]
        peak = max(peak, abs(o))
        if acc >= window * (1 - 1e-9):
            peaks.append(peak)
            acc, peak = 0.0, 0.0
    n = len(peaks)
    third = max(1, n // 3)
    first = sum(peaks[:third]) / third if peaks else None
    end = sum(peaks[-third:]) / third if peaks else None
    run = best = 1 if peaks else 0
    for a, b in zip(peaks, peaks[1:]):
        run = run + 1 if b > a else 1
        best = max(best, run)
    growing = (n >= 3 and end > first * (1 + growth) and end - first > min_rise and best >= rising_windows)
    return {"speed_above_m_s": min_speed, "window_s": window, "peaks_m": peaks, "first_peaks_mean_m": first,
            "last_peaks_mean_m": end, "longest_rising_run": best, "growing": bool(growing)}


def last(col):
    return col[-1] if col else None


def as_int(v):
    return None if v is None else int(round(v))


def metrics(results_dir, traffic="traffic", vehicle="vehicle", gap_threshold=2.0, half_width=0.9,
            stop_line_window=5.0, route_end_window=20.0, driver="driver", route_complete_margin=30.0, reference=None):
    """The report of one results directory as a dict (what metrics.json holds)."""
    results_dir = pathlib.Path(results_dir)
    csv_path = results_dir / "results.csv"
    if not csv_path.exists():
        raise SystemExit(f"{csv_path}: not found (give the --out directory of an adas-cosim run)")
    T, V, D = traffic + ".", vehicle + ".", driver + "."
    names = ["time", T + "leader_gap", T + "tls_state", T + "tls_dist", T + "vehicles", T + "collisions",
             T + "teleports", T + "mean_speed", T + "ego_collisions", T + "route_left", V + "lane_d_left",
             V + "lane_d_right", V + "speed", V + "x", V + "y", V + "on_road", D + "route_length",
             D + "route_progress", D + "route_done", D + "turns_done", D + "path_offset", D + "lane_changing",
             V + "accel_lat", V + "lane_index", V + "gear", V + "engine_rpm", V + "clutch_released", D + "steer_driver"]
    header = read_header(csv_path)
    adas_columns = {k: next((h for h in header if h.endswith("." + k)), None) for k in ("steer_adas", "adas_steer_active")}
    names += [h for h in adas_columns.values() if h]
    c = read_columns(csv_path, names)
    time = c["time"]
    dt = durations(time)
    out = {"results_dir": str(results_dir), "rows": len(time),
           "simulated_s": (time[-1] - time[0]) if time else 0.0}

    ego = {}
    if T + "leader_gap" in c:
        ego.update(gap_metrics(c[T + "leader_gap"], time, dt, gap_threshold))
    if V + "lane_d_left" in c and V + "lane_d_right" in c:
        ego.update(departure_metrics(c[V + "lane_d_left"], c[V + "lane_d_right"], time, dt, half_width))
    if T + "tls_dist" in c and T + "tls_state" in c:
        ego.update(red_light_metrics(c[T + "tls_dist"], c[T + "tls_state"], time, stop_line_window))
    ego["collisions"] = as_int(last(c.get(T + "ego_collisions", [])))
    if V + "speed" in c and c[V + "speed"]:
        sp = c[V + "speed"]
        total = sum(dt)
        ego["mean_speed_m_s"] = sum(v * d for v, d in zip(sp, dt)) / total if total > 0 else sp[0]
        ego["max_speed_m_s"] = max(sp)
    if V + "on_road" in c:
        ego.update(off_road_metrics(c[V + "on_road"], time, dt))
    if T + "route_left" in c and V + "speed" in c:
        ego.update(route_end_metrics(c[T + "route_left"], c[V + "speed"], time, route_end_window))
    if V + "x" in c and V + "y" in c:
        xs, ys = c[V + "x"], c[V + "y"]
        ego["distance_m"] = sum(math.hypot(xs[i + 1] - xs[i], ys[i + 1] - ys[i]) for i in range(len(xs) - 1))
    out["ego"] = ego

    if any(D + n in c for n in ("route_length", "route_progress", "route_done", "turns_done")):
        out["route"] = route_metrics(c.get(D + "route_length", []), c.get(D + "route_progress", []),
                                     c.get(D + "route_done", []), c.get(D + "turns_done", []), route_complete_margin)

    if D + "path_offset" in c:
        speed, changing = c.get(V + "speed"), c.get(D + "lane_changing")
        out["path"] = path_metrics(c[D + "path_offset"], speed, changing, dt)
        if speed is not None:
            out["path"]["oscillation"] = oscillation_metrics(c[D + "path_offset"], speed, changing, dt)

    tr = {"teleports": as_int(last(c.get(T + "teleports", []))),
          "collisions": as_int(last(c.get(T + "collisions", [])))}
    if T + "vehicles" in c and c[T + "vehicles"]:
        n = c[T + "vehicles"]
        tr["peak_vehicles"] = int(max(n))
        tr["peak_vehicles_time_s"] = time[n.index(max(n))]
        # from the first traffic step on: before it SUMO has not run and reports 0
        started = [i for i, t in enumerate(time) if t > time[0]]
        w = sum(dt[i] for i in started)
        tr["mean_vehicles"] = sum(n[i] * dt[i] for i in started) / w if w > 0 else float(n[0])
        if T + "mean_speed" in c:
            v = c[T + "mean_speed"]
            weight = sum(n[i] * dt[i] for i in started)
            tr["mean_speed_m_s"] = sum(v[i] * n[i] * dt[i] for i in started) / weight if weight > 0 else None
    out["traffic"] = tr

    if V + "lane_d_left" in c and V + "lane_d_right" in c and V + "speed" in c:
        lane = adas_metrics.lane_metrics(c[V + "lane_d_left"], c[V + "lane_d_right"], c[V + "speed"], time, dt,
                                         half_width)
        if V + "lane_index" in c:
            lane.update(adas_metrics.lane_index_metrics(c[V + "lane_index"]))
        if V + "accel_lat" in c:
            lane.update(adas_metrics.jerk_metrics(c[V + "accel_lat"], c[V + "speed"], time))
        lane.update(adas_metrics.steering_metrics(c.get(adas_columns["steer_adas"]), c.get(adas_columns["adas_steer_active"]),
                                                  c.get(D + "steer_driver"), dt))
        out["lane"] = lane
    if V + "gear" in c:
        out["transmission"] = adas_metrics.transmission_metrics(c[V + "gear"], c.get(V + "engine_rpm"),
                                                                c.get(V + "clutch_released"), c.get(V + "speed"), time)
    if T + "leader_gap" in c and V + "speed" in c:
        ego.update(adas_metrics.time_gap_metrics(c[T + "leader_gap"], c[V + "speed"], time))
    firmware = adas_metrics.firmware_metrics(results_dir)
    if firmware is not None:
        out["firmware"] = firmware
    if reference is not None:
        ref_csv = pathlib.Path(reference) / "results.csv"
        if not ref_csv.exists():
            raise SystemExit(f"{ref_csv}: not found (--reference names the run to compare with)")
        compared = ["vehicle.lane_d_left", "vehicle.lane_d_right", "vehicle.speed", "vehicle.gear", "vehicle.lane_index"]
        run_cols = read_columns(csv_path, ["time"] + compared)
        ref_cols = read_columns(ref_csv, ["time"] + compared)
        out["compare"] = adas_metrics.compare_metrics(run_cols, ref_cols, half_width)
        out["compare"]["reference"] = str(reference)

    summary_path = results_dir / "summary.json"
    if summary_path.exists():
        s = json.loads(summary_path.read_text())
        out["run"] = {k: s.get(k) for k in ("system", "status", "simulated_s", "wall_s", "real_time_factor",
                                             "steps", "threads")}
    return out


def fmt(v, unit="", digits=2):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}{unit}"
    return f"{v}{unit}"


def route_end_text(e):
    if "stopped_at_route_end" not in e:
        return "–"
    if not e["stopped_at_route_end"]:
        return "no"
    return f"yes, {fmt(e['route_left_end_m'], ' m', 1)} before it since {fmt(e['route_end_stop_time_s'], ' s', 1)}"


def pct(v):
    return "–" if v is None else f"{100 * v:.1f} %"


def completed_text(rt):
    if rt.get("completed") is None:
        return "–"
    if not rt["completed"]:
        return "no"
    return "yes" + (" (the driver says done)" if rt.get("done_flag") else "")


def offset_text(rms, peak, time):
    if rms is None:
        return "–"
    return f"{fmt(rms, ' m')} / {fmt(peak, ' m')} over {fmt(time, ' s', 1)}"


def oscillation_text(o):
    if not o:
        return "–"
    if not o["peaks_m"]:
        return "no window (never long enough above it)"
    peaks = " ".join(f"{p:.2f}" for p in o["peaks_m"][:12]) + (" …" if len(o["peaks_m"]) > 12 else "")
    return f"{'**growing**' if o['growing'] else 'not growing'}: peaks {peaks} m"


def markdown(m):
    """metrics.md: tables of the ego, its route and the traffic, and the run's speed."""
    e, t, r, rt = m["ego"], m["traffic"], m.get("run", {}), m.get("route", {})
    p = m.get("path", {})
    band = p.get("by_speed_km_h", {})
    title = r.get("system") or pathlib.Path(m["results_dir"]).name
    lines = [f"# Drive metrics: {title}", "",
             f"{fmt(m['simulated_s'], ' s', 1)} simulated ({m['rows']} rows of results.csv)" +
             (f", {fmt(r.get('wall_s'), ' s', 1)} wall time, real-time factor {fmt(r.get('real_time_factor'), '', 3)}"
              f", status {r.get('status')}" if r else "") + ".", "",
             "| ego | value |", "|---|---|",
             f"| min gap to the leader | {fmt(e.get('min_gap_m'), ' m')}"
             + (f" (at {fmt(e.get('min_gap_time_s'), ' s', 1)})" if e.get("min_gap_m") is not None else "") + " |",
             f"| time with a gap below {fmt(e.get('gap_threshold_m'), ' m', 1)} | "
             f"{fmt(e.get('time_gap_below_threshold_s'), ' s')} |",
             f"| lane departures (a line nearer than {fmt(e.get('half_width_m'), ' m')}) | "
             f"{fmt(e.get('lane_departures'))}, {fmt(e.get('lane_departure_time_s'), ' s')} in total |",
             f"| stop lines crossed | {fmt(e.get('stop_lines_crossed'))} "
             f"({fmt(e.get('yellow_crossings'))} at yellow) |",
             f"| red-light violations | {fmt(e.get('red_light_violations'))}"
             + ("" if not e.get("red_light_violation_times_s") else
                " (at " + ", ".join(fmt(x, " s", 1) for x in e["red_light_violation_times_s"]) + ")") + " |",
             f"| collisions of the ego | {fmt(e.get('collisions'))} |",
             f"| time off the road | {fmt(e.get('off_road_time_s'), ' s')} |",
             f"| time on the road | {pct(e.get('on_road_fraction'))} |",
             f"| least distance to the end of the route | {fmt(e.get('route_left_min_m'), ' m')} |",
             f"| stopped at the end of the route | {route_end_text(e)} |",
             f"| distance driven | {fmt(e.get('distance_m'), ' m', 0)} |",
             f"| mean / max speed | {fmt(e.get('mean_speed_m_s'), ' m/s')} / {fmt(e.get('max_speed_m_s'), ' m/s')} |",
             "", "| route | value |", "|---|---|",
             f"| length / progress at the end | {fmt(rt.get('length_m'), ' m', 0)} / "
             f"{fmt(rt.get('progress_m'), ' m', 0)} ({pct(rt.get('completion'))}) |",
             "| completed" + (f" (within {fmt(rt['complete_margin_m'], ' m', 0)} of the end)" if rt else "")
             + f" | {completed_text(rt)} |",
             f"| turns taken | {fmt(rt.get('turns_done'))} |",
             f"| offset from the path, RMS / max (moving, not changing lanes) | "
             f"{offset_text(p.get('offset_rms_m'), p.get('offset_max_m'), p.get('counted_time_s'))} |"]
    for name, label in (("below_60", "below 60 km/h"), ("60_100", "60–100 km/h"), ("above_100", "100 km/h and more")):
        b = band.get(name, {})
        lines.append(f"| … {label} | {offset_text(b.get('rms_m'), b.get('max_m'), b.get('time_s'))} |")
    o = p.get("oscillation")
    lines += [f"| oscillation above {fmt(o['speed_above_m_s'] if o else 20.0, ' m/s', 0)} "
              f"({fmt(o['window_s'] if o else 10.0, ' s', 0)} windows) | {oscillation_text(o)} |",
              "", "| traffic | value |", "|---|---|",
              f"| background vehicles, peak | {fmt(t.get('peak_vehicles'))}"
              + (f" (at {fmt(t.get('peak_vehicles_time_s'), ' s', 1)})" if t.get("peak_vehicles") is not None else "")
              + " |",
              f"| background vehicles, mean | {fmt(t.get('mean_vehicles'), '', 0)} |",
              f"| mean speed of the background vehicles | {fmt(t.get('mean_speed_m_s'), ' m/s')} |",
              f"| collisions | {fmt(t.get('collisions'))} |",
              f"| teleports | {fmt(t.get('teleports'))} |", ""]
    return "\n".join(lines)


# --check: the metrics a check can name, where metrics.json has them, and whether they are yes/no
CHECKS = {
    "route_completed": (("route", "completed"), "bool"),
    "not_growing": (("path", "oscillation", "growing"), "not"),
    "stopped_at_route_end": (("ego", "stopped_at_route_end"), "bool"),
    "completion": (("route", "completion"), "number"),
    "route_length": (("route", "length_m"), "number"),
    "turns_done": (("route", "turns_done"), "number"),
    "rms_offset": (("path", "offset_rms_m"), "number"),
    "max_offset": (("path", "offset_max_m"), "number"),
    "off_road_s": (("ego", "off_road_time_s"), "number"),
    "on_road_fraction": (("ego", "on_road_fraction"), "number"),
    "red_light_violations": (("ego", "red_light_violations"), "number"),
    "ego_collisions": (("ego", "collisions"), "number"),
    "lane_departures": (("ego", "lane_departures"), "number"),
    "min_gap": (("ego", "min_gap_m"), "number"),
    "distance": (("ego", "distance_m"), "number"),
    "teleports": (("traffic", "teleports"), "number"),
}
CHECKS.update({
    # lane keeping (docs/testing.md "Metrics")
    "max_lane_offset": (("lane", "max_abs_offset_m"), "number"),
    "rms_lane_offset": (("lane", "rms_offset_m"), "number"),
    "min_ttlc": (("lane", "min_ttlc_s"), "number"),
    "max_lateral_jerk": (("lane", "max_abs_lateral_jerk_m_s3"), "number"),
    "max_lateral_accel": (("lane", "max_abs_lateral_accel_m_s2"), "number"),
    "lka_max_steer": (("lane", "lka_max_abs_steer_rad"), "number"),
    "lane_index_changes": (("lane", "lane_index_changes"), "number"),
    "max_lane_index": (("lane", "max_lane_index"), "number"),
    "lka_steering_fraction": (("lane", "lka_steering_fraction"), "number"),
    "lka_active_fraction": (("lane", "lka_active_fraction"), "number"),
    "driver_max_steer": (("lane", "driver_max_abs_steer_rad"), "number"),
    # transmission
    "max_gear": (("transmission", "max_gear"), "number"),
    "min_gear_after_max": (("transmission", "min_gear_after_max"), "number"),
    "upshifts": (("transmission", "upshifts"), "number"),
    "downshifts": (("transmission", "downshifts"), "number"),
    "shifts": (("transmission", "shifts"), "number"),
    "max_engine_rpm": (("transmission", "max_engine_rpm"), "number"),
    "min_engine_rpm": (("transmission", "min_engine_rpm_clutch_closed"), "number"),
    # the leader
    "min_time_gap": (("ego", "min_time_gap_s"), "number"),
    "max_speed": (("ego", "max_speed_m_s"), "number"),
    # firmware (SCA-SCD)
    "deadline_misses": (("firmware", "deadline_misses"), "number"),
    "task_jobs": (("firmware", "jobs"), "number"),
    "can_load": (("firmware", "can_load_max"), "number"),
    # against the reference run (--reference: model in the loop)
    "lane_offset_diff": (("compare", "max_lane_offset_diff_m"), "number"),
    "gear_mismatch_s": (("compare", "gear_mismatch_s"), "number"),
    "speed_diff": (("compare", "max_speed_diff_m_s"), "number"),
})
for _band, _, _ in SPEED_BANDS:
    CHECKS[f"rms_offset_{_band}"] = (("path", "by_speed_km_h", _band, "rms_m"), "number")
    CHECKS[f"max_offset_{_band}"] = (("path", "by_speed_km_h", _band, "max_m"), "number")
OPS = {"<=": operator.le, "<": operator.lt, ">=": operator.ge, ">": operator.gt, "==": operator.eq}


def parse_check(text):
    """'max_offset<=0.5' -> (text, 'max_offset', '<=', 0.5); 'route_completed' -> (text, name, None, None)."""
    mt = re.fullmatch(r"\s*([a-z0-9_]+)\s*(?:(<=|>=|==|<|>)\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?))?\s*",
                      text)
    if not mt:
        raise argparse.ArgumentTypeError(f"'{text}': not NAME or NAME<=NUMBER (<, >=, >, == too)")
    name, op, value = mt.group(1), mt.group(2), mt.group(3)
    if name not in CHECKS:
        raise argparse.ArgumentTypeError(f"'{text}': no metric {name} (one of {', '.join(CHECKS)})")
    kind = CHECKS[name][1]
    if kind == "number" and op is None:
        raise argparse.ArgumentTypeError(f"'{text}': {name} is a number: give a threshold, e.g. {name}<=0")
    if kind != "number" and op is not None:
        raise argparse.ArgumentTypeError(f"'{text}': {name} is yes/no: name it alone")
    return text.strip(), name, op, None if value is None else float(value)


def check_value(m, name):
    """The value a check compares: a number, True/False, or None when the run did not measure it."""
    path, kind = CHECKS[name]
    v = m
    for key in path:
        v = v.get(key) if isinstance(v, dict) else None
    if v is None or kind == "number":
        return v
    return (not v) if kind == "not" else bool(v)


def run_checks(m, checks):
    """Each check's value and whether it passed."""
    out = []
    for text, name, op, threshold in checks:
        v = check_value(m, name)
        passed = v is True if op is None else v is not None and OPS[op](v, threshold)
        out.append({"check": text, "metric": name, "value": v,
                    "wanted": "yes" if op is None else f"{op} {threshold:g}", "passed": bool(passed)})
    return out


FIRMWARE_GROUP = "firmware"  # evaluated only for runs with firmware (a task trace or vp_stats.json)
COMPARE_GROUP = "compare"    # evaluated only with --reference


def parse_criteria(path):
    """A criteria file (docs/testing.md "Criteria files"): '[group]' lines open a group, every other line that is
    not blank or a '#' comment is a check of that group, e.g. 'max_lane_offset <= 0.3'. Returns [(group, line
    number, check)]; a bad line raises SystemExit naming the file and line."""
    out, group = [], None
    try:
        text = pathlib.Path(path).read_text()
    except OSError as e:
        raise SystemExit(f"{path}: cannot read the criteria file: {e.strerror}")
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        mt = re.fullmatch(r"\[\s*([A-Za-z0-9_ -]+?)\s*\]", line)
        if mt:
            group = mt.group(1)
            continue
        if line.startswith("["):
            raise SystemExit(f"{path}:{number}: '{line}': a group is '[name]' (letters, digits, spaces, - and _)")
        if group is None:
            raise SystemExit(f"{path}:{number}: '{line}' comes before the first [group] line")
        try:
            out.append((group, number, parse_check(line)))
        except argparse.ArgumentTypeError as e:
            raise SystemExit(f"{path}:{number}: {e}")
    if not out:
        raise SystemExit(f"{path}: no criteria (lines such as 'max_lane_offset <= 0.3' under a [group] line)")
    return out


def run_criteria(m, criteria, path):
    """Each criterion's result; the firmware group is skipped without firmware, compare without a reference."""
    out = []
    for group, number, check in criteria:
        skipped = ((group == FIRMWARE_GROUP and "firmware" not in m) or (group == COMPARE_GROUP and "compare" not in m))
        if skipped:
            r = {"check": check[0], "metric": check[1], "value": None, "passed": True,
                 "wanted": "yes" if check[2] is None else f"{check[2]} {check[3]:g}"}
        else:
            r = run_checks(m, [check])[0]
        r.update({"group": group, "line": number, "file": str(path),
                  "status": "skipped" if skipped else "pass" if r["passed"] else "fail"})
        out.append(r)
    return out


def check_text(c):
    v = c["value"]
    shown = ("not measured (no such columns in results.csv)" if v is None else ("yes" if v else "no")
             if isinstance(v, bool) else f"{v:g}" if isinstance(v, (int, float)) else str(v))
    return f"{c['metric']} = {shown}, wanted {c['wanted']}"


def checks_markdown(checks):
    if not checks:
        return ""
    lines = ["| check | result |", "|---|---|"]
    lines += [f"| `{c['check']}` | {'pass' if c['passed'] else '**FAIL**'}: {check_text(c)} |" for c in checks]
    return "\n".join(lines) + "\n"


def criteria_markdown(criteria):
    lines = ["| group | criterion | result |", "|---|---|---|"]
    for c in criteria:
        result = {"pass": "pass", "fail": "**FAIL**", "skipped": "skipped"}[c["status"]]
        detail = "" if c["status"] == "skipped" else ": " + check_text(c)
        lines.append(f"| {c['group']} | `{c['check']}` | {result}{detail} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results_dir", nargs="?",
                    help="the --out directory of an adas-cosim run (results.csv, summary.json)")
    ap.add_argument("--json", help="where to write the metrics as JSON (default RESULTS_DIR/metrics.json)")
    ap.add_argument("--md", help="where to write the markdown report (default RESULTS_DIR/metrics.md)")
    ap.add_argument("--traffic", default="traffic", help="the traffic component's name (default traffic)")
    ap.add_argument("--vehicle", default="vehicle", help="the ego vehicle component's name (default vehicle)")
    ap.add_argument("--driver", default="driver", help="the driver model component's name (default driver)")
    ap.add_argument("--gap-threshold", type=float, default=2.0, help="gap to the leader counted as too close [m]")
    ap.add_argument("--half-width", type=float, default=0.9,
                    help="a lane line nearer than this to the measuring point is a departure [m] (half the car)")
    ap.add_argument("--stop-line-window", type=float, default=5.0,
                    help="tls_dist at most this before it disappears counts as crossing the stop line [m]")
    ap.add_argument("--route-end-window", type=float, default=20.0,
                    help="standing at most this before the end of the route counts as stopped at its end [m]")
    ap.add_argument("--route-complete-margin", type=float, default=30.0,
                    help="progress at most this short of the route's length counts as completed [m]")
    ap.add_argument("--criteria", metavar="FILE",
                    help="a criteria file (groups of checks, docs/testing.md): each is evaluated into metrics.json "
                         "\"criteria\"; exit 1 when one fails")
    ap.add_argument("--validate", action="store_true",
                    help="with --criteria: only check the file's syntax and names (no RESULTS_DIR needed)")
    ap.add_argument("--plots", metavar="DIR",
                    help="with --criteria: a PNG per failing criterion into DIR (its signal, threshold and worst moment)")
    ap.add_argument("--reference", metavar="DIR",
                    help="another run of the same scenario (e.g. model in the loop) to compare traces with")
    ap.add_argument("--check", action="append", type=parse_check, default=[], metavar="CHECK",
                    help="NAME (yes/no metrics) or NAME<=NUMBER (<, >=, >, ==): fail (exit 1) unless it holds; "
                         "repeatable; the names are listed above")
    args = ap.parse_args(argv)
    criteria = parse_criteria(args.criteria) if args.criteria else None
    if args.validate:
        if not criteria:
            ap.error("--validate needs --criteria FILE")
        print(f"{args.criteria}: {len(criteria)} criteria in {len({g for g, _, _ in criteria})} groups")
        return 0
    if not args.results_dir:
        ap.error("RESULTS_DIR is needed (the --out directory of an adas-cosim run)")
    m = metrics(args.results_dir, args.traffic, args.vehicle, args.gap_threshold, args.half_width,
                args.stop_line_window, args.route_end_window, args.driver, args.route_complete_margin,
                args.reference)
    d = pathlib.Path(args.results_dir)
    json_path = pathlib.Path(args.json) if args.json else d / "metrics.json"
    md_path = pathlib.Path(args.md) if args.md else d / "metrics.md"
    if args.check:
        m["checks"] = run_checks(m, args.check)
    if criteria:
        m["criteria"] = run_criteria(m, criteria, args.criteria)
        if args.plots:
            import verdict_plots
            header = read_header(d / "results.csv")
            lka = next((h for h in header if h.endswith(".steer_adas")), None)
            verdict_plots.plot_failures(d, m, m["criteria"], args.plots, read_columns, lka)
    json_path.write_text(json.dumps(m, indent=2) + "\n")
    text = markdown(m) + ("\n" + checks_markdown(m["checks"]) if args.check else "")
    if criteria:
        text += "\n" + criteria_markdown(m["criteria"])
    md_path.write_text(text)
    print(text, end="")
    failed = [c for c in m.get("checks", []) if not c["passed"]]
    for c in failed:
        print(f"{d / 'results.csv'}: check failed: {check_text(c)}", file=sys.stderr)
    failed_criteria = [c for c in m.get("criteria", []) if c["status"] == "fail"]
    for c in failed_criteria:
        print(f"{c['file']}:{c['line']}: [{c['group']}] failed: {check_text(c)}", file=sys.stderr)
    return 1 if failed or failed_criteria else 0


if __name__ == "__main__":
    sys.exit(main())

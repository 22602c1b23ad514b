"""What the ADAS functions did in a run: lane keeping (offset from the lane centre, time to line crossing, lateral
jerk, steering), the transmission (gears, shifts, engine speed), the distance to the leader in time, and for
firmware configurations the OSEK tasks' deadlines (task traces) and the CAN bus load (vp_stats.json). Also the
differences between two runs of one scenario (model in the loop against a firmware configuration).

drive_metrics.py puts these into metrics.json ("lane", "transmission", "firmware", "compare"; docs/testing.md has
every name). Each row of results.csv stands for the time until the next row.
"""
import bisect
import json
import math
import pathlib

import task_trace

MIN_SPEED = 5.0        # [m/s] lane keeping is judged above this (parking and creeping do not count)
LAT_SPEED_MIN = 0.02   # [m/s] slower drifts towards a line give no time to line crossing (it would be "never")
NEAR_LINE = 0.3         # [m] compare_metrics leaves out the moments the measuring point is this near a line
NEVER = 1e9            # [s] the time to line crossing of a run that never drifted towards a line (JSON has no inf)
DERIVATIVE_WINDOW = 0.1  # [s] lateral speed and jerk: differences over this window (the camera's 2 ms jitter)


def windowed_derivative(values, time, window=DERIVATIVE_WINDOW):
    """d(values)/dt as the centred difference over `window`; None where a value is None or the window leaves the run."""
    n = len(values)
    out = [None] * n
    half = window / 2
    for k in range(n):
        a = bisect.bisect_left(time, time[k] - half)
        b = bisect.bisect_right(time, time[k] + half) - 1
        if a >= k or b <= k or values[a] is None or values[b] is None or values[k] is None:
            continue
        out[k] = (values[b] - values[a]) / (time[b] - time[a])
    return out


def lane_metrics(d_left, d_right, speed, time, dt, half_width, min_speed=MIN_SPEED):
    """Offset from the lane centre, (d_right - d_left) / 2, left positive, where both lines are seen and the ego is
    faster than min_speed; time to line crossing: the distance of the car's side (half_width from the measuring
    point) to the line it moves towards, over its lateral speed (the offset's derivative)."""
    n = len(time)
    offset = [(r - l) / 2 if l >= 0 and r >= 0 and abs(v) > min_speed else None
              for l, r, v in zip(d_left, d_right, speed)]
    rows = [(o, dt[k]) for k, o in enumerate(offset) if o is not None]
    total = sum(d for _, d in rows)
    out = {"min_speed_m_s": min_speed, "counted_time_s": total, "max_abs_offset_m": None, "rms_offset_m": None,
           "max_abs_offset_time_s": None, "min_ttlc_s": None, "min_ttlc_time_s": None, "half_width_m": half_width}
    if rows and total > 0:
        k_max = max((k for k in range(n) if offset[k] is not None), key=lambda k: abs(offset[k]))
        out["max_abs_offset_m"] = abs(offset[k_max])
        out["max_abs_offset_time_s"] = time[k_max]
        out["rms_offset_m"] = math.sqrt(sum(o * o * d for o, d in rows) / total)
    lateral = windowed_derivative(offset, time)
    best = None
    for k in range(n):
        v = lateral[k]
        if v is None or abs(v) < LAT_SPEED_MIN:
            continue
        gap = (d_left[k] - half_width) if v > 0 else (d_right[k] - half_width)
        ttlc = max(gap, 0.0) / abs(v)
        if best is None or ttlc < best[0]:
            best = (ttlc, time[k])
    if best:
        out["min_ttlc_s"], out["min_ttlc_time_s"] = best
    elif rows:
        out["min_ttlc_s"] = NEVER  # never drifted towards a line
    return out


def lane_index_metrics(lane_index):
    """Lane changes as the camera counts lanes (vehicle.lane_index, -1 unknown ignored): how often the index changed
    and the highest index."""
    seen = [int(round(v)) for v in lane_index if v >= 0]
    changes = sum(1 for a, b in zip(seen, seen[1:]) if a != b)
    return {"lane_index_changes": changes, "max_lane_index": max(seen) if seen else None}


def jerk_metrics(accel_lat, speed, time, min_speed=MIN_SPEED):
    """Peak |d(accel_lat)/dt| above min_speed."""
    accel = [a if abs(v) > min_speed else None for a, v in zip(accel_lat, speed)]
    jerk = windowed_derivative(accel, time)
    seen = [(abs(j), time[k]) for k, j in enumerate(jerk) if j is not None]
    if not seen:
        return {"max_abs_lateral_jerk_m_s3": None, "max_abs_lateral_jerk_time_s": None}
    j, t = max(seen)
    return {"max_abs_lateral_jerk_m_s3": j, "max_abs_lateral_jerk_time_s": t,
            "max_abs_lateral_accel_m_s2": max(abs(a) for a in accel if a is not None)}


def steering_metrics(steer_adas, active, steer_driver, dt):
    """What the LKA steered: its peak |output|, the share of the time it was active, and the driver's peak."""
    out = {}
    if steer_adas is not None:
        out["lka_max_abs_steer_rad"] = max((abs(s) for s in steer_adas), default=None)
        total = sum(dt)
        out["lka_steering_time_s"] = float(sum(d for s, d in zip(steer_adas, dt) if abs(s) > 1e-4))
        out["lka_steering_fraction"] = out["lka_steering_time_s"] / total if total > 0 else None
    if active is not None:
        total = sum(dt)
        out["lka_active_fraction"] = sum(d for a, d in zip(active, dt) if a != 0) / total if total > 0 else None
    if steer_driver is not None:
        out["driver_max_abs_steer_rad"] = max((abs(s) for s in steer_driver), default=None)
    return out


def transmission_metrics(gear, rpm, clutch_released, speed, time):
    """Gears while driving forward: the highest, the lowest after the highest was reached (down again), up- and
    downshifts, the sequence (consecutive repeats merged), and the engine speed's range with the clutch closed."""
    seq, ups, downs = [], 0, 0
    for g in gear:
        g = int(round(g))
        if g <= 0:
            continue
        if seq and g != seq[-1]:
            if g > seq[-1]:
                ups += 1
            else:
                downs += 1
        if not seq or g != seq[-1]:
            seq.append(g)
    out = {"gear_sequence": seq[:200], "upshifts": ups, "downshifts": downs, "shifts": ups + downs,
           "max_gear": max(seq) if seq else None, "min_gear_after_max": None}
    if seq:
        top = seq.index(max(seq))
        out["min_gear_after_max"] = min(seq[top:])
    if rpm is not None and rpm:
        out["max_engine_rpm"] = max(rpm)
        closed = [r for k, r in enumerate(rpm)
                  if (clutch_released is None or clutch_released[k] != 0) and (speed is None or abs(speed[k]) > 1.0)]
        out["min_engine_rpm_clutch_closed"] = min(closed) if closed else None
    return out


def time_gap_metrics(gap, speed, time, min_speed=2.0):
    """The least time gap to the leader, gap / own speed, while there is a leader and the ego is faster than
    min_speed."""
    seen = [(g / v, t) for g, v, t in zip(gap, speed, time) if g >= 0 and v > min_speed]
    if not seen:
        return {"min_time_gap_s": None, "min_time_gap_time_s": None}
    tg, t = min(seen)
    return {"min_time_gap_s": tg, "min_time_gap_time_s": t}


def firmware_metrics(results_dir):
    """The OSEK task traces (<vecu>.trace.csv with <vecu>.names.json beside it) and vp_stats.json of a run: per task
    the jobs, deadline misses (a job that ends after the task's next activation) and worst response; the CAN bus
    load. None when the run has neither (model in the loop)."""
    d = pathlib.Path(results_dir)
    out = {"tasks": [], "deadline_misses": 0, "jobs": 0}
    traces = sorted(d.glob("*.trace.csv"))
    for trace in traces:
        names = trace.with_name(trace.name[:-len(".trace.csv")] + ".names.json")
        task_names, isr_names = task_trace.load_names(str(names)) if names.exists() else ({}, {})
        deadlines = task_trace.load_deadlines(str(names)) if names.exists() else {}
        rep = task_trace.analyse(task_trace.read_trace(str(trace)), task_names, isr_names, deadlines)
        vecu = trace.name[:-len(".trace.csv")]
        for t in rep["tasks"]:
            out["tasks"].append({"vecu": vecu, "task": t["name"], "jobs": t["jobs"],
                                 "deadline_misses": t["deadline_misses"], "deadline_ns": t["deadline_ns"],
                                 "max_response_ns": t["response_ns"]["max"] if t["response_ns"] else None,
                                 "mean_period_ns": t["period_ns"]["mean"] if t["period_ns"] else None})
            out["deadline_misses"] += t["deadline_misses"]
            out["jobs"] += t["jobs"]
    stats_path = d / "vp_stats.json"
    if stats_path.exists():
        s = json.loads(stats_path.read_text())
        can = s.get("can")
        buses = can if isinstance(can, list) else [can] if isinstance(can, dict) else []
        loads = [b["load"] for b in buses if isinstance(b, dict) and "load" in b]
        out["can_load_max"] = max(loads) if loads else None
        out["vecus"] = [v.get("name") for v in s.get("vecus", [])]
    if not traces and not stats_path.exists():
        return None
    return out


def aligned(ref_time, other_time):
    """For each time of `ref_time`, the index of the row of `other_time` that stands for it (the last at or before)."""
    return [max(0, bisect.bisect_right(other_time, t + 1e-9) - 1) for t in ref_time]


def compare_metrics(run, reference, half_width):
    """Traces of `run` against `reference` (both dicts of columns, with "time"): the largest difference of the lane
    offset (rows where both are counted, with the measuring point more than 0.3 m from every line and, with
    vehicle.lane_index, both in the same lane: a line crossed a few milliseconds apart is not a difference of a lane
    width), the time the gears differ, the largest speed difference."""
    idx = aligned(run["time"], reference["time"])
    out = {"reference_rows": len(reference["time"])}
    keys = ("vehicle.lane_d_left", "vehicle.lane_d_right", "vehicle.speed")
    if all(k in run and k in reference for k in keys):
        def off(c, k):
            l, r, v = c[keys[0]][k], c[keys[1]][k], c[keys[2]][k]
            return (r - l) / 2 if l > NEAR_LINE and r > NEAR_LINE and abs(v) > MIN_SPEED else None
        lanes = "vehicle.lane_index" in run and "vehicle.lane_index" in reference
        diffs = []
        for k, j in enumerate(idx):
            a, b = off(run, k), off(reference, j)
            if lanes and run["vehicle.lane_index"][k] != reference["vehicle.lane_index"][j]:
                continue
            if a is not None and b is not None:
                diffs.append((abs(a - b), run["time"][k]))
        out["max_lane_offset_diff_m"], out["max_lane_offset_diff_time_s"] = max(diffs) if diffs else (None, None)
    if "vehicle.gear" in run and "vehicle.gear" in reference:
        dt = [run["time"][k + 1] - run["time"][k] for k in range(len(run["time"]) - 1)] + [0.0]
        out["gear_mismatch_s"] = float(sum(d for k, (j, d) in enumerate(zip(idx, dt))
                                           if round(run["vehicle.gear"][k]) != round(reference["vehicle.gear"][j])))
    if "vehicle.speed" in run and "vehicle.speed" in reference:
        out["max_speed_diff_m_s"] = max((abs(run["vehicle.speed"][k] - reference["vehicle.speed"][j])
                                         for k, j in enumerate(idx)), default=None)
    return out

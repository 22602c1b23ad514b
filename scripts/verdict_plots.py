"""Plots of the failing criteria of a test drive (adas-cosim test, docs/testing.md): for each, the signal the metric
is computed from over time, the criterion's threshold as a dashed line and the moment of the worst value marked.

drive_metrics.py --criteria FILE --plots DIR calls plot_failures(); each failing criterion gets DIR/<line>_<metric>.png
and its entry in metrics.json "criteria" the file's path relative to the run's folder ("plot").
"""
import pathlib

import adas_metrics
import task_trace

# metric → (what is drawn, where metrics.json has the time of the worst value, whether the threshold is in the
# signal's unit and symmetric: |signal| against it)
SIGNALS = {
    "max_lane_offset": ("lane_offset", ("lane", "max_abs_offset_time_s"), "abs"),
    "rms_lane_offset": ("lane_offset", None, "abs"),
    "lane_departures": ("line_distance", None, None),
    "min_ttlc": ("ttlc", ("lane", "min_ttlc_time_s"), "same"),
    "max_lateral_jerk": ("lateral_jerk", ("lane", "max_abs_lateral_jerk_time_s"), "abs"),
    "max_lateral_accel": ("lateral_accel", None, "abs"),
    "lka_max_steer": ("lka_steer", None, "abs"),
    "lka_steering_fraction": ("lka_steer", None, None),
    "lka_active_fraction": ("lka_steer", None, None),
    "driver_max_steer": ("driver_steer", None, "abs"),
    "max_gear": ("gear", None, "same"),
    "min_gear_after_max": ("gear", None, "same"),
    "upshifts": ("gear", None, None),
    "downshifts": ("gear", None, None),
    "shifts": ("gear", None, None),
    "gear_mismatch_s": ("gear", None, None),
    "max_engine_rpm": ("engine_rpm", None, "same"),
    "min_engine_rpm": ("engine_rpm", None, "same"),
    "min_time_gap": ("time_gap", ("ego", "min_time_gap_time_s"), "same"),
    "min_gap": ("leader_gap", ("ego", "min_gap_time_s"), "same"),
    "max_speed": ("speed", None, "same"),
    "speed_diff": ("speed", None, None),
    "lane_offset_diff": ("lane_offset", ("compare", "max_lane_offset_diff_time_s"), None),
    "deadline_misses": ("response_times", None, None),
    "task_jobs": ("response_times", None, None),
}

COLUMNS = ["time", "vehicle.lane_d_left", "vehicle.lane_d_right", "vehicle.speed", "vehicle.accel_lat",
           "vehicle.gear", "vehicle.engine_rpm", "traffic.leader_gap", "driver.steer_driver"]


def lookup(m, path):
    v = m
    for k in path or ():
        v = v.get(k) if isinstance(v, dict) else None
    return v


def series(kind, c, read_reference):
    """(label, [(time, value)], unit) of each line to draw; None values are gaps."""
    t = c["time"]
    left, right, speed = c.get("vehicle.lane_d_left"), c.get("vehicle.lane_d_right"), c.get("vehicle.speed")
    if kind in ("lane_offset", "ttlc") and left and right and speed:
        offset = [(r - l) / 2 if l >= 0 and r >= 0 and abs(v) > adas_metrics.MIN_SPEED else None
                  for l, r, v in zip(left, right, speed)]
        if kind == "lane_offset":
            lines = [("offset from the lane centre (left +)", offset, "m")]
            ref = read_reference()
            if ref:
                rl, rr, rs = ref.get("vehicle.lane_d_left"), ref.get("vehicle.lane_d_right"), ref.get("vehicle.speed")
                idx = adas_metrics.aligned(t, ref["time"])
                lines.append(("reference run", [(rr[j] - rl[j]) / 2 if rl[j] >= 0 and rr[j] >= 0 and
                                                abs(rs[j]) > adas_metrics.MIN_SPEED else None for j in idx], "m"))
            return lines
        lateral = adas_metrics.windowed_derivative(offset, t)
        ttlc = []
        for k, v in enumerate(lateral):
            if v is None or abs(v) < adas_metrics.LAT_SPEED_MIN:
                ttlc.append(None)
                continue
            gap = (left[k] if v > 0 else right[k]) - 0.9
            ttlc.append(min(max(gap, 0.0) / abs(v), 10.0))
        return [("time to line crossing (at most 10 s shown)", ttlc, "s")]
    if kind == "line_distance" and left and right:
        return [("distance to the left line", [v if v >= 0 else None for v in left], "m"),
                ("distance to the right line", [v if v >= 0 else None for v in right], "m")]
    if kind in ("lateral_accel", "lateral_jerk") and c.get("vehicle.accel_lat"):
        a = c["vehicle.accel_lat"]
        if kind == "lateral_accel":
            return [("lateral acceleration", a, "m/s²")]
        return [("lateral jerk", adas_metrics.windowed_derivative(a, t), "m/s³")]
    if kind == "lka_steer" and c.get("lka_steer"):
        return [("LKA steering output", c["lka_steer"], "rad")]
    if kind == "driver_steer" and c.get("driver.steer_driver"):
        return [("driver's steering", c["driver.steer_driver"], "rad")]
    if kind == "gear" and c.get("vehicle.gear"):
        lines = [("gear", c["vehicle.gear"], "")]
        ref = read_reference()
        if ref and ref.get("vehicle.gear"):
            idx = adas_metrics.aligned(t, ref["time"])
            lines.append(("reference run", [ref["vehicle.gear"][j] for j in idx], ""))
        return lines
    if kind == "engine_rpm" and c.get("vehicle.engine_rpm"):
        return [("engine speed", c["vehicle.engine_rpm"], "1/min")]
    if kind == "time_gap" and c.get("traffic.leader_gap") and speed:
        return [("time gap to the leader", [g / v if g >= 0 and v > 2.0 else None
                                            for g, v in zip(c["traffic.leader_gap"], speed)], "s")]
    if kind == "leader_gap" and c.get("traffic.leader_gap"):
        return [("gap to the leader", [g if g >= 0 else None for g in c["traffic.leader_gap"]], "m")]
    if speed:
        lines = [("speed", speed, "m/s")]
        ref = read_reference()
        if kind == "speed" and ref and ref.get("vehicle.speed"):
            idx = adas_metrics.aligned(t, ref["time"])
            lines.append(("reference run", [ref["vehicle.speed"][j] for j in idx], "m/s"))
        return lines
    return []


def response_plot(ax, results_dir):
    """Response time of every job of every task against its deadline (the task traces)."""
    d = pathlib.Path(results_dir)
    drawn = False
    for trace in sorted(d.glob("*.trace.csv")):
        vecu = trace.name[:-len(".trace.csv")]
        names = trace.with_name(vecu + ".names.json")
        tn, isr = task_trace.load_names(str(names)) if names.exists() else ({}, {})
        deadlines = task_trace.load_deadlines(str(names)) if names.exists() else {}
        tasks = {}
        for t, value in task_trace.read_trace(str(trace)):
            kind, ident = value >> 24, value & 0xFFFFFF
            tasks.setdefault(ident, {"act": [], "jobs": []})
            if kind == task_trace.ACTIVATE:
                tasks[ident]["act"].append(t)
            elif kind == task_trace.TERMINATE and tasks[ident]["act"]:
                a = tasks[ident]["act"].pop(0)
                tasks[ident]["jobs"].append((a, t))
        for ident, rec in sorted(tasks.items()):
            if not rec["jobs"]:
                continue
            name = tn.get(ident, "task%d" % ident)
            ax.plot([a / 1e9 for a, _ in rec["jobs"]], [(e - a) / 1e6 for a, e in rec["jobs"]], ".", markersize=2,
                    label=f"{vecu} {name} response")
            if name in deadlines:
                ax.axhline(deadlines[name] / 1e6, linestyle="--", linewidth=0.8, color="red")
            drawn = True
    ax.set_ylabel("ms")
    return drawn


def plot_failures(results_dir, m, criteria, out_dir, read_columns, lka_column):
    """Draws a PNG per failing criterion into out_dir; sets "plot" (relative to results_dir) in its entry."""
    failing = [c for c in criteria if c["status"] == "fail"]
    if not failing:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    results_dir = pathlib.Path(results_dir)
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    wanted = COLUMNS + ([lka_column] if lka_column else [])
    c = read_columns(results_dir / "results.csv", wanted)
    if lka_column and lka_column in c:
        c["lka_steer"] = c[lka_column]
    cache = {}

    def read_reference():
        ref = lookup(m, ("compare", "reference"))
        if not ref:
            return None
        if "ref" not in cache:
            cache["ref"] = read_columns(pathlib.Path(ref) / "results.csv", COLUMNS)
        return cache["ref"]

    for crit in failing:
        kind, time_path, threshold_kind = SIGNALS.get(crit["metric"], ("speed", None, None))
        fig, ax = plt.subplots(figsize=(9, 3.2))
        if kind == "response_times":
            response_plot(ax, results_dir)
        else:
            for label, values, unit in series(kind, c, read_reference):
                ax.plot(c["time"], [float("nan") if v is None else v for v in values], linewidth=0.8, label=label)
                ax.set_ylabel(unit)
            op, threshold = crit["wanted"].split(" ", 1) if " " in crit["wanted"] else (None, None)
            if threshold is not None and threshold_kind:
                value = float(threshold)
                ax.axhline(value, linestyle="--", color="red", linewidth=0.8, label=f"criterion {crit['wanted']}")
                if threshold_kind == "abs":
                    ax.axhline(-value, linestyle="--", color="red", linewidth=0.8)
        at = lookup(m, time_path)
        if isinstance(at, (int, float)):
            ax.axvline(at, color="black", linewidth=0.8, linestyle=":", label=f"worst at {at:.2f} s")
        ax.set_xlabel("time [s]")
        ax.set_title(f"FAIL {crit['group']}: {crit['check']} — {crit['metric']} = "
                     f"{crit['value']:.4g}" if isinstance(crit["value"], (int, float)) else
                     f"FAIL {crit['group']}: {crit['check']}", fontsize=9)
        ax.grid(True, linewidth=0.3)
        ax.legend(fontsize=7, loc="best")
        fig.tight_layout()
        name = f"{crit['line']}_{crit['metric']}.png"
        fig.savefig(out_dir / name, dpi=90)
        plt.close(fig)
        crit["plot"] = str((out_dir / name).relative_to(results_dir)) if out_dir.is_relative_to(results_dir) \
            else str(out_dir / name)

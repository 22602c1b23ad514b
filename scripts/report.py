#!/usr/bin/python3
"""Paper-style plots of adas-cosim runs (docs/report.md): lane position, LKA steer output and mode, engine speed,
gear and gear command, clutch, and the OSEK task timeline of every vECU, as PNGs with a report.md.

  scripts/report.py RESULTS_DIR [RESULTS_DIR...] [--out DIR] [--label NAME...]

A results directory is what `adas-cosim run --out DIR` writes: results.csv and summary.json,
and for virtual-platform runs vp_stats.json and per vECU <ecu>.trace.csv with <ecu>.names.json (oil-gen's
os_cfg-names.json); each trace's timing report (scripts/task_trace.py's JSON and table: <ecu>.tasks.json,
<ecu>.tasks.txt) is written beside it unless it is newer than the trace. Signals are found by variable name whatever
the component (vp.steer_adas or adas.steer_adas); a signal no run has is skipped with a notice. Several directories
are overlaid in each figure, labelled by --label (default: the directory names). Output: the first directory with
one run, else <parent of the first>/<label>_vs_<label>...; plot.png there is the overview of the main signals.
"""
import argparse
import json
import math
import os
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import plot_results  # noqa: E402  (the results.csv reader and the overview plot)
import task_trace  # noqa: E402  (the OSEK task-trace reader)
import drive_metrics  # noqa: E402  (ego and traffic events: gaps, departures, red lights, collisions)

# The overview plot.png: these variables in this order, those present, at most 12 panels.
OVERVIEW = ["speed", "engine_rpm", "gear", "gear_cmd", "clutch_released", "lane_d_left", "lane_d_right", "steer_adas",
            "adas_steer_active", "throttle", "leader_gap", "tls_state", "veh_road_angle", "steer_driver", "vehicles"]
# Components whose same-named variable is not the ADAS's (driver.gear_cmd drives the gearbox only without ATC).
NOT_ADAS = ("driver",)


class ReportError(Exception):
    """What stops the report; the message names the directory or option and what to do."""


def notice(text):
    print("report: " + text)


class Run:
    """One results directory: its columns by name, summary.json, vp_stats.json and vECU task traces."""

    def __init__(self, path, label):
        self.path = pathlib.Path(path)
        self.label = label
        try:
            self.time, columns = plot_results.read_results(self.path)
        except plot_results.ResultsError as e:
            raise ReportError(str(e))
        self.columns = dict(columns)
        self.order = [n for n, _ in columns]
        self.summary = self._json("summary.json")
        self.vp_stats = self._json("vp_stats.json")
        self.traces = sorted(self.path.glob("*.trace.csv"))

    def _json(self, name):
        f = self.path / name
        if not f.is_file():
            return {}
        try:
            return json.loads(f.read_text())
        except ValueError as e:
            notice(f"{f}: not valid JSON ({e}); ignored")
            return {}

    def find(self, variable, avoid=()):
        """The column of `variable` under any component, preferring components not in `avoid`; None if absent."""
        names = [n for n in self.order if n.split(".", 1)[-1] == variable]
        preferred = [n for n in names if n.split(".", 1)[0] not in avoid]
        return (preferred or names or [None])[0]

    def values(self, variable, avoid=()):
        name = self.find(variable, avoid)
        return None if name is None else self.columns[name]


def lateral_offset(d_left, d_right):
    """Offset from the lane centre [m], left positive; NaN where a line is not seen (-1)."""
    return [(r - l) / 2 if l >= 0 and r >= 0 else math.nan for l, r in zip(d_left, d_right)]


def seen(distances):
    """A lane sensor's distances with "no line seen" (-1) as NaN, a gap in the plot."""
    return [d if d >= 0 else math.nan for d in distances]


def series(label, variables, fn=None, avoid=(), step=False, style="-"):
    """A line of a panel: fn(*columns of variables) (default: the one column as it is)."""
    return {"label": label, "vars": variables, "fn": fn or (lambda c: c), "avoid": avoid, "step": step, "style": style}


# The paper's Figs. 10-13 and 15: file, title, panels of (y label, series).
FIGURES = [
    ("lane_position.png", "LKA lane position (cf. paper Fig. 10)", [
        ("distance to line [m]\n(gap: not seen)", [series("lane_d_left", ["lane_d_left"], fn=seen),
                                                    series("lane_d_right", ["lane_d_right"], fn=seen, style="--")]),
        ("offset from lane centre [m]\n(left +)", [series("lateral offset", ["lane_d_left", "lane_d_right"],
                                                           fn=lateral_offset)]),
    ]),
    ("lka_steer.png", "LKA steer output (cf. paper Fig. 12)", [
        ("steer_adas [rad]\n(left +)", [series("steer_adas", ["steer_adas"], avoid=NOT_ADAS)]),
        ("LKA mode / active", [series("lka_mode", ["lka_mode"], step=True),
                               series("adas_steer_active", ["adas_steer_active"], step=True, style="--")]),
    ]),
    ("engine_speed.png", "ATC engine speed (cf. paper Fig. 11)", [
        ("engine speed [1/min]", [series("engine_rpm", ["engine_rpm"])]),
    ]),
    ("gear.png", "ATC gear control (cf. paper Fig. 13)", [
        ("gear [#]", [series("gear", ["gear"], step=True),
                      series("gear_cmd", ["gear_cmd"], avoid=NOT_ADAS, step=True, style="--")]),
    ]),
    ("clutch.png", "ATC clutch signal (cf. paper Fig. 15)", [
        ("clutch engagement [%]", [series("clutch", ["clutch"], fn=lambda c: [100 * v for v in c])]),
        ("clutch_released", [series("clutch_released", ["clutch_released"], step=True)]),
    ]),
]


def pyplot():
    try:
        import matplotlib
    except ImportError:
        raise ReportError("python3-matplotlib is missing (run scripts/setup.sh, or apt-get install python3-matplotlib)")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save_figure(plt, fig, out, title):
    """Titles, lays out and writes `fig` to `out` (PNG, 100 dpi), closes it and returns `out`."""
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def plot_signals(runs, out_dir, name, title, panels):
    """One figure of signals, the runs overlaid; returns the file written or None when no run has any of them."""
    lines = []  # (panel index, run index, series index, series, run, values)
    for p, (_, ss) in enumerate(panels):
        for k, s in enumerate(ss):
            for r, run in enumerate(runs):
                cols = [run.values(v, s["avoid"]) for v in s["vars"]]
                if any(c is None for c in cols):
                    missing = [v for v, c in zip(s["vars"], cols) if c is None]
                    notice(f"{run.label}: no {'/'.join(missing)} column; {s['label']} left out of {name}")
                    continue
                lines.append((p, r, k, s, run, s["fn"](*cols)))
    if not lines:
        notice(f"{name} skipped: none of its signals is in the results")
        return None
    plt = pyplot()
    used = sorted({ln[0] for ln in lines})
    fig, axes = plt.subplots(len(used), 1, figsize=(8, 0.6 + 2.1 * len(used)), sharex=True, squeeze=False)
    for ax, p in zip(axes[:, 0], used):
        for _, r, k, s, run, ys in (ln for ln in lines if ln[0] == p):
            several = len(runs) > 1
            # Overlaid runs often coincide: the earlier ones wider, so that they show under the later ones.
            width = 1.1 + (1.4 * (len(runs) - 1 - r) / (len(runs) - 1) if several else 0)
            kw = {"color": f"C{r if several else k}", "linestyle": s["style"], "linewidth": width,
                  "label": f"{run.label}: {s['label']}" if several else s["label"]}
            if s["step"]:
                ax.step(run.time, ys, where="post", **kw)
            else:
                ax.plot(run.time, ys, **kw)
        ax.set_ylabel(panels[p][0], fontsize=8)
        ax.grid(True, alpha=0.3)
        if len(ax.get_lines()) > 1:
            ax.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("time [s]")
    return save_figure(plt, fig, out_dir / name, title)


def plot_vp_speed(runs, out_dir):
    """The CPU models' speed per vECU and run from vp_stats.json (cf. paper Fig. 16, there against the quantum: give
    runs of several quanta, e.g. --param vp.quantum=0.0005); None when no run has VP statistics."""
    stats = [(r, r.vp_stats["vecus"]) for r in runs if r.vp_stats.get("vecus")]
    if not stats:
        notice("vp_speed.png skipped: no run has a vp_stats.json with vECUs (vp.fmu's stats_file)")
        return None
    plt = pyplot()
    ecus = []
    for _, vecus in stats:
        ecus += [e.get("name") for e in vecus if e.get("name") not in ecus]
    width = 0.8 / len(ecus)
    fig, ax = plt.subplots(figsize=(max(5, 1.6 * len(stats) + 2), 3.2))
    for k, ecu in enumerate(ecus):
        xs, ys = [], []
        for x, (_, vecus) in enumerate(stats):
            mips = next((e.get("mips") for e in vecus if e.get("name") == ecu), None)
            if mips is not None:
                xs.append(x - 0.4 + width * (k + 0.5))
                ys.append(mips)
        bars = ax.bar(xs, ys, width, label=ecu, color=f"C{k}")
        ax.bar_label(bars, fmt="%.1f", fontsize=7)
    ax.set_xticks(range(len(stats)))
    ax.set_xticklabels([f"{r.label}\nquantum {1e6 * r.vp_stats['quantum_s']:.0f} µs" if "quantum_s" in r.vp_stats
                        else r.label for r, _ in stats], fontsize=8)
    ax.set_ylabel("CPU model speed [MIPS]\n(guest instructions per wall second)", fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=7)
    return save_figure(plt, fig, out_dir / "vp_speed.png", "Virtual platform speed (cf. paper Fig. 16)")


class Trace:
    """One vECU's task trace with its task and ISR names."""

    def __init__(self, run, path):
        self.run = run
        self.path = path
        self.ecu = path.name[: -len(".trace.csv")]
        try:
            self.records = task_trace.read_trace(path)
        except (OSError, ValueError, IndexError) as e:
            raise ReportError(f"{path}: {e} (expected CSV time_ns,value as the vECU's trace_file writes it)")
        names = run.path / (self.ecu + ".names.json")
        if names.is_file():
            self.task_names, self.isr_names = task_trace.load_names(names)
        else:
            notice(f"{run.label}: no {names.name} (oil-gen's os_cfg-names.json): tasks shown by id")
            self.task_names, self.isr_names = {}, {}

    def report(self):
        """task_trace's report: <ecu>.tasks.json when the run has it, else computed from the trace."""
        f = self.run.path / (self.ecu + ".tasks.json")
        if f.is_file():
            try:
                return json.loads(f.read_text())
            except ValueError:
                pass
        return task_trace.analyse(self.records, self.task_names, self.isr_names)

    def write_timing(self):
        """The run's timing report beside the trace, as scripts/task_trace.py writes it: <ecu>.tasks.json (--json)
        and <ecu>.tasks.txt (its table). Kept when newer than the trace; a directory it cannot write is noted."""
        js, txt = (self.run.path / (self.ecu + ext) for ext in (".tasks.json", ".tasks.txt"))
        trace_time = self.path.stat().st_mtime
        if all(f.is_file() and f.stat().st_mtime >= trace_time for f in (js, txt)):
            return
        rep = task_trace.analyse(self.records, self.task_names, self.isr_names)
        try:
            js.write_text(json.dumps(rep, indent=2) + "\n")
            with open(txt, "w") as out:
                task_trace.print_table(rep, out)
        except OSError as e:
            notice(f"{self.run.label}: cannot write the timing report of {self.path.name} ({e}); "
                   "report.md has its table")


def plot_tasks(traces, out_dir, start_s, span_ms, zoom_us):
    """The OSEK task timeline (cf. paper Fig. 14): per vECU a Gantt of tasks, ISRs and idle over span_ms from
    start_s, and a zoom of zoom_us on the first job in that window."""
    plt = pyplot()
    fig, axes = plt.subplots(len(traces), 2, figsize=(10, 0.6 + 1.9 * len(traces)), squeeze=False,
                             gridspec_kw={"width_ratios": [3, 2]})
    for row, tr in enumerate(traces):
        first, last = tr.records[0][0], tr.records[-1][0]
        t0 = int(start_s * 1e9)
        if t0 + span_ms * 1e6 > last:
            t0 = first
        t1 = t0 + int(span_ms * 1e6)
        segs = task_trace.segments(tr.records, t0, t1)
        busy = [s for s in segs if s[2] != "idle"]
        z0 = (busy[0][0] if busy else t0) - 2000
        z1 = z0 + int(zoom_us * 1e3)
        task_ids = sorted({s[3] for s in segs if s[2] == "task"} | set(tr.task_names))
        isr_ids = sorted({s[3] for s in segs if s[2] == "isr"} | set(tr.isr_names))
        lanes = [("task", i, tr.task_names.get(i, f"task{i}")) for i in task_ids]
        lanes += [("isr", i, "ISR " + tr.isr_names.get(i, f"isr{i}")) for i in isr_ids] + [("idle", None, "idle")]
        y = {(w, i): n for n, (w, i, _) in enumerate(reversed(lanes))}
        colour = {("idle", None): "0.8"}
        for n, (w, i, _) in enumerate(lanes[:-1]):
            colour[(w, i)] = f"C{n}"
        for col, (a, b, scale, unit) in enumerate([(t0, t1, 1e6, "ms"), (z0, z1, 1e3, "µs")]):
            ax = axes[row, col]
            base = 0 if col == 0 else z0
            for s0, s1, w, i in (s for s in segs if s[1] > a and s[0] < b):
                s0, s1 = max(s0, a), min(s1, b)
                ax.broken_barh([((s0 - base) / scale, (s1 - s0) / scale)], (y[(w, i)] - 0.35, 0.7),
                               facecolors=colour[(w, i)])
            ax.set_xlim((a - base) / scale, (b - base) / scale)
            ax.set_yticks(range(len(lanes)))
            ax.set_yticklabels([n for _, _, n in reversed(lanes)], fontsize=7)
            ax.grid(True, axis="x", alpha=0.3)
            ax.set_xlabel(f"time [{unit}]" if col == 0 else f"µs after t = {z0 / 1e9:.6f} s", fontsize=8)
            ax.set_title(f"{tr.run.label}: {tr.ecu}" + ("" if col == 0 else " (zoom)"), fontsize=8)
    return save_figure(plt, fig, out_dir / "tasks.png", "OSEK task timeline (cf. paper Fig. 14)")


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return f"{v:.{digits}g}" if abs(v) < 100 else f"{v:.0f}"
    return str(v)


def key_numbers(run):
    """The per-run numbers of report.md: (heading, value) pairs."""
    s = run.summary
    final = s.get("final_values", {})

    def final_of(variable):
        return next((v for k, v in final.items() if k.split(".", 1)[-1] == variable), None)

    out = [("status", s.get("status")), ("simulated [s]", s.get("simulated_s")), ("wall [s]", s.get("wall_s")),
           ("real-time factor", s.get("real_time_factor")), ("steps", s.get("steps"))]
    dl, dr = run.values("lane_d_left"), run.values("lane_d_right")
    if dl and dr:
        off = [v for v in lateral_offset(dl, dr) if not math.isnan(v)]
        out.append(("lateral offset rms [m]", math.sqrt(sum(v * v for v in off) / len(off)) if off else None))
        out.append(("lateral offset max [m]", max(abs(v) for v in off) if off else None))
    speed = run.values("speed")
    if speed:
        out.append(("mean speed [m/s]", sum(speed) / len(speed)))
    rpm = run.values("engine_rpm")
    if rpm:
        out.append(("max engine speed [1/min]", max(rpm)))
    gear = run.values("gear")
    if gear:
        out.append(("top gear", int(max(gear))))
        out.append(("gear changes", sum(1 for a, b in zip(gear, gear[1:]) if a != b)))
    for v in ("collisions", "teleports", "vehicles"):
        if final_of(v) is not None:
            out.append((f"traffic {v} (end)", final_of(v)))
    vp = run.vp_stats
    for e in vp.get("vecus", []):
        out.append((f"{e.get('name')} MIPS", e.get("mips")))
    if isinstance(vp.get("can"), dict):
        out.append(("CAN load", vp["can"].get("load")))
    return out


EVENT_ROWS = [("ego: min gap to the leader [m]", ("ego", "min_gap_m")),
              ("ego: lane departures", ("ego", "lane_departures")),
              ("ego: red-light violations", ("ego", "red_light_violations")),
              ("ego: collisions", ("ego", "collisions")),
              ("traffic: peak vehicles", ("traffic", "peak_vehicles")),
              ("traffic: mean speed [m/s]", ("traffic", "mean_speed_m_s")),
              ("traffic: collisions", ("traffic", "collisions")),
              ("traffic: teleports", ("traffic", "teleports"))]


def drive_events(runs):
    """drive_metrics.metrics() of every run that has a traffic component, else None for it; [] when none has."""
    events = []
    for r in runs:
        try:
            gap, lane = r.find("leader_gap"), r.find("lane_d_left")
            events.append(drive_metrics.metrics(r.path, traffic=gap.split(".")[0], vehicle=lane.split(".")[0])
                          if gap and lane else None)
        except (SystemExit, KeyError, ValueError) as e:
            notice(f"{r.label}: no drive events ({e})")
            events.append(None)
    return events if any(events) else []


def write_markdown(out_dir, runs, traces, figures):
    lines = ["# Report: " + ", ".join(r.label for r in runs), "",
             "Written by `adas-cosim report` (docs/report.md) from:", ""]
    for r in runs:
        lines.append(f"- **{r.label}**: `{r.path}` (system `{r.summary.get('system', '?')}`)")
    lines += ["", "## Key numbers", ""]
    table = [key_numbers(r) for r in runs]
    heads = []
    for t in table:
        heads += [h for h, _ in t if h not in heads]
    lines.append("| | " + " | ".join(r.label for r in runs) + " |")
    lines.append("|---|" + "---|" * len(runs))
    for h in heads:
        lines.append(f"| {h} | " + " | ".join(fmt(dict(t).get(h)) for t in table) + " |")
    events = drive_events(runs)
    if events:
        lines += ["", "## Drive events (scripts/drive_metrics.py, docs/stress.md)", "",
                  "| | " + " | ".join(r.label for r in runs) + " |", "|---|" + "---|" * len(runs)]
        for name, key in EVENT_ROWS:
            lines.append(f"| {name} | " + " | ".join(fmt(e and e[key[0]].get(key[1])) for e in events) + " |")
    if traces:
        lines += ["", "## OSEK tasks (from the task traces)", "",
                  "| run | vECU | task | jobs | exec mean [µs] | exec max [µs] | response max [µs] | period [µs] |",
                  "|---|---|---|---|---|---|---|---|"]
        for tr in traces:
            for t in tr.report()["tasks"]:
                e, rsp, p = t.get("exec_ns"), t.get("response_ns"), t.get("period_ns")
                lines.append(f"| {tr.run.label} | {tr.ecu} | {t['name']} | {t['jobs']} | "
                             f"{fmt(e and e['mean'] / 1e3)} | {fmt(e and e['max'] / 1e3)} | "
                             f"{fmt(rsp and rsp['max'] / 1e3)} | {fmt(p and p['mean'] / 1e3)} |")
    lines += ["", "## Figures", ""]
    for f in figures:
        lines += [f"![{f.stem}]({f.name})", ""]
    (out_dir / "report.md").write_text("\n".join(lines))


def default_labels(dirs):
    labels = [d.resolve().name for d in dirs]
    if len(set(labels)) < len(labels):
        labels = [f"{d.resolve().parent.name}-{d.resolve().name}" for d in dirs]
    return labels


def main(argv=None):
    ap = argparse.ArgumentParser(prog="report.py", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("results_dirs", nargs="+", type=pathlib.Path, metavar="RESULTS_DIR",
                    help="a run's output directory (adas-cosim run --out); several are overlaid")
    ap.add_argument("--out", type=pathlib.Path, help="write the PNGs and report.md here")
    ap.add_argument("--label", nargs="+", default=None, metavar="NAME", help="a legend label per RESULTS_DIR")
    ap.add_argument("--task-start", type=float, default=1.0, metavar="S",
                    help="task timeline from this simulated time [s] (default 1; the trace's start if shorter)")
    ap.add_argument("--task-span", type=float, default=3.0, metavar="MS", help="task timeline length [ms] (default 3)")
    ap.add_argument("--task-zoom", type=float, default=30.0, metavar="US", help="zoom window on one job [µs] (default 30)")
    args = ap.parse_args(argv)
    try:
        dirs = args.results_dirs
        if args.label is not None and len(args.label) != len(dirs):
            raise ReportError(f"{len(args.label)} --label names for {len(dirs)} results directories: give one per directory")
        for d in dirs:
            if not d.is_dir():
                raise ReportError(f"{d}: no such results directory (make one with: adas-cosim run SYSTEM.ssd --out {d})")
        labels = args.label or default_labels(dirs)
        runs = [Run(d, label) for d, label in zip(dirs, labels)]
        first = pathlib.Path(os.path.normpath(dirs[0]))
        if first.name in ("", ".", ".."):
            first = first.resolve()
        out_dir = args.out or (dirs[0] if len(dirs) == 1 else
                               first.parent / "_vs_".join(lb.replace("/", "-") for lb in labels))
        out_dir.mkdir(parents=True, exist_ok=True)
        pyplot()  # matplotlib present?

        figures = [f for f in (plot_signals(runs, out_dir, *fig) for fig in FIGURES) if f]
        speed = plot_vp_speed(runs, out_dir)
        if speed:
            figures.append(speed)
        traces = []
        for r in runs:
            if not r.traces:
                notice(f"{r.label}: no <ecu>.trace.csv (an OSEK configuration on the VP writes them); no task timeline")
            for p in r.traces:
                t = Trace(r, p)
                if t.records:
                    t.write_timing()
                    traces.append(t)
                else:
                    notice(f"{r.label}: {p.name} is empty; no task timeline for {t.ecu}")
        if traces:
            figures.append(plot_tasks(traces, out_dir, args.task_start, args.task_span, args.task_zoom))
        overview = [(r.label, r.time, [(n, r.columns[n]) for n in
                                       filter(None, (r.find(v, NOT_ADAS) for v in OVERVIEW))] or
                     list(r.columns.items())) for r in runs]
        plot_results.plot(overview, out_dir / "plot.png", " vs ".join(labels))
        figures.append(out_dir / "plot.png")
        write_markdown(out_dir, runs, traces, figures)
    except (ReportError, plot_results.ResultsError) as e:
        print(f"report: error: {e}", file=sys.stderr)
        return 1
    print(f"report: {len(figures)} figures and report.md in {out_dir}: " + " ".join(f.name for f in figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())

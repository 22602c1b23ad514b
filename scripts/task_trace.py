#!/usr/bin/python3
"""Per-task and per-ISR timing from an OSEK task trace (docs/osek.md, "Tracing").

The vECU's trace port file (CSV `time_ns,value`) holds the kernel's records, value = kind << 24 | id:
1 task runs (start or resume), 2 preempted, 3 ISR entered, 4 ISR left, 5 task activated, 6 task waits for an
event, 7 task terminated, 8 waiting task released. Time between two records belongs to the innermost ISR in
progress, else to the running task, else to idle; so execution times are net of preemption and of interrupts.

For every task: jobs (activation → termination), execution time, response time (activation → termination), the
activation period with its jitter and the deadline misses; for every ISR: count and execution time. A task's
deadline is the cycle of the alarm that activates it (os_cfg-names.json, "alarms": period_ns); a job misses it when
its response time exceeds it. Without an alarm, a job misses when it ends after the task's next activation. Records
with other kinds (the application's own trace writes) are ignored.

  scripts/task_trace.py TRACE.csv [--names os_cfg-names.json] [--json out.json]
"""
import argparse
import bisect
import csv
import json
import sys
from collections import deque

RUN, PREEMPT, ISR_ENTER, ISR_EXIT, ACTIVATE, WAIT, TERMINATE, RELEASE = range(1, 9)


def stats(values):
    """min/mean/max of a list (None when empty)."""
    if not values:
        return None
    return {"min": min(values), "mean": sum(values) / len(values), "max": max(values)}


class Task:
    def __init__(self, name, deadline_ns=None):
        self.name = name
        self.deadline_ns = deadline_ns  # the activating alarm's cycle, or None
        self.jobs = []  # (activation, termination) of every job that ended
        self.pending = deque()  # activation times of jobs not yet terminated (BCC2: several)
        self.current_exec = 0
        self.exec = []
        self.response = []
        self.activations = []
        self.preemptions = 0
        self.waits = 0

    def deadline_misses(self):
        if self.deadline_ns is not None:
            return sum(1 for a, t in self.jobs if t - a > self.deadline_ns)
        return sum(1 for a, t in self.jobs
                   if (k := bisect.bisect_right(self.activations, a)) < len(self.activations) and t > self.activations[k])

    def report(self):
        periods = [b - a for a, b in zip(self.activations, self.activations[1:])]
        out = {
            "name": self.name,
            "activations": len(self.activations),
            "jobs": len(self.exec),
            "preemptions": self.preemptions,
            "waits": self.waits,
            "exec_ns": stats(self.exec),
            "response_ns": stats(self.response),
            "period_ns": stats(periods),
            "deadline_ns": self.deadline_ns,
            "deadline_misses": self.deadline_misses(),
        }
        if periods:
            mean = sum(periods) / len(periods)
            out["period_jitter_ns"] = max(abs(p - mean) for p in periods)
        return out


class Isr:
    def __init__(self, name):
        self.name = name
        self.exec = []

    def report(self):
        return {"name": self.name, "count": len(self.exec), "exec_ns": stats(self.exec)}


def analyse(records, task_names=None, isr_names=None, deadlines=None):
    """records: (time_ns, value) in time order; deadlines: task name → ns. Returns the report dict."""
    task_names = task_names or {}
    isr_names = isr_names or {}
    deadlines = deadlines or {}
    tasks, isrs = {}, {}

    def task(i):
        if i not in tasks:
            name = task_names.get(i, "task%d" % i)
            tasks[i] = Task(name, deadlines.get(name))
        return tasks[i]

    def isr(i):
        if i not in isrs:
            isrs[i] = Isr(isr_names.get(i, "isr%d" % i))
        return isrs[i]

    running = None
    isr_stack = []  # [isr id, accumulated exec]
    last = None
    idle = 0
    first = records[0][0] if records else 0
    for t, value in records:
        kind, ident = value >> 24, value & 0xFFFFFF
        if kind < RUN or kind > RELEASE:
            continue
        if last is not None:
            dt = t - last
            if isr_stack:
                isr_stack[-1][1] += dt
            elif running is not None:
                task(running).current_exec += dt
            else:
                idle += dt
        last = t
        if kind == RUN:
            running = ident
            task(ident)
        elif kind == PREEMPT:
            task(ident).preemptions += 1
            running = None
        elif kind == WAIT:
            task(ident).waits += 1
            running = None
        elif kind == TERMINATE:
            tk = task(ident)
            tk.exec.append(tk.current_exec)
            tk.current_exec = 0
            if tk.pending:
                activated = tk.pending.popleft()
                tk.response.append(t - activated)
                tk.jobs.append((activated, t))
            running = None
        elif kind == ACTIVATE:
            tk = task(ident)
            tk.pending.append(t)
            tk.activations.append(t)
        elif kind == ISR_ENTER:
            isr(ident)
            isr_stack.append([ident, 0])
        elif kind == ISR_EXIT:
            if isr_stack and isr_stack[-1][0] == ident:
                i, e = isr_stack.pop()
                isr(i).exec.append(e)
    return {
        "span_ns": (last - first) if last is not None else 0,
        "idle_ns": idle,
        "tasks": [tasks[k].report() for k in sorted(tasks)],
        "isrs": [isrs[k].report() for k in sorted(isrs)],
    }


def segments(records, start=None, end=None):
    """Who had the CPU when, by the rule analyse() uses: a list of (from_ns, to_ns, what, id), what = "task",
    "isr" or "idle", merged where the owner stays the same and clipped to [start, end) when given."""
    out = []
    running = None
    isr_stack = []
    last = None
    for t, value in records:
        kind, ident = value >> 24, value & 0xFFFFFF
        if kind < RUN or kind > RELEASE:
            continue
        if last is not None and t > last:
            owner = ("isr", isr_stack[-1]) if isr_stack else ("task", running) if running is not None else ("idle", None)
            a, b = last if start is None else max(last, start), t if end is None else min(t, end)
            if a < b:
                if out and out[-1][1] == a and out[-1][2:] == owner:
                    out[-1] = (out[-1][0], b) + owner
                else:
                    out.append((a, b) + owner)
        if end is not None and t >= end:
            break
        last = t
        if kind == RUN:
            running = ident
        elif kind in (PREEMPT, WAIT, TERMINATE):
            running = None
        elif kind == ISR_ENTER:
            isr_stack.append(ident)
        elif kind == ISR_EXIT and isr_stack and isr_stack[-1] == ident:
            isr_stack.pop()
    return out


def load_names(path):
    """Task and ISR names by id from oil-gen's os_cfg-names.json: (task_names, isr_names)."""
    with open(path) as f:
        n = json.load(f)
    return ({t["id"]: t["name"] for t in n.get("tasks", [])}, {i["id"]: i["name"] for i in n.get("isrs", [])})


def load_deadlines(path):
    """Task name → the cycle (ns) of the alarm that activates it, from os_cfg-names.json."""
    with open(path) as f:
        n = json.load(f)
    return {a["task"]: a["period_ns"] for a in n.get("alarms", [])
            if a.get("action") == "ACTIVATETASK" and a.get("period_ns")}


def read_trace(path):
    records = []
    with open(path, newline="") as f:
        for row in csv.reader(f):
            if not row or not row[0].strip().lstrip("-").isdigit():
                continue  # header
            records.append((int(row[0]), int(row[1], 0)))
    records.sort(key=lambda r: r[0])  # stable: same-time records keep their order
    return records


def us(v):
    return "%10.3f" % (v / 1000.0)


def print_table(rep, out):
    out.write("%-16s %6s %6s %32s %32s %24s\n" % ("task", "jobs", "preem", "exec min/mean/max [us]",
                                                  "response min/mean/max [us]", "period mean/jitter [us]"))
    for t in rep["tasks"]:
        e, r, p = t["exec_ns"], t["response_ns"], t["period_ns"]
        out.write("%-16s %6d %6d %32s %32s %24s\n" % (
            t["name"], t["jobs"], t["preemptions"],
            "".join(us(e[k]) for k in ("min", "mean", "max")) if e else "-",
            "".join(us(r[k]) for k in ("min", "mean", "max")) if r else "-",
            (us(p["mean"]) + us(t["period_jitter_ns"])) if p else "-"))
    for i in rep["isrs"]:
        e = i["exec_ns"]
        out.write("%-16s %6d %6s %32s\n" % ("ISR " + i["name"], i["count"], "",
                                           "".join(us(e[k]) for k in ("min", "mean", "max")) if e else "-"))
    out.write("span %.3f ms, idle %.1f %%\n" % (rep["span_ns"] / 1e6, 100.0 * rep["idle_ns"] / max(rep["span_ns"], 1)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("trace", help="trace CSV of the vECU (platform \"trace_file\")")
    ap.add_argument("--names", help="os_cfg-names.json written by oil-gen (task and ISR names)")
    ap.add_argument("--json", help="also write the report as JSON to this file")
    args = ap.parse_args()
    task_names, isr_names = load_names(args.names) if args.names else ({}, {})
    deadlines = load_deadlines(args.names) if args.names else {}
    try:
        records = read_trace(args.trace)
    except (OSError, ValueError, IndexError) as e:
        sys.exit("task_trace.py: %s: %s (expected CSV time_ns,value)" % (args.trace, e))
    rep = analyse(records, task_names, isr_names, deadlines)
    print_table(rep, sys.stdout)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rep, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Benchmark of the live view (docs/live.md, "Measured"): frames per second a client receives at real-time pacing,
bytes per frame, real-time factor, and the cost of --live on an unpaced run (the client asks for speed 0 at once).
Writes JSON (--out) and prints a markdown table. Standard library only.

    bench/live/bench_live.py --cosim build/bin/adas-cosim --system scenarios/city_driver.ssd --out bench/results/live.json
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from live_client import WebSocket  # noqa: E402


def live_run(cosim, system, stop, out, unpaced):
    proc = subprocess.Popen([cosim, "run", system, "--stop", str(stop), "--out", out, "--live", "0", "-q"],
                            stdout=subprocess.PIPE, text=True)
    url = None
    for line in proc.stdout:
        if "live view at " in line:
            url = line.split("live view at ", 1)[1].strip()
            break
    host, port = url.split("//", 1)[1].strip("/").rsplit(":", 1)
    ws = WebSocket(host, int(port))
    if unpaced:
        ws.send('{"cmd":"speed","value":0}')
    frames, sizes, first, last = 0, 0, None, None
    rtf = []
    while True:
        text = ws.receive()
        if text is None:
            break
        f = json.loads(text)
        now = time.monotonic()
        first = first or now
        last = now
        frames += 1
        sizes += len(text)
        if f["state"] == "running" and f["rtf"] > 0:
            rtf.append(f["rtf"])
        if f["state"] != "running" and f["state"] != "paused":
            break
    proc.wait()
    summary = json.load(open(os.path.join(out, "summary.json")))
    rtf.sort()
    return {"frames": frames, "fps": round((frames - 1) / (last - first), 2) if last and last > first else 0,
            "bytes_per_frame": sizes // max(frames, 1), "rtf_median": rtf[len(rtf) // 2] if rtf else None,
            "wall_s": summary["wall_s"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cosim", default="build/bin/adas-cosim")
    ap.add_argument("--system", default="scenarios/city_driver.ssd")
    ap.add_argument("--stop", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--out", help="JSON file")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="bench-live-")
    plain = os.path.join(tmp, "plain")
    subprocess.check_call([a.cosim, "run", a.system, "--stop", str(a.stop), "--out", plain, "-q"])
    plain_wall = json.load(open(os.path.join(plain, "summary.json")))["wall_s"]
    realtime = live_run(a.cosim, a.system, a.stop, os.path.join(tmp, "realtime"), False)
    unpaced = live_run(a.cosim, a.system, a.stop, os.path.join(tmp, "unpaced"), True)
    result = {"system": a.system, "simulated_s": a.stop, "unpaced_without_live_wall_s": plain_wall,
              "live_realtime": realtime, "live_unpaced": unpaced,
              "live_unpaced_overhead": round(unpaced["wall_s"] / plain_wall - 1, 3)}
    if a.out:
        os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
        json.dump(result, open(a.out, "w"), indent=2)
    print("| run | wall s | frames | frames/s | bytes/frame | median RTF |")
    print("|---|---|---|---|---|---|")
    print(f"| unpaced, no --live | {plain_wall:.2f} | – | – | – | {a.stop / plain_wall:.2f} |")
    for name, r in (("--live, real time", realtime), ("--live, speed max", unpaced)):
        print(f"| {name} | {r['wall_s']:.2f} | {r['frames']} | {r['fps']} | {r['bytes_per_frame']} | {r['rtf_median']:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

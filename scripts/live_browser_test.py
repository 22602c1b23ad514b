#!/usr/bin/python3
"""End-to-end test of the live view in a real browser: runs a scenario with `adas-cosim run ... --live 0`, opens the
page in Debian's headless chromium, drives it through the DevTools protocol (the WebSocket client of
live_client.py), and checks that the page draws the road network, the ego and SUMO's vehicles, that frames keep
arriving, and that pressing space pauses (the simulated time holds) and resumes the run. Saves a screenshot.
With --paused the run starts paused (--live-paused) and space starts it; with --vecus the panel must show the
vp FMU's per-vECU MIPS; with --lights the traffic lights must be drawn; with --finished the page must show
`finished` after the run (the server lingers) and the frame rate over the whole run is printed.

    scripts/live_browser_test.py --out /tmp/live --run build/bin/adas-cosim scenarios/city_driver.ssd --stop 8
    scripts/live_browser_test.py --paused --vecus --lights --finished --out /tmp/scd \
        --run build/bin/adas-cosim scenarios/city_scd.ssd --stop 20 --out /tmp/scd/run

Prints a JSON summary (with the frames per second the page counted: shown, not asserted); exit status 0 when every
check passed, 77 when chromium is not installed (ctest: skipped). Standard library only. docs/live.md.
"""
import argparse
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_client import WebSocket  # noqa: E402


class DevTools:
    """Just enough of the Chrome DevTools protocol: evaluate, key presses, a screenshot."""

    def __init__(self, ws_url):
        host_port, path = ws_url.split("//", 1)[1].split("/", 1)
        host, port = host_port.rsplit(":", 1)
        self.ws = WebSocket(host, int(port), "/" + path)
        self.next_id = 0

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            reply = self.ws.receive()
            if reply is None:
                raise ConnectionError("chromium closed the DevTools connection")
            m = json.loads(reply)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m["result"]

    def evaluate(self, expression):
        return self.call("Runtime.evaluate", expression=expression, returnByValue=True)["result"].get("value")

    def key(self, kind, key, code, key_code):
        self.call("Input.dispatchKeyEvent", type=kind, key=key, code=code, windowsVirtualKeyCode=key_code)

    def press(self, key, code, key_code):
        for kind in ("keyDown", "keyUp"):
            self.key(kind, key, code, key_code)


def start_chromium(chromium, url, profile):
    proc = subprocess.Popen([chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
                             "--window-size=1400,900", "--remote-debugging-port=0", f"--user-data-dir={profile}", url],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    port_file = os.path.join(profile, "DevToolsActivePort")
    for _ in range(300):
        if os.path.exists(port_file) and open(port_file).read().count("\n") >= 1:
            break
        time.sleep(0.1)
    port = int(open(port_file).read().split("\n")[0])
    for _ in range(100):
        pages = [t for t in json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/json").read())
                 if t["type"] == "page"]
        if pages:
            return proc, DevTools(pages[0]["webSocketDebuggerUrl"])
        time.sleep(0.1)
    raise RuntimeError("chromium shows no page")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    ap.add_argument("--out", required=True, help="directory for the screenshot (live.png)")
    ap.add_argument("--drive", action="store_true",
                    help="run with --live-drive, hold the throttle key for 1.5 s and check driver.throttle in results.csv")
    ap.add_argument("--replay-check", action="store_true",
                    help="with --drive and --record-drive LOG in the run: replay LOG and compare the results columns")
    ap.add_argument("--paused", action="store_true", help="start with --live-paused; space starts the run")
    ap.add_argument("--vecus", action="store_true", help="the panel must show per-vECU MIPS (a system with vp.fmu)")
    ap.add_argument("--lights", action="store_true", help="the page must draw the traffic lights' states")
    ap.add_argument("--finished", action="store_true", help="wait for the run's end: the page must show 'finished'")
    ap.add_argument("--run", nargs=argparse.REMAINDER, required=True, help="adas-cosim SYSTEM [options] (with --out DIR)")
    a = ap.parse_args()
    if not os.access(a.chromium, os.X_OK):
        print(json.dumps({"skipped": f"no chromium at {a.chromium} (apt-get install chromium)"}))
        return 77
    os.makedirs(a.out, exist_ok=True)

    extra = ["--live", "0", "-q"] + (["--live-drive"] if a.drive else []) + (["--live-paused"] if a.paused else [])
    sim = subprocess.Popen([a.run[0], "run"] + a.run[1:] + extra, stdout=subprocess.PIPE, text=True)
    url = None
    for line in sim.stdout:
        if "live view at " in line:
            url = line.split("live view at ", 1)[1].strip()
            break
    if not url:
        print(json.dumps({"failures": ["adas-cosim printed no live view URL"], "exit": sim.wait()}))
        return 1

    failures = []
    summary = {"url": url}
    profile = tempfile.mkdtemp(prefix="adas-live-chromium-")
    browser = None
    try:
        browser, dt = start_chromium(a.chromium, url, profile)

        def live():
            return dt.evaluate("JSON.stringify(window.live || null)")

        def wait_until(pred, seconds=30):
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                s = json.loads(live() or "null")
                if s and pred(s):
                    return s
                time.sleep(0.25)
            return json.loads(live() or "null")

        if a.paused:
            # Started paused: frames arrive, the simulated time stays 0 until space.
            p0 = wait_until(lambda s: s["frames"] >= 10 and s["state"] == "paused", 30)
            summary["started_paused"] = p0["state"] == "paused" and p0.get("t") == 0
            if not summary["started_paused"]:
                failures.append("--live-paused: the page did not show a paused run at t = 0")
            dt.press(" ", "Space", 32)
            wait_until(lambda s: s["state"] == "running", 10)
        s0 = wait_until(lambda s: True, 30)  # the page has loaded
        run_frames0, run_wall0 = (s0 or {"frames": 0})["frames"], time.monotonic()
        max_fps = 0
        s = wait_until(lambda s: s["frames"] >= 50 and s["ego"] and s["lanes"] > 0 and s["vehicles"] > 0)
        for _ in range(8):  # the fps the page counts, over two more seconds
            s = json.loads(live())
            max_fps = max(max_fps, s["fps"])
            time.sleep(0.25)
        summary.update(frames=s["frames"], lanes=s["lanes"], vehicles=s["vehicles"], ego=s["ego"], max_fps=max_fps)
        if s["frames"] < 50:
            failures.append("fewer than 50 frames reached the page")
        if not s["ego"]:
            failures.append("the page drew no ego")
        if s["lanes"] == 0:
            failures.append("the page drew no lanes")
        if s["vehicles"] == 0:
            failures.append("the page drew no background vehicles")
        if a.lights:
            s = wait_until(lambda s: s["signalsLit"] > 0, 10)
            summary.update(lights=s["lights"], signals_lit=s["signalsLit"])
            if s["signalsLit"] == 0:
                failures.append("the page drew no traffic lights")
        if a.vecus:
            s = wait_until(lambda s: any(v.get("mips", 0) > 0 for v in s["vecus"].values()), 10)
            summary["vecus"] = s["vecus"]
            if not any(v.get("mips", 0) > 0 for v in s["vecus"].values()):
                failures.append("the panel shows no vECU MIPS")

        dt.press(" ", "Space", 32)  # the page's key for pause / resume
        p = wait_until(lambda s: s["state"] == "paused", 10)
        if p["state"] != "paused":
            failures.append("space did not pause the run")
        else:
            time.sleep(1.0)
            later = json.loads(live())
            summary["paused_frames"] = later["frames"] - p["frames"]
            if later["t"] != p["t"]:
                failures.append("the simulated time moved while paused")
            if later["frames"] <= p["frames"]:
                failures.append("no frames while paused")
            shot = dt.call("Page.captureScreenshot", format="png")
            with open(os.path.join(a.out, "live.png"), "wb") as f:
                f.write(base64.b64decode(shot["data"]))
            dt.press(" ", "Space", 32)
            r = wait_until(lambda s: s["state"] == "running" and s["t"] > p["t"], 10)
            if not (r["state"] == "running" and r["t"] > p["t"]):
                failures.append("space did not resume the run")
        summary["screenshot"] = os.path.join(a.out, "live.png")
        if a.drive:
            dt.evaluate("document.getElementById('drive').click()")
            dt.key("keyDown", "ArrowUp", "ArrowUp", 38)
            time.sleep(1.5)
            summary["page_throttle"] = json.loads(live())["drive"]["throttle"]
            dt.key("keyUp", "ArrowUp", "ArrowUp", 38)
        if a.finished:
            # The whole run at the pacing: frames the page counted per wall second, then the final state.
            fps_seen, rtf_seen = [], []
            end = time.monotonic() + 300
            while time.monotonic() < end:
                s = json.loads(live())
                if s["state"] == "finished":
                    break
                if sim.poll() is not None:  # ended, and the page never saw 'finished'
                    break
                fps_seen.append(s["fps"])
                if s["state"] == "running" and s.get("rtf"):
                    rtf_seen.append(s["rtf"])
                time.sleep(0.5)
            summary["page_fps_mean"] = round((s["frames"] - run_frames0) / (time.monotonic() - run_wall0), 1)
            summary["page_fps_min"] = min(fps_seen[2:] or fps_seen or [0])  # after the first second
            summary["max_fps"] = max([summary.get("max_fps", 0)] + fps_seen)
            summary["rtf_median"] = round(sorted(rtf_seen)[len(rtf_seen) // 2], 3) if rtf_seen else None
            summary["final_state"] = s["state"]
            summary["final_t"] = s.get("t")
            if s["state"] != "finished":
                failures.append("the page did not show 'finished' after the run")
            shot = dt.call("Page.captureScreenshot", format="png")
            with open(os.path.join(a.out, "live.png"), "wb") as f:
                f.write(base64.b64decode(shot["data"]))
    except Exception as e:  # a failure to talk to chromium is a test failure with its reason
        failures.append(f"{type(e).__name__}: {e}")
    finally:
        if browser:
            browser.terminate()
            browser.wait()
        shutil.rmtree(profile, ignore_errors=True)
    if failures and sim.poll() is None:
        sim.terminate()  # a failed check must not leave a paused run waiting
    summary["exit"] = sim.wait(timeout=300)
    if summary["exit"] != 0:
        failures.append(f"adas-cosim exited with {summary['exit']}")
    if a.drive and "--out" in a.run:
        # With source=external the page's keys are the only source of the driver's throttle.
        csv_path = os.path.join(a.run[a.run.index("--out") + 1], "results.csv")
        with open(csv_path) as f:
            header = f.readline().strip().split(",")
            col = header.index("driver.throttle")
            throttle = [float(line.split(",")[col]) for line in f if line.strip()]
        summary["csv_max_throttle"] = max(throttle)
        if max(throttle) < 0.5:
            failures.append("holding the throttle key did not reach driver.throttle in results.csv")
    if a.replay_check and "--record-drive" in a.run and "--out" in a.run:
        # The drive from the page replays bit for bit (the driver FMU's replay mode).
        out = a.run[a.run.index("--out") + 1]
        replay_out = out + "_replay"
        args = list(a.run[1:])
        i = args.index("--record-drive")
        args[i] = "--replay"
        args[args.index("--out") + 1] = replay_out
        rc = subprocess.call([a.run[0], "run"] + args + ["-q"])
        with open(os.path.join(out, "results.csv")) as f1, open(os.path.join(replay_out, "results.csv")) as f2:
            rows1, rows2 = f1.read().splitlines(), f2.read().splitlines()
        head = rows1[0].split(",")
        cols = [head.index(c) for c in ("driver.throttle", "driver.brake", "driver.steer_driver", "vehicle.x", "vehicle.y")]
        same = len(rows1) == len(rows2) and all(
            [r1.split(",")[c] for c in cols] == [r2.split(",")[c] for c in cols] for r1, r2 in zip(rows1[1:], rows2[1:]))
        summary["replay_identical"] = same
        if rc != 0 or not same:
            failures.append("the replay of the recorded drive differs (or failed)")
    summary["failures"] = failures
    print(json.dumps(summary))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

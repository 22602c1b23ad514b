#!/usr/bin/python3
"""A minimal client of `adas-cosim run ... --live`: runs adas-cosim (or connects to a URL), checks the page, the
road map and the frame stream, optionally pauses and resumes, and prints a JSON summary (docs/live.md).

    scripts/live_client.py --run build/bin/adas-cosim scenarios/city_driver.ssd --stop 3 --out /tmp/x
    scripts/live_client.py --url http://127.0.0.1:8080/ --frames 100
    scripts/live_client.py --refusals --token --run build/bin/adas-cosim scenarios/city_driver.ssd --stop 3 --out /tmp/x

--refusals checks that a foreign Host and a foreign Origin are refused (403), --token runs with --live-token and
checks that the data and the WebSocket need the printed URL's token (docs/live.md "Security").

Exit status 0 when every check passed; the summary's "failures" lists those that did not. Standard library only.
"""
import argparse
import base64
import json
import os
import socket
import http.client
import struct
import subprocess
import sys
import time
import urllib.error
import urllib.parse
import urllib.request


class WebSocket:
    """RFC 6455 text frames over a plain socket: enough for the live view."""

    def __init__(self, host, port, path="/ws", timeout=20.0, headers=None):
        self.sock = socket.create_connection((host, port), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        host_header = (headers or {}).get("Host", f"{host}:{port}")
        extra = "".join(f"{k}: {v}\r\n" for k, v in (headers or {}).items() if k != "Host")
        self.sock.sendall((f"GET {path} HTTP/1.1\r\nHost: {host_header}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
                           f"{extra}\r\n").encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(1)
            if not chunk:
                raise ConnectionError("the server closed the connection during the WebSocket handshake")
            head += chunk
        self.status = head.split(b"\r\n")[0].decode()
        if " 101 " not in self.status:
            raise ConnectionError("WebSocket handshake refused: " + self.status)

    def _read(self, n):
        out = b""
        while len(out) < n:
            chunk = self.sock.recv(n - len(out))
            if not chunk:
                raise EOFError
            out += chunk
        return out

    def receive(self):
        """The next text message, or None when the server closed the connection."""
        message = b""
        while True:
            try:
                b0, b1 = self._read(2)
            except EOFError:
                return None
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            mask = self._read(4) if b1 & 0x80 else None
            data = self._read(n)
            if mask:
                data = bytes(c ^ mask[i % 4] for i, c in enumerate(data))
            opcode = b0 & 0x0F
            if opcode == 8:
                return None
            if opcode in (9, 10):  # ping / pong
                continue
            message += data
            if b0 & 0x80:
                return message.decode()

    def send(self, text):
        data = text.encode()
        mask = os.urandom(4)
        head = bytes([0x81])
        if len(data) < 126:
            head += bytes([0x80 | len(data)])
        else:
            head += bytes([0x80 | 126]) + struct.pack(">H", len(data))
        self.sock.sendall(head + mask + bytes(c ^ mask[i % 4] for i, c in enumerate(data)))


def http_status(host, port, path, headers):
    c = http.client.HTTPConnection(host, port, timeout=10)
    c.putrequest("GET", path, skip_host="Host" in headers)
    for k, v in headers.items():
        c.putheader(k, v)
    c.endheaders()
    status = c.getresponse().status
    c.close()
    return status


def ws_status(host, port, path, headers):
    try:
        ws = WebSocket(host, port, path, timeout=10, headers=headers)
        ws.sock.close()
        return 101
    except ConnectionError as e:
        return int(str(e).split(" ")[-2]) if "HTTP/1" in str(e) else 0


def refusals(host, port, query, foreign, token, failures):
    """What other web pages (foreign Host, Origin) and requests without the token get: each must be 403."""
    checks = []
    if foreign:
        checks += [("net.json, Host evil.example", http_status(host, port, "/net.json" + query,
                                                              {"Host": f"evil.example:{port}"})),
                   ("WebSocket, Origin http://evil.example", ws_status(host, port, "/ws" + query,
                                                                      {"Origin": "http://evil.example"})),
                   ("WebSocket, Host evil.example", ws_status(host, port, "/ws" + query,
                                                             {"Host": f"evil.example:{port}"}))]
    if token:
        checks += [("net.json without the token", http_status(host, port, "/net.json", {})),
                   ("WebSocket without the token", ws_status(host, port, "/ws", {}))]
    for what, status in checks:
        if status != 403:
            failures.append(f"{what}: status {status}, not 403")
    # The page's own origin still works.
    if ws_status(host, port, "/ws" + query, {"Origin": f"http://{host}:{port}"}) != 101:
        failures.append("the page's own origin was refused")
    return len(checks)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", nargs=argparse.REMAINDER, help="adas-cosim SYSTEM [options]: run it with --live 0 -q")
    ap.add_argument("--url", help="connect to a live view that is already running")
    ap.add_argument("--frames", type=int, default=0, help="stop after this many frames (default: until the run ends)")
    ap.add_argument("--pause", action="store_true", help="pause after the first frames, check the time holds, resume")
    ap.add_argument("--refusals", action="store_true", help="check that a foreign Host and Origin are refused (403)")
    ap.add_argument("--token", action="store_true", help="run with --live-token; check that the token is needed")
    a = ap.parse_args()
    if bool(a.run) == bool(a.url):
        ap.error("give --run ... or --url")

    proc = None
    url = a.url
    if a.run:
        extra = ["--live-token"] if a.token else []
        proc = subprocess.Popen([a.run[0], "run"] + a.run[1:] + ["--live", "0", "-q"] + extra, stdout=subprocess.PIPE,
                                text=True)
        for line in proc.stdout:
            if "live view at " in line:
                url = line.split("live view at ", 1)[1].strip()
                break
        if not url:
            print(json.dumps({"failures": ["adas-cosim printed no live view URL"], "exit": proc.wait()}))
            return 1
    parts = urllib.parse.urlsplit(url)
    host, port = parts.hostname, parts.port
    base = f"http://{parts.netloc}/"
    query = "?" + parts.query if parts.query else ""

    failures = []
    summary = {"url": url}
    if a.token and "token=" not in query:
        failures.append("--live-token printed no URL with a token")
    page = urllib.request.urlopen(url, timeout=10).read().decode()
    if "live.js" not in page:
        failures.append("the page does not load live.js")
    for asset in ("live.js", "live.css"):
        if urllib.request.urlopen(base + asset, timeout=10).status != 200:
            failures.append(asset + " not served")
    net = json.loads(urllib.request.urlopen(base + "net.json" + query, timeout=10).read())
    if a.refusals or a.token:
        summary["refused"] = refusals(host, port, query, a.refusals, a.token, failures)
    summary["lanes"] = len(net["lanes"])
    summary["junctions"] = len(net["junctions"])
    summary["signals"] = len(net.get("signals", []))

    ws = WebSocket(host, int(port), "/ws" + query)
    frames = []
    first_wall = None
    paused_times = []
    pause_sent = resume_sent = False
    while True:
        text = ws.receive()
        if text is None:
            break
        f = json.loads(text)
        frames.append(f)
        if first_wall is None:
            first_wall = time.monotonic()
        if a.pause and not pause_sent and len(frames) >= 10:
            ws.send('{"cmd":"pause"}')
            pause_sent = True
        if f["state"] == "paused":
            paused_times.append(f["t"])
            if len(paused_times) >= 5 and not resume_sent:
                ws.send('{"cmd":"resume"}')
                resume_sent = True
        if f["state"] in ("finished", "failed") or (a.frames and len(frames) >= a.frames):
            break
    wall = time.monotonic() - first_wall if first_wall else 0

    summary["frames"] = len(frames)
    summary["fps"] = round((len(frames) - 1) / wall, 1) if wall > 0 else 0
    if frames:
        last = frames[-1]
        summary["last_state"] = last["state"]
        summary["last_t"] = last["t"]
        summary["signals"] = len(last["signals"])
        vehicles = [f for f in frames if f.get("vehicles")]
        summary["frames_with_vehicles"] = len(vehicles)
        if vehicles:
            recs = [r.split(",") for r in vehicles[-1]["vehicles"].split(";")]
            summary["vehicles"] = len(recs)
            summary["vehicle_types"] = sorted({r[0] for r in recs})
            if any(len(r) != 5 for r in recs):
                failures.append("a vehicle record is not type,x,y,yaw,length")
        lights = [f for f in frames if f.get("tls")]
        summary["frames_with_lights"] = len(lights)
        if lights:
            # "id,state;…": every signal of net.json finds its light and its link index in the state string.
            states = dict(r.split(",", 1) for r in lights[-1]["tls"].split(";"))
            summary["lights"] = len(states)
            if any(set(st) - set("rRyYgGsuoO") for st in states.values()):
                failures.append("a traffic-light state has a character SUMO does not use")
            if any(g["tl"] not in states or g["i"] >= len(states[g["tl"]]) for g in net.get("signals", [])):
                failures.append("a signal of net.json has no state in tls")
        elif net.get("signals") and vehicles:
            failures.append("traffic lights in net.json but no frame with their states (tls)")
        for k in ("type", "frame", "state", "t", "stop", "wall", "rtf", "speed", "steps", "signals"):
            if k not in last:
                failures.append("frame without '" + k + "'")
        if any(frames[i + 1]["frame"] <= frames[i]["frame"] for i in range(len(frames) - 1)):
            failures.append("frame numbers do not increase")
    else:
        failures.append("no frames")
    if a.pause:
        summary["paused_frames"] = len(paused_times)
        if len(paused_times) < 5:
            failures.append("fewer than 5 paused frames")
        elif len(set(paused_times)) != 1:
            failures.append("the simulated time moved while paused")
        if resume_sent and not any(f["state"] == "running" and paused_times and f["t"] > paused_times[0] for f in frames):
            failures.append("the run did not go on after resume")
    if proc:
        ws.sock.close()
        summary["exit"] = proc.wait(timeout=120)
        if summary["exit"] != 0:
            failures.append(f"adas-cosim exited with {summary['exit']}")
    summary["failures"] = failures
    print(json.dumps(summary))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

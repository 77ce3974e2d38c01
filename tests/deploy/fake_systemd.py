#!/usr/bin/env python3
"""irbl-flight under a fake systemd (Type=notify, WatchdogSec=0.5s): binds the $NOTIFY_SOCKET a
real systemd would, runs `irbl-flight --hal sim` for 5 s with the LiDAR silenced at 2.5 s, and
checks the datagrams against the sd_notify protocol (man sd_notify): READY=1 once the groups run,
WATCHDOG=1 at least every 0.25 s while nominal, one WATCHDOG_USEC= extension when the LiDAR
failsafe starts, no WATCHDOG=1 after it, STOPPING=1 at the end."""
import json
import os
import socket
import subprocess
import sys
import tempfile
import time

flight = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="irbl-sd-")
path = os.path.join(tmp, "notify")
s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
s.bind(path)
s.settimeout(0.1)
env = dict(os.environ, NOTIFY_SOCKET=path, WATCHDOG_USEC="500000")
report = os.path.join(tmp, "timing.json")
p = subprocess.Popen([flight, "--hal", "sim", "--scenario", "single", "--duration", "5", "--fault", "lidar-silent@2.5",
                      "--timing-report", report], env=env, stderr=subprocess.PIPE, text=True)
msgs = []
t0 = time.monotonic()
while p.poll() is None or True:
    try:
        d = s.recv(4096).decode()
        msgs.append((time.monotonic() - t0, d))
    except socket.timeout:
        if p.poll() is not None:
            break
err = p.stderr.read()
fail = []
if p.returncode != 0:
    fail.append(f"irbl-flight exited {p.returncode}: {err[-2000:]}")
kinds = [m for _, m in msgs]
ready = [i for i, m in enumerate(kinds) if m.startswith("READY=1")]
ext = [i for i, m in enumerate(kinds) if m.startswith("WATCHDOG_USEC=")]
feeds = [t for t, m in msgs if m == "WATCHDOG=1"]
if len(ready) != 1:
    fail.append(f"READY=1 sent {len(ready)} times")
if len(ext) != 1:
    fail.append(f"WATCHDOG_USEC extension sent {len(ext)} times")
if not kinds or kinds[-1] != "STOPPING=1":
    fail.append("last message is not STOPPING=1")
if ready and ext:
    before = [t for (t, m) in msgs[ready[0]:ext[0]] if m == "WATCHDOG=1"]
    after = [m for (t, m) in msgs[ext[0]:] if m == "WATCHDOG=1"]
    if len(before) < 6:
        fail.append(f"only {len(before)} WATCHDOG=1 before the failsafe")
    gaps = [b - a for a, b in zip(before, before[1:])]
    if gaps and max(gaps) > 0.45:
        fail.append(f"watchdog gap {max(gaps):.3f} s > 0.45 s (WatchdogSec 0.5)")
    if after:
        fail.append(f"{len(after)} WATCHDOG=1 after the failsafe")
    us = int(kinds[ext[0]].split("\n")[0].split("=")[1])
    if us != 14_000_000:  # default hover 3 s + land 10 s + 1 s margin
        fail.append(f"extension {us} us, want 14000000")
try:
    rep = json.load(open(report))
    sd = rep.get("systemd", {})
    if not sd.get("notify") or sd.get("watchdog_us") != 500000 or not sd.get("watchdog_extended"):
        fail.append(f"report systemd block {sd}")
    if list(rep.keys())[0] != "build":
        fail.append("the timing report does not start with the build identity")
except (OSError, ValueError) as e:
    fail.append(f"report: {e}")
print(f"{len(msgs)} notify messages, {len(feeds)} WATCHDOG=1, first: {kinds[:2]}, extension at index {ext}")
if fail:
    print("FAIL: " + "; ".join(fail))
    sys.exit(1)
print("fake systemd: notify path OK")

#!/usr/bin/env python3
"""--hal linux refuses to start, with a clear reason, when a device is missing (a
sensor that does not answer is a typed refusal at init, never a half-started vehicle).

Oracle: the reason printed names the device that is missing, checked step by step on loopback:
  1. no --goal                          -> names --goal
  2. MID-360 does not answer discovery  -> names the LiDAR, "no answer" and lidar.discovery_timeout_s
                                           (repeated once a second, given up after that timeout)
  3. LiDAR preconfigured, no odometry   -> names the odometry port
  4. odometry streaming (irbl-odom-send), and this kernel has no CAN (or no can0)
                                        -> names the ESC bus
  5. odometry.key_file readable by group -> names the key file and chmod 600, at once
  6. a key, the sender unsigned         -> names the odometry and the "unsigned" drops
  7. a key, the sender signing from 127.0.0.2 -> names the drops from another sender
  8. a key, the sender signing (--key)  -> the odometry is taken: names the ESC bus
Every run must exit with status 2 within its timeout, and must not crash."""
import os
import subprocess
import sys
import tempfile
import time

flight, odom_send = sys.argv[1], sys.argv[2]
cfg_text = """
[lidar]
host_ip = "127.0.0.1"
sensor_ip = "127.0.0.2"
point_port = 46300
imu_port = 46400
control_port = 46100
discovery_timeout_s = 2.0
[esc]
interface = "can9"
"""
bad = []
with tempfile.TemporaryDirectory() as d:
    cfg = os.path.join(d, "flight.toml")
    open(cfg, "w").write(cfg_text)

    key = os.path.join(d, "odometry.key")
    with open(key, "wb") as f:
        f.write(os.urandom(32))
    os.chmod(key, 0o640)
    cfg_key = os.path.join(d, "flight_key.toml")
    open(cfg_key, "w").write(cfg_text + f'[odometry]\nkey_file = "{key}"\n')

    def run(extra, expect, timeout=30, config=cfg):
        p = subprocess.run([flight, "--hal", "linux", "--config", config, "--duration", "2"] + extra,
                           capture_output=True, text=True, timeout=timeout)
        err = p.stderr.strip().splitlines()
        last = err[-1] if err else ""
        print(f"{' '.join(extra) or '(no options)'} -> rc {p.returncode}: {last}")
        if p.returncode != 2:
            bad.append(f"{extra}: exit {p.returncode}, expected 2")
        if not all(e.lower() in p.stderr.lower() for e in expect):
            bad.append(f"{extra}: reason does not name {expect}: {last}")

    run([], ["--goal"])
    run(["--goal", "5,0,2"], ["LiDAR", "127.0.0.2", "answer", "within 2000 ms (2 requests", "discovery_timeout_s"])
    run(["--goal", "5,0,2", "--no-lidar-setup", "--odom-port", "46600"], ["odometry", "46600"])
    sender = subprocess.Popen([odom_send, "--to", "127.0.0.1:46601", "--rate", "100", "--count", "2000"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(0.3)
        run(["--goal", "5,0,2", "--no-lidar-setup", "--odom-port", "46601"], ["ESC bus", "can9"])
    finally:
        sender.kill()
        sender.wait()

    base = ["--goal", "5,0,2", "--no-lidar-setup"]
    t0 = time.monotonic()
    run(base + ["--odom-port", "46602"], ["odometry", "key file", key, "chmod 600", "mode 0640"], config=cfg_key)
    if time.monotonic() - t0 > 2.5:
        bad.append("a bad key file must refuse the start at once, not after the odometry wait")
    os.chmod(key, 0o600)
    for port, send, expect in [
            (46603, [], ["odometry", "no valid message", "unsigned"]),
            (46604, ["--key", key, "--from", "127.0.0.2"], ["odometry", "another sender than 127.0.0.1"]),
            (46605, ["--key", key], ["ESC bus", "can9"])]:
        sender = subprocess.Popen([odom_send, "--to", f"127.0.0.1:{port}", "--rate", "100", "--count", "2000"] + send,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            time.sleep(0.3)
            run(base + ["--odom-port", str(port)], expect, config=cfg_key)
        finally:
            sender.kill()
            sender.wait()

if bad:
    print("FAIL: " + "; ".join(bad))
    sys.exit(1)
print("OK: every missing device refused the start with its name")

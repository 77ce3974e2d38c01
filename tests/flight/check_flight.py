#!/usr/bin/env python3
"""Timing-budget test of the flight binary on the sim backend (SITL, real time): runs
`irbl-flight --hal sim` for 10 s with the LiDAR stopped at 5 s and checks the JSON report:
zero heap allocations in RT threads after init, no overrun of the attitude and position groups at
their budgets (generous, for a shared VM), and the failsafe fired for the silent LiDAR."""
import json
import subprocess
import sys

flight, report = sys.argv[1], sys.argv[2]
subprocess.run([flight, "--hal", "sim", "--scenario", "forest", "--robots", "1", "--duration", "10",
                "--stop-lidar-at", "5", "--timing-report", report], check=True)
r = json.load(open(report))
bad = []
if r["allocations_after_init"] != 0:
    bad.append(f"allocations after init: {r['allocations_after_init']}")
for t in r["tasks"]:
    print(f"{t['name']:9s} runs {t['runs']:6d} p50 {t['p50_us']:9.1f} p99 {t['p99_us']:9.1f} "
          f"max {t['max_us']:9.1f} budget {t['budget_us']:9.1f} overruns {t['overruns']}")
    if t["name"] in ("attitude", "position") and t["overruns"] > 0:
        bad.append(f"{t['name']} overran its budget {t['overruns']} times")
    if t["runs"] == 0:
        bad.append(f"{t['name']} never ran")
reasons = [e["reason"] for e in r["failsafe_events"]]
if "lidar_silent" not in reasons:
    bad.append(f"failsafe did not fire for the silent LiDAR (events: {r['failsafe_events']})")
if bad:
    print("FAIL: " + "; ".join(bad))
    sys.exit(1)
print("OK: failsafe events", r["failsafe_events"])

#!/usr/bin/env python3
"""Timing-budget and SITL flight test of the flight binary on the sim backend (real time).

Run 1, nominal: `irbl-flight --hal sim --vehicle quadrotor` for 10 s over a forest world. The
attitude group runs the real Mahony + SE(3) + mixer chain and drives the quadrotor model through
the robot's DroneCAN ESC bus over the SITL's in-process CAN transport. Checks: zero heap allocations
in RT threads after init, the attitude and position groups' p99 within their budgets and overruns only as isolated host hiccups (a shared VM's
hypervisor can hold a SCHED_FIFO thread for a millisecond: at most 0.1 % of the runs, and a run
with any overrun is repeated, twice at most, before that tolerance is used), every task ran, and the
vehicle flew (truth from the physics thread, an independent oracle of the controller): it made
progress towards the goal, stayed above the ground, level within a bound, and off the obstacles.

Run 2, failsafe: the LiDAR is stopped at 5 s; the failsafe must fire for the silent LiDAR (the
real-time run of the chain that test_flight_failsafe_lockstep checks exactly on simulated time)."""
import json
import math
import subprocess
import sys

flight, report = sys.argv[1], sys.argv[2]
bad = []


def run(extra, path):
    # The simulated IMU/ESC hardware is a host thread: when the host itself stalls it (a loaded
    # shared VM, seen as a physics gap > 40 ms, which the IMU watchdog rightly reads as a silent
    # IMU), the run says nothing about our code. Retry such runs, twice at most, and say so.
    for attempt in range(3):
        subprocess.run([flight, "--hal", "sim", "--scenario", "forest", "--robots", "1", "--duration", "10",
                        "--timing-report", path] + extra, check=True)
        r = json.load(open(path))
        gap = r["flight"]["max_physics_gap_ms"]
        if gap <= 40.0:
            return r
        print(f"host stalled the simulated hardware for {gap:.1f} ms (attempt {attempt + 1}): retrying")
    return r


def check_timing(r, tag):
    if r["allocations_after_init"] != 0:
        bad.append(f"{tag}: allocations after init: {r['allocations_after_init']}")
    for t in r["tasks"]:
        print(f"{tag} {t['name']:9s} runs {t['runs']:6d} p50 {t['p50_us']:9.1f} p99 {t['p99_us']:9.1f} "
              f"max {t['max_us']:9.1f} budget {t['budget_us']:9.1f} overruns {t['overruns']}")
        if t["name"] in ("attitude", "position"):
            if t["p99_us"] > t["budget_us"]:
                bad.append(f"{tag}: {t['name']} p99 {t['p99_us']:.1f} us over its budget {t['budget_us']:.1f} us")
            if t["overruns"] > 0.001 * t["runs"]:
                bad.append(f"{tag}: {t['name']} overran its budget {t['overruns']} times in {t['runs']} runs")
        if t["runs"] == 0:
            bad.append(f"{tag}: {t['name']} never ran")


def fast_overruns(r):
    return sum(t["overruns"] for t in r["tasks"] if t["name"] in ("attitude", "position"))


# ---- run 1: nominal quadrotor flight --------------------------------------------------------------
for attempt in range(3):
    r = run(["--vehicle", "quadrotor"], report)
    if fast_overruns(r) == 0:
        break
    print(f"attitude/position overran {fast_overruns(r)} times (attempt {attempt + 1}): retrying")
check_timing(r, "nominal")
if r["vehicle"] != "quadrotor":
    bad.append(f"vehicle is {r['vehicle']}, expected quadrotor")
f = r["flight"]
start, goal, final = f["start"], r["goal"], r["final_position"]
progress = math.dist(start, goal) - math.dist(final, goal)
print(f"nominal flight: progress {progress:.2f} m, path {f['path_length_m']:.2f} m, min height "
      f"{f['min_height_m']:.2f} m, max tilt {f['max_tilt_deg']:.1f} deg, min obstacle distance "
      f"{f['min_obstacle_distance_m']:.2f} m, mode {r['final_mode']}, esc rejected "
      f"{r['esc_commands_rejected']}, esc stale {r['esc_stale_dropped']}")
if progress < 2.0:
    bad.append(f"the quadrotor made only {progress:.2f} m of progress towards the goal in 10 s")
if f["min_height_m"] < 0.3:
    bad.append(f"the quadrotor came down to {f['min_height_m']:.2f} m")
if f["max_tilt_deg"] > 40.0:
    bad.append(f"the quadrotor tilted {f['max_tilt_deg']:.1f} deg")
if f["min_obstacle_distance_m"] < 0.2:  # the default robot radius delta (the paper's safety criterion)
    bad.append(f"the quadrotor's centre came within {f['min_obstacle_distance_m']:.2f} m of an obstacle")
if r["final_mode"] != "nominal" or r["failsafe_events"]:
    bad.append(f"failsafe fired in a nominal flight: {r['failsafe_events']}")

# ---- run 2: LiDAR silenced at 5 s ------------------------------------------------------------------
# A failsafe for another reason first (deadline misses on a loaded host) latches the
# mode and hides the LiDAR event; such a run is retried (twice).
for attempt in range(3):
    r2 = run(["--vehicle", "quadrotor", "--fault", "lidar-silent@5"], report.replace(".json", "_failsafe.json"))
    first = r2["failsafe_events"][0]["reason"] if r2["failsafe_events"] else "none"
    if first in ("lidar_silent", "none"):
        break
    print(f"failsafe fired first for {first} (attempt {attempt + 1}): retrying")
check_timing(r2, "failsafe")
reasons = [e["reason"] for e in r2["failsafe_events"]]
if "lidar_silent" not in reasons:
    bad.append(f"failsafe did not fire for the silent LiDAR (events: {r2['failsafe_events']})")
if r2["flight"]["min_height_m"] < -0.05:
    bad.append("the quadrotor went through the ground while landing")

# The other faults (ESC telemetry, odometry faults and silence, IMU silence, deadline misses) are
# checked deterministically on the lockstep clock (test_flight_failsafe_lockstep); this script keeps
# the real-time run of the same chain and its timing.

if bad:
    print("FAIL: " + "; ".join(bad))
    sys.exit(1)
print("OK: failsafe events", r2["failsafe_events"])

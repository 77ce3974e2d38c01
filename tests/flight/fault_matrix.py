#!/usr/bin/env python3
"""Fault matrix of irbl-flight on the lockstep clock: one SITL flight per fault (the single-robot
world, quadrotor), its reaction asserted (continue with the fault counted, hover, land) and the
table written as Markdown.

  fault_matrix.py IRBL_FLIGHT OUT.md [--work DIR]

Reactions: "continue" = no failsafe event, the flight goes on, the fault shows in the link counters,
no obstacle within the robot radius; "hover"/"land" = the first failsafe event's mode and reason."""
import datetime
import json
import os
import subprocess
import sys
import tempfile

DURATION = 12.0
# (fault, reaction, reason or counter check, what the check reads)
ROWS = [
    ("lidar-loss@3+3/0.1", "continue", ("lidar_link", "lost"), "LiDAR datagrams lost 10 %"),
    ("lidar-loss@3+3/0.3", "continue", ("lidar_link", "lost"), "LiDAR datagrams lost 30 %"),
    ("lidar-loss@3+3/0.5", "continue", ("lidar_link", "lost"), "LiDAR datagrams lost 50 %"),
    ("lidar-burst@3+3/0.3", "continue", ("lidar_link", "lost"), "30 % lost in bursts of 20"),
    ("lidar-reorder@3+3/0.2", "continue", ("lidar_link", "out_of_order"), "20 % reordered"),
    ("lidar-duplicate@3+3/0.2", "continue", ("lidar_link", "out_of_order"), "20 % duplicated"),
    ("lidar-corrupt@3+3/0.2", "continue", ("lidar_link", "bad_crc"), "20 % with a flipped byte"),
    ("lidar-loss@3/1", "hover", "lidar_silent", "every LiDAR datagram lost"),
    ("lidar-silent@3", "hover", "lidar_silent", "the LiDAR stops"),
    ("imu-silent@3", "land", "imu_silent", "the IMU stops"),
    ("odometry-silent@3", "hover", "odometry_silent", "the odometry stops"),
    ("odometry-nan@3+0.01", "hover", "sensor_fault", "NaN positions for 10 ms"),
    ("odometry-jump@3/2", "hover", "sensor_fault", "the estimate jumps 2 m"),
    ("odometry-stale@3/0.2", "hover", "odometry_silent", "stamps 200 ms old"),
    ("odometry-rate@3/5", "continue", ("odometry_link", "sent"), "odometry at 5 Hz"),
    ("odometry-corrupt@3+3/0.3", "continue", ("odometry_link", "rejected", "malformed"), "30 % with a flipped byte"),
    ("odometry-duplicate@3+3/0.3", "continue", ("odometry_link", "rejected", "reordered"), "30 % duplicated"),
    ("esc-silent@3", "land", "esc_silent", "ESC telemetry lost"),
    ("esc-silent@0/2", "land", "esc_silent", "motor 2's ESC never reports"),
    ("overrun-cell@3+1/2", "hover", "deadline_misses", "cell group at 2 periods per cycle"),
    ("overrun-map@3+0.2/1.5", "continue", None, "map group slow for two cycles"),
]


def dig(rep, path):
    v = rep
    for k in path:
        v = v[k]
    return v


def main():
    flight, out = sys.argv[1], sys.argv[2]
    work = sys.argv[sys.argv.index("--work") + 1] if "--work" in sys.argv else tempfile.mkdtemp(prefix="faults")
    os.makedirs(work, exist_ok=True)
    bad, lines = [], []
    base = None
    for fault, want, check, what in [("", "continue", None, "none (reference flight)")] + ROWS:
        path = os.path.join(work, (fault or "nominal").replace("/", "_").replace("@", "_") + ".json")
        cmd = [flight, "--hal", "sim", "--lockstep", "--scenario", "single", "--duration", str(DURATION),
               "--timing-report", path]
        if fault:
            cmd += ["--fault", fault]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        if p.returncode != 0:
            bad.append(f"{fault}: exit {p.returncode}: {p.stderr[-300:]}")
            continue
        r = json.load(open(path))
        ev = r["failsafe_events"]
        fl = r["flight"]
        got = "continue" if not ev else ev[0]["mode"]
        seq = ", ".join(f"{e['mode']} ({e['reason']}) {e['t_s']:.4f} s" for e in ev) or "none"
        counted = ""
        if want == "continue":
            ok = not ev and r["final_mode"] == "nominal" and fl["min_obstacle_distance_m"] >= 0.2
            if check:
                n = dig(r, check)
                counted = f"{'.'.join(check)} = {n}"
                ok = ok and n > 0
            if base is not None and fl["path_length_m"] < 0.5 * base:
                ok = False
                counted += f"; flew {fl['path_length_m']:.1f} m of the reference's {base:.1f} m"
        else:
            ok = bool(ev) and ev[0]["mode"] == want and ev[0]["reason"] == check and fl["max_tilt_deg"] < 45.0
        if not fault:
            base = fl["path_length_m"]
        if not ok:
            bad.append(f"{fault or 'nominal'}: expected {want} ({check}), got {seq}; {counted}")
        lines.append(f"| `{fault or '-'}` | {what} | {want} | {seq} | {counted or '-'} | "
                     f"{fl['min_obstacle_distance_m']:.2f} | {fl['max_tilt_deg']:.0f} | {'ok' if ok else 'FAIL'} |")
    header = [
        "| fault (`--fault`) | what | expected | failsafe events (mode, reason, time) | counted | "
        "closest obstacle (m) | max tilt (deg) | |",
        "|---|---|---|---|---|---|---|---|",
    ]
    version = subprocess.run([flight, "--version"], capture_output=True, text=True).stdout
    revision = next((l.split(":", 1)[1].strip() for l in version.splitlines() if "revision" in l), "?")
    build = next((l.split(":", 1)[1].strip() for l in version.splitlines() if l.strip().startswith("build")), "?")
    with open(out, "w") as f:
        f.write("# Fault matrix\n\n")
        f.write(f"Generated by `make fault-matrix` (tests/flight/fault_matrix.py) on "
                f"{datetime.date.today().isoformat()}, irbl-flight {revision} ({build} build): one SITL flight per "
                f"fault on the lockstep clock (`irbl-flight --hal sim --lockstep --scenario single --duration "
                f"{DURATION:g} --fault ...`), quadrotor, faults from 3 s. The link faults act on the datagrams of "
                "the SITL's wire path (MID-360 packets into the Livox decoder and frame assembler, odometry "
                "messages into the stream check; app/flight/sitl_links.hpp). `make test` runs the same "
                "matrix and fails on any row that misses its reaction.\n\n")
        f.write("\n".join(header + lines) + "\n\n")
        f.write("Not in this matrix: CAN bus-off and an ENOBUFS storm (the DroneCAN bus's unit tests and the "
                "SocketCAN VM rig, docs/hil.md), a CPU hog at RT priority (the RT executive's timing test; "
                "the lockstep executive injects the overrun instead), a clock step.\n")
    print("\n".join(header + lines))
    if bad:
        print("FAIL:\n  " + "\n  ".join(bad))
        sys.exit(1)
    print("OK: every fault met its reaction")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Fault matrix of irbl-flight: one SITL flight per fault (the single-robot world, quadrotor), its
reaction asserted (continue with the fault counted, hover, land) and the table written as Markdown.
Every row but the CPU hog flies on the lockstep clock; the CPU hog needs real time.

  fault_matrix.py IRBL_FLIGHT OUT.md [--work DIR]

Reactions: "continue" = no failsafe event, the flight goes on, the fault shows in its counters, no
obstacle within the robot radius; "hover"/"land" = the first failsafe event's mode and reason.
Each flight also writes its log: every record the tasks produced is in it, or counted as dropped."""
import datetime
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flight_log_file  # noqa: E402

DURATION = 12.0
TICK_S = 0.0025  # the attitude group's period (config/rate_groups.hpp): one ESC command a tick


def can_counted(r):
    """Each CAN write refused (bus-off or ENOBUFS) dropped one command, superseded by the next tick's,
    none sent late (stale) and none left over: sent + superseded = accepted."""
    b, c = r["esc_bus"], r["can"]
    refused = c["writes_bus_off"] + c["enobufs"]
    ok = (b["write_retries"] == refused == b["dropped_superseded"] and b["dropped_stale"] == 0
          and b["sent"] + b["dropped_superseded"] + b["in_queue"] == b["accepted"]
          and r["esc_nodes"]["rx_rejected"] == 0)
    return ok, (f"refused {refused}, superseded {b['dropped_superseded']}, stale {b['dropped_stale']}, "
                f"bus-off events {b['bus_off_events']}, restarts {c['restarts']}")


def bus_off_window(seconds):
    def check(r):
        ok, text = can_counted(r)
        want = round(seconds / TICK_S)  # one refused write a tick while it lasts
        ok = ok and r["esc_bus"]["bus_off_events"] == 1 and r["can"]["restarts"] == 1
        ok = ok and r["can"]["writes_bus_off"] == want and not r["esc_bus"]["bus_off"]
        return ok, text + f" (expected {want} refused)"
    return check


def enobufs_rate(rate, seconds):
    def check(r):
        ok, text = can_counted(r)
        got = r["can"]["enobufs"] / (seconds / TICK_S)
        return ok and abs(got - rate) < 0.05, text + f"; {got:.3f} of the writes"
    return check


def landed_after_recovery(r):
    """After the bus is back, the landing is flown: down on the ground and level at the end."""
    fl = r["flight"]
    ok = r["final_position"][2] < 0.15 and fl["tilt_deg"] < 10.0
    return ok, f"end: z {r['final_position'][2]:.2f} m, tilt {fl['tilt_deg']:.0f} deg"


def clock_step(seconds):
    def check(r):
        o, l = r["odometry_link"], r["lidar_link"]
        ok = (o["rejected"]["time_step"] == 1 and o["last_time_step_ns"] == round(seconds * 1e9)
              and l["time_steps"] == 1 and abs(l["last_time_step_ns"] - seconds * 1e9) < 20e6
              and l["points_late"] == 0 and l["time_resets"] == 0)
        return ok, (f"odometry time_step {o['rejected']['time_step']} ({o['last_time_step_ns'] / 1e9:+.3f} s), "
                    f"LiDAR time_steps {l['time_steps']} ({l['last_time_step_ns'] / 1e9:+.3f} s), "
                    f"stale {o['rejected']['stale']}, suspect packets {l['packets_time_suspect']}")
    return check


def odometry_time_step(r):
    o = r["odometry_link"]
    return o["rejected"]["time_step"] == 1, f"odometry time_step {o['rejected']['time_step']}, stale {o['rejected']['stale']}"


def cpu_hog(seconds):
    """Real time, so tolerant: the hog ran at SCHED_FIFO on the groups' CPU for about its time, the
    attitude group missed deadlines for it, and the reaction is the deadline rule's: hover when a
    group missed max_consecutive_misses in a row, otherwise continue."""
    def check(r):
        h = r.get("cpu_hog", {})
        att = next(g for g in r["groups"] if g["name"] == "attitude")
        worst = max(g["max_consecutive_misses"] for g in r["groups"])
        limit = r["max_consecutive_misses_limit"]
        hover = any(e["reason"] == "deadline_misses" for e in r["failsafe_events"])
        ok = (h.get("fifo") and h.get("pinned") and abs(h.get("spun_ms", 0) - 1e3 * seconds) < 20
              and att["deadline_misses"] >= 1 and att["missed_wakeups"] >= 0.5 * seconds / TICK_S
              and hover == (worst >= limit))
        misses = ", ".join(f"{g['name']} {g['deadline_misses']}" for g in r["groups"])
        return ok, (f"hog {h.get('spun_ms', 0):.0f} ms at FIFO {h.get('priority')} on CPU {h.get('cpu')}; "
                    f"deadline misses {misses}; longest run {worst} (limit {limit}); attitude wake-ups "
                    f"missed {att['missed_wakeups']}")
    return check


# (fault, reaction, reason or counter check, what, options): a check is a counter path (> 0) or a
# function of the report returning (ok, text); options: rt (real time, with a config), tilt (the
# largest tilt a failsafe row may reach; 45 deg by default), after (a further check).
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
    ("odometry-stale@3/0.2", "hover", "sensor_fault",
     "stamps 200 ms old from 3 s: a step of the stream's time (re-anchored), not to be trusted",
     {"after": odometry_time_step}),
    ("odometry-rate@3/5", "continue", ("odometry_link", "sent"), "odometry at 5 Hz"),
    ("odometry-corrupt@3+3/0.3", "continue", ("odometry_link", "rejected", "malformed"), "30 % with a flipped byte"),
    ("odometry-duplicate@3+3/0.3", "continue", ("odometry_link", "rejected", "reordered"), "30 % duplicated"),
    ("esc-silent@3", "land", "esc_silent", "ESC telemetry lost"),
    ("esc-silent@0/2", "land", "esc_silent", "motor 2's ESC never reports"),
    ("can-bus-off@3+0.1", "continue", bus_off_window(0.1),
     "CAN controller bus-off for 100 ms (restart-ms 100): no frame in or out"),
    ("can-bus-off@3+0.5", "land", "esc_silent",
     "bus-off for 500 ms: ESC telemetry lost past its limit; the motors hold their last command until "
     "the restart, then the landing is flown", {"tilt": 90.0, "after": landed_after_recovery}),
    ("can-enobufs@3+3/0.3", "continue", enobufs_rate(0.3, 3.0), "30 % of the CAN writes fail with ENOBUFS"),
    ("clock-step@3/2", "hover", "sensor_fault", "the sensors' clock steps 2 s forward (PTP re-sync)",
     {"after": clock_step(2.0)}),
    ("clock-step@3/-2", "hover", "sensor_fault", "the sensors' clock steps 2 s back",
     {"after": clock_step(-2.0)}),
    ("overrun-cell@3+1/2", "hover", "deadline_misses", "cell group at 2 periods per cycle"),
    ("overrun-map@3+0.2/1.5", "continue", None, "map group slow for two cycles"),
    ("cpu-hog@3+0.1", "continue", cpu_hog(0.1),
     "a SCHED_FIFO thread above the flight groups spins 100 ms on their CPU (real time)", {"rt": True}),
]


def dig(rep, path):
    v = rep
    for k in path:
        v = v[k]
    return v


def log_accounted(log, r):
    """Every record is in the log or counted dropped: per producer, the sequence gaps are the drops."""
    _, frames, bad, tail = flight_log_file.read(log)
    seqs = {}
    for _, _, kind, pseq, _ in frames:
        seqs.setdefault("attitude" if kind in (3, 4) else kind, []).append(pseq)  # the attitude kinds share one
    gaps = sum(max(s) + 1 - len(set(s)) for s in seqs.values())
    dropped = r["log_dropped"] + r["log_disk_dropped"]
    ok = not bad and not tail and len(frames) == r["log_records"] and gaps == dropped
    return ok, f"log: {len(frames)} records, {gaps} missing, {dropped} counted dropped, {bad} bad"


def pinned_config(work):
    """Every flight group on the last CPU, the CPU hog's."""
    cpu = max(0, (os.cpu_count() or 1) - 1)
    path = os.path.join(work, "pinned.toml")
    with open(path, "w") as f:
        f.write("# fault_matrix.py: every flight group on one CPU, for the CPU hog\n")
        for g in ("attitude", "position", "cell", "map", "planner"):
            f.write(f"[rates.{g}]\ncpu = {cpu}\n")
    return path


def main():
    flight, out = sys.argv[1], sys.argv[2]
    work = sys.argv[sys.argv.index("--work") + 1] if "--work" in sys.argv else tempfile.mkdtemp(prefix="faults")
    os.makedirs(work, exist_ok=True)
    bad, lines = [], []
    base = None
    for row in [("", "continue", None, "none (reference flight)")] + ROWS:
        fault, want, check, what = row[:4]
        opt = row[4] if len(row) > 4 else {}
        name = (fault or "nominal").replace("/", "_").replace("@", "_")
        path, log = os.path.join(work, name + ".json"), os.path.join(work, name + ".log")
        cmd = [flight, "--hal", "sim", "--scenario", "single", "--duration", str(DURATION), "--timing-report", path,
               "--log", log]
        cmd += ["--config", pinned_config(work)] if opt.get("rt") else ["--lockstep"]
        if fault:
            cmd += ["--fault", fault]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        if p.returncode != 0:
            bad.append(f"{fault}: exit {p.returncode}: {p.stderr[-300:]}")
            continue
        r = json.load(open(path))
        ev = r["failsafe_events"]
        fl = r["flight"]
        seq = ", ".join(f"{e['mode']} ({e['reason']}) {e['t_s']:.4f} s" for e in ev) or "none"
        counted = []
        if want == "continue":
            ok = not ev and r["final_mode"] == "nominal" and fl["min_obstacle_distance_m"] >= 0.2
            if callable(check):
                good, text = check(r)
                ok, counted = ok and good, [text]
            elif check:
                n = dig(r, check)
                counted.append(f"{'.'.join(check)} = {n}")
                ok = ok and n > 0
            if base is not None and fl["path_length_m"] < 0.5 * base:
                ok = False
                counted.append(f"flew {fl['path_length_m']:.1f} m of the reference's {base:.1f} m")
        else:
            ok = (bool(ev) and ev[0]["mode"] == want and ev[0]["reason"] == check
                  and fl["max_tilt_deg"] < opt.get("tilt", 45.0))
        if "after" in opt:
            good, text = opt["after"](r)
            ok, counted = ok and good, counted + [text]
        good, text = log_accounted(log, r)
        if not good:
            ok = False
            counted.append(text)
        if not fault:
            base = fl["path_length_m"]
        if not ok:
            bad.append(f"{fault or 'nominal'}: expected {want} ({check if isinstance(check, str) else 'counted'}), "
                       f"got {seq}; {'; '.join(counted)}")
        lines.append(f"| `{fault or '-'}` | {what} | {want} | {seq} | {'; '.join(counted) or '-'} | "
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
                f"{DURATION:g} --fault ... --log ...`), quadrotor, faults from 3 s; the CPU hog in real time, with "
                "every flight group pinned to one CPU. The link faults act on the datagrams of the SITL's wire "
                "path (MID-360 packets into the Livox decoder and frame assembler, odometry messages into the "
                "stream check; app/flight/sitl_links.hpp), the CAN faults on the robot's DroneCAN ESC bus over "
                "the SITL's in-process CAN transport to simulated ESC nodes (app/flight/sitl_can.hpp). Every "
                "flight's log holds every record its tasks produced, or counts it as dropped. `make test` runs "
                "the same matrix and fails on any row that misses its reaction.\n\n")
        f.write("\n".join(header + lines) + "\n\n")
        f.write("The CPU hog's row is timing-dependent and checked with tolerance: the hog ran at SCHED_FIFO "
                "on the groups' CPU for about its time, the attitude group missed deadlines for it, and the "
                "reaction is the deadline rule's (a single stall is one miss per group, under the limit). "
                "Not in this matrix: a CAN bus-off long enough to lose the vehicle with its motors on a held "
                "command (past about 0.5 s on this flight, nothing on the flight computer reaches the motors), "
                "ESCs that stop their motors on a command timeout (the simulated ESCs hold their last command, "
                "as irbl-esc-sim does).\n")
    print("\n".join(header + lines))
    if bad:
        print("FAIL:\n  " + "\n  ".join(bad))
        sys.exit(1)
    print("OK: every fault met its reaction")


if __name__ == "__main__":
    main()

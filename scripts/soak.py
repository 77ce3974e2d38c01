#!/usr/bin/env python3
"""Soak: SITL missions back to back for a fixed time, the fault matrix cycling, one fault per
mission; then what an hour of flying left behind: allocations after init, deadline misses and
overruns per group, failsafe events, flight-log records written, dropped and recovered.

  soak.py BIN_DIR OUT_DIR [--seconds 3600] [--mission 120] [--lockstep]

Real time by default (the RT executive at SCHED_FIFO where permitted, so overruns are the host's);
--lockstep flies the same missions on simulated time. Each mission is a forest world with its own
seed; the fault starts 20 s in with the matrix's duration (those that stop a sensor hold to the
end). Writes OUT_DIR/soak-report.md and OUT_DIR/soak.json; exits 1 when an allocation after init, a lost log
record (written but not recovered, and not counted as dropped) or a crash is seen."""
import datetime
import json
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "flight"))
from fault_matrix import ROWS, pinned_config  # noqa: E402  the same faults and expected reactions


def arg(name, default):
    return type(default)(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


def mission_fault(spec):
    """The matrix's fault, 3 s into its 12 s flight, moved to 20 s into a mission (same duration)."""
    return re.sub(r"@3(?=[+/]|$)", "@20", spec)


def main():
    bindir, out = sys.argv[1], sys.argv[2]
    seconds, mission_s, lockstep = arg("--seconds", 3600.0), arg("--mission", 120.0), "--lockstep" in sys.argv
    flight, logconv = os.path.join(bindir, "irbl-flight"), os.path.join(bindir, "irbl-logconv")
    os.makedirs(out, exist_ok=True)
    # Real time: not the lockstep-only overruns (the CPU hog stands for them); lockstep: not the
    # real-time-only rows. The CPU hog needs the flight groups pinned to its CPU.
    def real_time_only(r):
        return len(r) > 4 and r[4].get("rt", False)
    faults = [(r[0], real_time_only(r)) for r in ROWS
              if (not real_time_only(r) if lockstep else not r[0].startswith("overrun-"))]
    missions, problems = [], []
    flown = 0.0
    t_wall = time.monotonic()
    k = 0
    while flown < seconds:
        spec, pinned = faults[k % len(faults)]
        fault = mission_fault(spec)
        rep, log = os.path.join(out, f"m{k:03d}.json"), os.path.join(out, f"m{k:03d}.log")
        cmd = [flight, "--hal", "sim", "--scenario", "forest", "--seed", str(k + 1), "--duration", str(mission_s),
               "--timing-report", rep, "--log", log, "--fault", fault] + (["--lockstep"] if lockstep else [])
        if pinned:
            cmd += ["--config", pinned_config(out)]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=mission_s * 20 + 120)
        row = {"mission": k, "fault": fault, "exit": p.returncode}
        if p.returncode != 0 or not os.path.exists(rep):
            problems.append(f"mission {k} ({fault}): exit {p.returncode}: {p.stderr[-300:]}")
        else:
            r = json.load(open(rep))
            s = json.loads(subprocess.run([logconv, "--summary", log], capture_output=True, text=True).stdout)
            groups = {g["name"]: (g["missed_wakeups"], g["overruns"]) for g in r["groups"]}
            row.update(
                allocations=r["allocations_after_init"], groups=groups,
                failsafe=[f"{e['mode']} ({e['reason']})" for e in r["failsafe_events"]],
                log_written=r["log_records"], log_dropped=r["log_dropped"] + r["log_disk_dropped"],
                log_recovered=s["records"], log_missing=s["missing_records"], log_torn=s["torn_tail_bytes"],
                min_obstacle_m=r["flight"]["min_obstacle_distance_m"], final_mode=r["final_mode"])
            if row["allocations"]:
                problems.append(f"mission {k}: {row['allocations']} allocations after init")
            if row["log_recovered"] != row["log_written"] or row["log_missing"]:
                problems.append(f"mission {k}: log wrote {row['log_written']}, recovered {row['log_recovered']}, "
                                f"missing {row['log_missing']}")
            os.remove(log)  # the summary is kept; an hour of logs is not
        missions.append(row)
        flown += mission_s
        k += 1
    wall = time.monotonic() - t_wall

    ok = [m for m in missions if "allocations" in m]
    names = sorted({g for m in ok for g in m["groups"]})
    miss = {g: sum(m["groups"].get(g, (0, 0))[0] for m in ok) for g in names}
    over = {g: sum(m["groups"].get(g, (0, 0))[1] for m in ok) for g in names}
    events = {}
    for m in ok:
        for e in m["failsafe"]:
            events[e] = events.get(e, 0) + 1
    total = {
        "date": datetime.datetime.utcnow().strftime("%Y-%m-%dT%H:%MZ"),
        "build": subprocess.run([flight, "--version"], capture_output=True, text=True).stdout.splitlines()[1:3],
        "clock": "lockstep" if lockstep else "real time", "flown_s": flown, "wall_s": round(wall, 1),
        "missions": len(missions), "crashed": len(missions) - len(ok),
        "allocations_after_init": sum(m["allocations"] for m in ok),
        "missed_wakeups": miss, "overruns": over, "failsafe_events": events,
        "log_written": sum(m["log_written"] for m in ok), "log_dropped": sum(m["log_dropped"] for m in ok),
        "log_recovered": sum(m["log_recovered"] for m in ok), "log_torn_bytes": sum(m["log_torn"] for m in ok),
        "min_obstacle_m": min((m["min_obstacle_m"] for m in ok), default=None), "problems": problems,
    }
    json.dump({"total": total, "missions": missions}, open(os.path.join(out, "soak.json"), "w"), indent=1)
    lines = [f"# Soak: {flown / 60:.0f} min of SITL missions ({total['clock']})", "",
             f"{total['date']}, {' '.join(x.strip() for x in total['build'])}; {len(missions)} forest missions of "
             f"{mission_s:g} s, one fault of the matrix each; {wall / 60:.1f} min of wall time.", "",
             "| figure | value |", "|---|---|",
             f"| missions (crashed) | {len(missions)} ({total['crashed']}) |",
             f"| allocations after init | {total['allocations_after_init']} |",
             f"| missed wake-ups per group | {', '.join(f'{g} {n}' for g, n in miss.items())} |",
             f"| overruns per group | {', '.join(f'{g} {n}' for g, n in over.items())} |",
             f"| failsafe events | {', '.join(f'{e} x{n}' for e, n in sorted(events.items())) or 'none'} |",
             f"| log records written / recovered / dropped (counted) | {total['log_written']} / "
             f"{total['log_recovered']} / {total['log_dropped']} |",
             f"| closest obstacle (m) | {total['min_obstacle_m']:.2f} |" if ok else "| closest obstacle | - |",
             f"| problems | {'; '.join(problems) or 'none'} |", ""]
    open(os.path.join(out, "soak-report.md"), "w").write("\n".join(lines))
    print("\n".join(lines))
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""`irbl-sim table --scale` on a tiny sweep: --list prints one command per run, the table's rows
(scale.csv) are what the runs' metrics.json summaries give when recomputed here (means of the
defined per-run values, SR averaged, contacts and overflows summed), each summary agrees with its
own per-robot records, and --collect rewrites the same table from the run files."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

ROBOTS, FOVS, DELTA, SEEDS, MAX_TIME = 4, ["full", "half"], 0.2, [1, 2], 20


def sweep(sim, out, extra):
    cmd = [sim, "table", "--scale", "--robots", str(ROBOTS), "--fovs", ",".join(FOVS), "--deltas", str(DELTA),
           "--seeds", ",".join(map(str, SEEDS)), "--max-time", str(MAX_TIME), "--jobs", "2", "--out", out] + extra
    return subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True).stdout


def value(x):
    return None if x in ("-", "") else float(x)


def mean_defined(xs):
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    return sum(xs) / len(xs) if xs else None


def close(a, b, tol):
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= tol


def check_summary(m, where, bad):
    """The run's summary from its per-robot records (metrics.hpp's rules)."""
    per, s = m["per_robot"], m["summary"]
    n = len(per)
    for k, key in enumerate(("acc_ok", "reached", "safe")):
        share = sum(1 for r in per if r[key]) / n
        if abs(s["sr"][k] - share) > 1e-12:
            bad.append(f"{where}: sr[{k}] {s['sr'][k]} but {share} of the robots are {key}")
    for r in per:  # safe: clear of obstacles by delta and of every robot by 2 delta (one radius for all)
        clear = (r["d_obs_min"] is None or r["d_obs_min"] >= DELTA) and (r["d_min"] is None or r["d_min"] >= 2 * DELTA)
        if r["safe"] != clear:
            bad.append(f"{where}: safe {r['safe']} with d_obs_min {r['d_obs_min']}, d_min {r['d_min']}")
    robot = sum(r["robot_collisions"] for r in per) // 2
    obstacle = sum(r["obstacle_collisions"] for r in per)
    if (s["robot_collisions"], s["obstacle_collisions"], s["collisions"]) != (robot, obstacle, robot + obstacle):
        bad.append(f"{where}: contacts {s['robot_collisions']} + {s['obstacle_collisions']}, "
                   f"per robot {robot} + {obstacle}")
    for cap, total in s["overflows"].items():
        if total != sum(r["overflows"][cap] for r in per):
            bad.append(f"{where}: overflows {cap} {total} is not the robots' sum")


def main():
    sim, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    bad = []
    listed = [l for l in sweep(sim, out, ["--list"]).splitlines() if l.strip()]
    if len(listed) != len(FOVS) * len(SEEDS) or not all(" run --scenario swarm " in l for l in listed):
        bad.append(f"--list printed {len(listed)} commands, want {len(FOVS) * len(SEEDS)} swarm runs")
    if os.path.exists(out + "/runs"):
        bad.append("--list ran something")
    sweep(sim, out, [])
    with open(out + "/scale.csv") as f:
        rows = list(csv.DictReader(f))
    if [(r["robots"], r["fov"], value(r["delta"])) for r in rows] != [(str(ROBOTS), f, DELTA) for f in FOVS]:
        bad.append(f"rows {[(r['robots'], r['fov'], r['delta']) for r in rows]}")
    for row in rows:
        runs = []
        for seed in SEEDS:
            d = f"{out}/runs/swarm_n{ROBOTS}_{row['fov']}_d{DELTA:g}_s{seed}"
            with open(d + "/metrics.json") as f:
                m = json.load(f)
            if (m["robots"], m["delta"], m["seed"], m["scenario"]) != (ROBOTS, DELTA, seed, "swarm"):
                bad.append(f"{d}: robots {m['robots']} delta {m['delta']} seed {m['seed']} scenario {m['scenario']}")
            check_summary(m, d, bad)
            runs.append(m["summary"])
        where = f"row {row['fov']}"
        if int(row["runs"]) != len(runs):
            bad.append(f"{where}: {row['runs']} runs, {len(runs)} run files")
        for key in ("l", "t", "v_mean", "v_max", "d_min", "d_obs_min"):
            want = mean_defined([s[key] for s in runs])
            if not close(value(row[key]), want, 6e-5):
                bad.append(f"{where}: {key} {row[key]}, runs give {want}")
        for k, key in enumerate(("sr_acc", "sr_goal", "sr_safe")):
            want = sum(s["sr"][k] for s in runs) / len(runs)
            if not close(value(row[key]), want, 6e-5):
                bad.append(f"{where}: {key} {row[key]}, runs give {want}")
        for key, field in (("contacts", "collisions"), ("robot_contacts", "robot_collisions"),
                           ("obstacle_contacts", "obstacle_collisions")):
            if int(row[key]) != sum(s[field] for s in runs):
                bad.append(f"{where}: {key} {row[key]}, runs give {sum(s[field] for s in runs)}")
        caps = list(runs[0]["overflows"].keys())
        for cap in caps:
            if int(row["overflows_" + cap]) != sum(s["overflows"][cap] for s in runs):
                bad.append(f"{where}: overflows_{cap} {row['overflows_' + cap]}")
        if int(row["overflows"]) != sum(sum(s["overflows"].values()) for s in runs):
            bad.append(f"{where}: overflows {row['overflows']}")
    with open(out + "/scale.md") as f:
        md_rows = [l for l in f if l.startswith(f"| {ROBOTS} |")]
    if len(md_rows) != len(rows):
        bad.append(f"scale.md has {len(md_rows)} rows, scale.csv {len(rows)}")
    with open(out + "/scale.csv") as f:
        first = f.read()
    sweep(sim, out, ["--collect"])
    with open(out + "/scale.csv") as f:
        if f.read() != first:
            bad.append("--collect wrote a different scale.csv from the same runs")
    if bad:
        print("FAIL:\n" + "\n".join(bad[:30]))
        return 1
    print(f"scale table ok: {len(rows)} rows from {len(rows) * len(SEEDS)} runs")
    return 0


if __name__ == "__main__":
    sys.exit(main())

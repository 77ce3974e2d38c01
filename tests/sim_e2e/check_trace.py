#!/usr/bin/env python3
"""`irbl-sim run --trace`: the trace does not change the run (metrics.json byte-identical to the run
without it), has one row per robot per 100 ms window, and its positions are the trajectory's
(trajectories.csv, an independent record written by the metrics recorder: the trace row of the
window starting at t is the state after it, at t + 0.1 s). A trace that cannot be opened or
written (a missing folder, /dev/full) fails the run with an error instead of losing the rows."""
import csv
import filecmp
import subprocess
import sys


def run(sim, out, extra, check=True, max_time="8"):
    cmd = [sim, "run", "--out", out, "--quiet", "--no-plot", "--deterministic", "--threads", "2",
           "--scenario", "crossing", "--robots", "2", "--seed", "3", "--max-time", max_time] + extra
    return subprocess.run(cmd, check=check, stderr=subprocess.PIPE, text=True)


def main():
    sim, out = sys.argv[1], sys.argv[2]
    run(sim, out + "/plain", [])
    run(sim, out + "/traced", ["--trace", out + "/trace.csv"])
    bad = []
    if not filecmp.cmp(out + "/plain/metrics.json", out + "/traced/metrics.json", shallow=False):
        bad.append("--trace changed metrics.json")
    with open(out + "/trace.csv") as f:
        trace = list(csv.DictReader(f))
    with open(out + "/traced/trajectories.csv") as f:
        traj = {(r["robot"], round(float(r["t"]), 2)): r for r in csv.DictReader(f)}
    windows = {}
    for r in trace:
        windows.setdefault(r["robot"], []).append(float(r["t"]))
    if sorted(windows) != ["0", "1"]:
        bad.append(f"robots in the trace: {sorted(windows)}")
    for robot, ts in windows.items():
        if len(ts) < 70 or any(abs(b - a - 0.1) > 1e-6 for a, b in zip(ts, ts[1:])):
            bad.append(f"robot {robot}: {len(ts)} rows, not one per 100 ms window")
    matched = 0
    for r in trace:
        q = traj.get((r["robot"], round(float(r["t"]) + 0.1, 2)))
        if q is None:
            continue
        matched += 1
        for k in ("x", "y", "z"):
            if abs(float(r[k]) - float(q[k])) > 1e-3:
                bad.append(f"robot {r['robot']} t {r['t']}: trace {k} {r[k]}, trajectory {q[k]}")
                break
    if matched < 0.9 * len(trace):
        bad.append(f"only {matched} of {len(trace)} trace rows found in the trajectory")
    if any(int(r["path_n"]) < 2 for r in trace[20:]):
        bad.append("an iRBL robot without an A* path after 1 s")
    for target in (out + "/no/such/folder/trace.csv", "/dev/full"):
        r = run(sim, out + "/bad", ["--trace", target], check=False, max_time="1")
        if r.returncode == 0 or "trace" not in r.stderr:
            bad.append(f"--trace {target}: exit {r.returncode}, stderr {r.stderr.strip()!r}")
    if bad:
        print("\n".join(bad[:20]))
        return 1
    print(f"trace ok: {len(trace)} rows, {matched} matched to the trajectory")
    return 0


if __name__ == "__main__":
    sys.exit(main())

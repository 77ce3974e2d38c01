#!/usr/bin/env python3
"""End-to-end check of one `irbl-sim run`: every robot reached its goal, no collision, robots
never closer than 2*delta (the paper's safety property), and (with --twin) the same seed gives
the same metrics.json byte for byte."""
import json
import subprocess
import sys
import filecmp


def run(sim, out, args):
    cmd = [sim, "run", "--out", out, "--quiet", "--no-plot", "--deterministic", "--threads", "2"] + args
    subprocess.run(cmd, check=True)
    with open(out + "/metrics.json") as f:
        return json.load(f)


def main():
    sim, out, delta = sys.argv[1], sys.argv[2], float(sys.argv[3])
    twin = "--twin" in sys.argv
    args = [a for a in sys.argv[4:] if a != "--twin"]
    m = run(sim, out, args + ["--delta", str(delta)])
    s = m["summary"]
    bad = []
    for i, r in enumerate(m["per_robot"]):
        if not r["reached"]:
            bad.append(f"robot {i} did not reach its goal")
    if s["collisions"] != 0:
        bad.append(f"{s['collisions']} collisions")
    if m["robots"] > 1 and (s["d_min"] is None or s["d_min"] < 2 * delta):
        bad.append(f"d_min {s['d_min']} < 2 delta = {2 * delta}")
    # The cell was kept inside what the (upright) MID-360 sees: -7..52 deg, to the 0.25 deg grid.
    cov = m["sensing"]["band_deg"]
    if m["sensing"]["lidar_mount"] == "upright" and not m["sensing"]["perfect"]:
        if cov is None or abs(cov[0] + 7.0) > 0.25 or abs(cov[1] - 52.0) > 0.25:
            bad.append(f"sensor band {cov}, expected the MID-360's -7..52 deg")
    if twin:
        m2 = run(sim, out + "_twin", args + ["--delta", str(delta)])
        if not filecmp.cmp(out + "/metrics.json", out + "_twin/metrics.json", shallow=False):
            bad.append("same seed gave a different metrics.json")
    print(json.dumps(s))
    if bad:
        print("FAIL: " + "; ".join(bad))
        sys.exit(1)
    print("OK")


main()

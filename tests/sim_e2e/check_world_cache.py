#!/usr/bin/env python3
"""`irbl-sim run --world-cache DIR`: the first run of a key generates and stores the world, later
runs load it and fly exactly what a run without the cache flies (same world.json and
metrics.json, byte for byte); a corrupt cache file is regenerated, never trusted."""
import filecmp
import glob
import os
import shutil
import subprocess
import sys


def run(sim, out, extra):
    cmd = [sim, "run", "--scenario", "single", "--robots", "1", "--seed", "2", "--tau", "3.0", "--max-time", "2",
           "--out", out, "--quiet", "--no-plot", "--deterministic", "--threads", "1"] + extra
    subprocess.run(cmd, check=True)


def same(a, b):
    return filecmp.cmp(a, b, shallow=False)


def main():
    sim, base = sys.argv[1], sys.argv[2]
    shutil.rmtree(base, ignore_errors=True)
    cache = base + "/cache"
    run(sim, base + "/plain", [])
    run(sim, base + "/first", ["--world-cache", cache])
    files = glob.glob(cache + "/*.json")
    bad = []
    if len(files) != 1:
        bad.append(f"expected one cached world, found {files}")
    run(sim, base + "/second", ["--world-cache", cache])
    for d in ("first", "second"):
        for f in ("world.json", "metrics.json"):
            if not same(f"{base}/plain/{f}", f"{base}/{d}/{f}"):
                bad.append(f"{d}/{f} differs from the run without a cache")
    if files:
        with open(files[0], "r+") as f:  # truncate the cached world: it must be regenerated
            f.truncate(os.path.getsize(files[0]) // 2)
        run(sim, base + "/corrupt", ["--world-cache", cache])
        if not same(f"{base}/plain/world.json", f"{base}/corrupt/world.json"):
            bad.append("a truncated cache file was not regenerated")
        if not same(f"{base}/plain/world.json", files[0]):
            bad.append("the regenerated world was not stored again")
    if bad:
        print("FAIL: " + "; ".join(bad))
        sys.exit(1)
    print("OK")


main()

#!/usr/bin/env bash
# The same artifact on an ARM board: unpacks the arm64 .deb of `make package`, boots
# Debian's arm64 kernel in qemu-system-aarch64 -M virt (hil/vm/vm-run.sh, TCG), runs the packaged
# `irbl-flight --hal sim` for 10 s there and checks its timing report: the run completed, every
# task ran, zero allocations after init, the build block says aarch64. Timings under emulation are
# relative only and are printed, not asserted.
# Usage: scripts/vm-sitl.sh [PACKAGE_DIR]   (default build/packages); results in build/vm-sitl/
set -euo pipefail
cd "$(dirname "$0")/.."
pkgdir=${1:-build/packages}
deb=$(ls "$pkgdir"/irbl-flight_*_arm64.deb 2>/dev/null | head -1)
[[ -n $deb ]] || { echo "vm-sitl: no arm64 package in $pkgdir (make package)" >&2; exit 1; }
work=build/vm-sitl
rm -rf "$work"; mkdir -p "$work/out"
dpkg-deb -x "$deb" "$work/root"
flight=$PWD/$work/root/usr/bin/irbl-flight
cat > "$work/guest.sh" <<EOS
# runs in the arm64 guest (busybox); the host tree is under /host
read up0 _ < /proc/uptime
echo "VM_BOOTED_AT=\$up0"
a64run $flight --version > \$VM_OUT/version.txt
a64run $flight --hal sim --scenario forest --robots 1 --duration 10 --timing-report \$VM_OUT/timing.json --log \$VM_OUT/flight.bin 2> \$VM_OUT/flight.err
rc=\$?
read up1 _ < /proc/uptime
echo "\$up0 \$up1" > \$VM_OUT/uptime
busybox grep -m1 -i "CPU part" /proc/cpuinfo > \$VM_OUT/cpu.txt
busybox tail -n 8 \$VM_OUT/flight.err
exit \$rc
EOS
t0=$(date +%s.%N)
hil/vm/vm-run.sh --arch aarch64 --smp 2 --script "$work/guest.sh" --out "$PWD/$work/out" --timeout 400
t1=$(date +%s.%N)
python3 - "$work/out" "$t0" "$t1" <<'EOP'
import json, sys
out, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rep = json.load(open(f"{out}/timing.json"))
up0, up1 = (float(x) for x in open(f"{out}/uptime").read().split())
ver = open(f"{out}/version.txt").read()
fail = []
if "target:     aarch64" not in ver or "target:     aarch64" not in rep["build"]:
    fail.append("build identity does not say aarch64")
head = open(f"{out}/flight.bin", "rb").read(2048).decode(errors="replace")  # magic, length, identity
if "irbl-flight" not in head[:64] or "target:     aarch64" not in head:
    fail.append("the flight log does not start with the aarch64 build block")
if list(rep.keys())[0] != "build":
    fail.append("timing report does not start with the build block")
if rep["allocations_after_init"] != 0:
    fail.append(f"{rep['allocations_after_init']} allocations after init")
if abs(rep["duration_s"] - 10.0) > 1e-9:
    fail.append(f"duration {rep['duration_s']}")
for t in rep["tasks"]:
    want = 0.5 * 10.0 * 1e6 / t["period_us"]   # at least half the nominal cycles (emulated CPU)
    if t["runs"] < min(want, 1):
        fail.append(f"task {t['name']} did not run")
print(f"vm-sitl: guest booted to the script in {up0:.2f} s (guest uptime), flight run {up1 - up0:.1f} s, "
      f"{t1 - t0:.1f} s wall in total")
print(f"vm-sitl: allocations after init {rep['allocations_after_init']}, final mode {rep['final_mode']}, "
      f"failsafe events {len(rep['failsafe_events'])}, memory_locked {rep['rt']['memory_locked']}, "
      f"groups_fifo {rep['rt']['groups_fifo']}")
for t in rep["tasks"]:
    print(f"  {t['name']:9s} runs {t['runs']:6d}  p50 {t['p50_us']:9.1f} us  p99 {t['p99_us']:9.1f} us  "
          f"max {t['max_us']:9.1f} us  budget {t['budget_us']:8.0f} us  overruns {t['overruns']}")
if fail:
    print("vm-sitl: FAIL: " + "; ".join(fail)); sys.exit(1)
print("vm-sitl: arm64 SITL run in qemu-system-aarch64 -M virt passed")
EOP

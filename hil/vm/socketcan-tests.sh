#!/bin/sh
# The SocketCAN test run, executed inside the x86_64 VM (hil/vm/vm-run.sh; `make test-vm`):
#   1. vcan0 with the host's iproute2 (`ip link add dev vcan0 type vcan`);
#   2. the `socketcan`-labelled gtests (run as binaries: the build tree is read-only in the guest);
#   3. end to end: irbl-can-loadtest sends RawCommand at 400 Hz for 10 s to irbl-esc-sim, receives
#      Status; every command accounted for; command latency p50/p99 reported;
#   4. `ip link set vcan0 down` injected during a second run: fault raised, then recovered;
#   5. a candump log written by us, replayed by canplayer and recorded by `candump -L`, gives the
#      identical frame sequence.
# Usage (in the guest): sh socketcan-tests.sh [BUILD_DIR]   (default build/release). Reports in $VM_OUT.
set -u
B=${1:-build/release}/bin
OUT=${VM_OUT:-/tmp}
T=/tmp/sct; mkdir -p "$T"
fail=0
step() { echo; echo "=== socketcan-tests: $*"; }
check() { if [ "$1" -eq 0 ]; then echo "--- PASS: $2"; else echo "--- FAIL: $2 (exit $1)"; fail=1; fi; }

step "vcan0"
ip link add dev vcan0 type vcan && ip link set vcan0 up || { echo "cannot create vcan0"; exit 10; }
ip -brief link show vcan0

step "socketcan gtests"
"$B/test_socketcan_transport" --gtest_color=no > "$T/gtest.txt" 2>&1
rc=$?
tail -n 12 "$T/gtest.txt"
if grep -q "SKIPPED \*\*\*" "$T/gtest.txt"; then echo "tests skipped inside the VM: not a pass"; rc=1; fi
check $rc "test_socketcan_transport"

step "e2e: 400 Hz RawCommand for 10 s -> irbl-esc-sim -> Status (I/O thread)"
# The simulated ESCs stand for separate devices: on a real bus they take no flight CPU, so here they
# run below the flight side's SCHED_FIFO 50 (but above normal tasks, so they answer promptly).
chrt -f 40 "$B/irbl-esc-sim" --iface vcan0 --motors 4 > "$T/esc_sim.json" &
SIM=$!
sleep 0.3
"$B/irbl-can-loadtest" --iface vcan0 --rate 400 --duration 10 --motors 4 --min-status 8000 --rt-priority 50 \
  --report "$OUT/loadtest_400hz.json"
check $? "400 Hz x 10 s (SCHED_FIFO RT + I/O threads), every command accounted for"

step "e2e: the same for 5 s with the I/O poll inline in the RT thread (--io inline)"
"$B/irbl-can-loadtest" --iface vcan0 --rate 400 --duration 5 --motors 4 --min-status 4000 --rt-priority 50 --io inline \
  --report "$OUT/loadtest_400hz_inline.json"
check $? "400 Hz x 5 s inline I/O, every command accounted for"

step "e2e: ip link set vcan0 down injected (fault raised, then recovered)"
# Under TCG on a loaded host the injector's `ip` commands can take a second or more each: the run
# lasts 8 s so the link is back (and the bus reopened) well before it ends (4 s once failed that way:
# the link came up only after the run).
( sleep 1.5; ip link set vcan0 down; echo "   [injected: vcan0 down]"; sleep 0.5; ip link set vcan0 up; echo "   [vcan0 up]" ) &
INJ=$!
"$B/irbl-can-loadtest" --iface vcan0 --rate 400 --duration 8 --motors 4 --expect-fault --rt-priority 50 --report "$OUT/loadtest_link_down.json"
check $? "link down -> fault raised and recovered, commands accounted for"
wait $INJ
kill $SIM 2>/dev/null; wait $SIM 2>/dev/null
cat "$T/esc_sim.json"

step "candump log: ours -> canplayer -> candump -L -> identical frames"
"$B/irbl-candump-tool" gen --out "$T/ours.log" --iface vcan0 --transfers 200
N=$(grep -c . "$T/ours.log")
timeout 20 candump -L -n "$N" vcan0 > "$T/recorded.log" &
CD=$!
sleep 0.5
canplayer -I "$T/ours.log"
wait $CD
"$B/irbl-candump-tool" compare "$T/ours.log" "$T/recorded.log"
check $? "canplayer replay of our log recorded back identically ($N frames)"
cp "$T/ours.log" "$T/recorded.log" "$OUT/" 2>/dev/null

echo
if [ $fail -eq 0 ]; then echo "=== socketcan-tests: ALL PASSED"; else echo "=== socketcan-tests: FAILURES"; fi
exit $fail

#!/usr/bin/env bash
# Live path through a real kernel network stack: a network namespace made here, a veth pair
# (sensor side in the root namespace, host side 192.168.1.5 in the namespace, MACs of the
# synthetic capture), tcpreplay puts the capture on the sensor side at MULTIPLIER x its timing,
# irbl-livox-listen (the live receiver) in the namespace must get every point of the ground
# truth (count + mm sums), else it prints the loss and the test fails. MULTIPLIER "top" sends as
# fast as tcpreplay can. With LOOPS > 1 the capture is sent LOOPS times as one continuous stream
# (loop_capture.py): more than the kernel buffer holds, so the kernel may drop some (counted), and
# the test checks that nothing the kernel delivered is lost in the receiver. Needs root (ip netns);
# exits 77 (ctest: skipped) without it. All traffic stays inside the machine.
#   netns_tcpreplay_test.sh LISTEN_BIN CAPTURE.pcap TRUTH.json MULTIPLIER REPORT.json [LOOPS]
set -euo pipefail
listen=$1 capture=$2 truth=$3 mult=${4:-1} report=${5:-/tmp/irbl-livox-netns-$$.json} loops=${6:-1}
here=$(cd "$(dirname "$0")" && pwd)
if [[ $(id -u) -ne 0 ]]; then echo "netns test: needs root (ip netns, veth); skipped"; exit 77; fi
for tool in ip tcpreplay; do
  command -v "$tool" >/dev/null || { echo "netns test: $tool missing (toolchain/install-deps.sh installs it)"; exit 1; }
done
ns=irbl-lvx-$$ a=lvxa$$ b=lvxb$$ ready=$(mktemp -u /tmp/irbl-lvx-ready.XXXXXX) pid="" looped=""
cleanup() {
  [[ -n $pid ]] && kill "$pid" 2>/dev/null || true
  ip link del "$a" 2>/dev/null || true
  ip netns del "$ns" 2>/dev/null || true
  rm -f "$ready" ${looped:+"$looped"}
}
trap cleanup EXIT
truth_opt=(--truth "$truth")
if (( loops > 1 )); then
  looped=$(mktemp /tmp/irbl-lvx-loop.XXXXXX.pcap)
  python3 "$here/loop_capture.py" "$capture" "$looped" "$loops"
  capture=$looped truth_opt=()
fi
ip netns add "$ns"
ip link add "$a" type veth peer name "$b"
ip link set "$b" netns "$ns"
ip link set "$a" address 02:00:00:00:00:0c up
ip netns exec "$ns" ip link set lo up
ip netns exec "$ns" ip link set "$b" address 02:00:00:00:00:05
ip netns exec "$ns" ip addr add 192.168.1.5/24 dev "$b"
ip netns exec "$ns" ip link set "$b" up
ip netns exec "$ns" "$listen" --host-ip 192.168.1.5 --sensor-ip 192.168.1.12 "${truth_opt[@]}" \
  --idle 1.5 --timeout 30 --ready-file "$ready" --report "$report" >/dev/null &
pid=$!
for _ in $(seq 100); do [[ -f $ready ]] && break; sleep 0.1; done
[[ -f $ready ]] || { echo "netns test: receiver did not start"; exit 1; }
if [[ $mult == top ]]; then speed=(--topspeed); else speed=(--multiplier="$mult"); fi
tcpreplay -q -i "$a" "${speed[@]}" "$capture" >/dev/null
rc=0
wait "$pid" || rc=$?
pid=""
cat "$report"
if (( loops > 1 )); then
  # What the kernel delivered is all accounted: accepted, its points in frames or "no return".
  python3 - "$report" "$loops" "$(python3 -c "import json;t=json.load(open('$truth'));print(t['point_packets']+t['imu_packets'])")" <<'PY' || rc=1
import json, sys
r, loops, per_pass = json.load(open(sys.argv[1])), int(sys.argv[2]), int(sys.argv[3])
a, p = r['assembler'], r['parser']
sent = loops * per_pass
print(f"netns burst: sent {sent} datagrams, delivered {r['datagrams']}, kernel dropped {r['kernel_dropped']} "
      f"(udp_cnt lost {p['lost_packets']}), held for room {r['held_for_room']}; {r['points']} points in {r['frames']} frames; "
      f"receiver drops: no_buffer {a['points_no_buffer']} frame_full {a['points_frame_full']} late {a['points_late']} "
      f"imu_queue_full {r['imu_queue_full']}")
bad = [k for k in ('points_no_buffer', 'frames_no_buffer', 'points_frame_full', 'points_late') if a[k]]
bad += [k for k in ('rejected', 'imu_queue_full', 'truncated', 'wrong_port', 'foreign_sensor') if r[k]]
if p['accepted'] != r['datagrams']: bad.append('accepted != datagrams')
if r['points'] != p['points'] - a['points_no_return']: bad.append('points != parsed - no_return')
if r['datagrams'] + r['kernel_dropped'] > sent: bad.append('more delivered + dropped than sent')
if bad: print('netns burst: LOST in the receiver:', bad); sys.exit(1)
PY
  exit $rc
fi
if [[ $rc -eq 2 ]]; then
  echo "netns test: LOSS at ${mult}x: $(python3 -c "import json;r=json.load(open('$report'));print(r['lost_points'],'of',r['truth_points'],'points lost')" 2>/dev/null)"
fi
exit $rc

#!/usr/bin/env bash
# Live path through a real kernel network stack: a network namespace made here, a veth pair
# (sensor side in the root namespace, host side 192.168.1.5 in the namespace, MACs of the
# synthetic capture), tcpreplay puts the capture on the sensor side at MULTIPLIER x its timing,
# irbl-livox-listen (the live receiver) in the namespace must get every point of the ground
# truth (count + mm sums), else it prints the loss and the test fails. Needs root (ip netns);
# exits 77 (ctest: skipped) without it. All traffic stays inside the machine.
#   netns_tcpreplay_test.sh LISTEN_BIN CAPTURE.pcap TRUTH.json MULTIPLIER REPORT.json
set -euo pipefail
listen=$1 capture=$2 truth=$3 mult=${4:-1} report=${5:-/tmp/irbl-livox-netns-$$.json}
if [[ $(id -u) -ne 0 ]]; then echo "netns test: needs root (ip netns, veth); skipped"; exit 77; fi
for tool in ip tcpreplay; do
  command -v "$tool" >/dev/null || { echo "netns test: $tool missing (toolchain/install-deps.sh installs it)"; exit 1; }
done
ns=irbl-lvx-$$ a=lvxa$$ b=lvxb$$ ready=$(mktemp -u /tmp/irbl-lvx-ready.XXXXXX) pid=""
cleanup() {
  [[ -n $pid ]] && kill "$pid" 2>/dev/null || true
  ip link del "$a" 2>/dev/null || true
  ip netns del "$ns" 2>/dev/null || true
  rm -f "$ready"
}
trap cleanup EXIT
ip netns add "$ns"
ip link add "$a" type veth peer name "$b"
ip link set "$b" netns "$ns"
ip link set "$a" address 02:00:00:00:00:0c up
ip netns exec "$ns" ip link set lo up
ip netns exec "$ns" ip link set "$b" address 02:00:00:00:00:05
ip netns exec "$ns" ip addr add 192.168.1.5/24 dev "$b"
ip netns exec "$ns" ip link set "$b" up
ip netns exec "$ns" "$listen" --host-ip 192.168.1.5 --sensor-ip 192.168.1.12 --truth "$truth" \
  --idle 1.5 --timeout 30 --ready-file "$ready" --report "$report" >/dev/null &
pid=$!
for _ in $(seq 100); do [[ -f $ready ]] && break; sleep 0.1; done
[[ -f $ready ]] || { echo "netns test: receiver did not start"; exit 1; }
tcpreplay -q -i "$a" --multiplier="$mult" "$capture" >/dev/null
rc=0
wait "$pid" || rc=$?
pid=""
cat "$report"
if [[ $rc -eq 2 ]]; then
  echo "netns test: LOSS at ${mult}x: $(python3 -c "import json;r=json.load(open('$report'));print(r['lost_points'],'of',r['truth_points'],'points lost')" 2>/dev/null)"
fi
exit $rc

#!/usr/bin/env bash
# Discovery on a drone-like network: two network namespaces joined by a veth pair, the host
# (192.168.1.5/24) and the sensor (192.168.1.12/24), neither with a default route. The fake
# MID-360 stays silent for BOOT seconds (a MID-360 takes seconds to boot); irbl-livox-listen
# --control must find it by broadcast, configure it and get every point of the capture's ground
# truth. Needs root (ip netns); exits 77 (ctest: skipped) without it. Traffic stays in the machine.
#   netns_discovery_test.sh FAKE_BIN LISTEN_BIN CAPTURE.pcap TRUTH.json BOOT_S REPORT.json
set -euo pipefail
fake=$1 listen=$2 capture=$3 truth=$4 boot=${5:-5} report=${6:-/tmp/irbl-livox-disc-$$.json}
if [[ $(id -u) -ne 0 ]]; then echo "netns discovery test: needs root (ip netns, veth); skipped"; exit 77; fi
nh=irbl-dh-$$ ns=irbl-ds-$$ a=lvdh$$ b=lvds$$ pid=""
cleanup() {
  [[ -n $pid ]] && kill "$pid" 2>/dev/null || true
  ip netns del "$nh" 2>/dev/null || true
  ip netns del "$ns" 2>/dev/null || true
}
trap cleanup EXIT
ip netns add "$nh"
ip netns add "$ns"
ip link add "$a" netns "$nh" type veth peer name "$b" netns "$ns"
ip -n "$nh" link set lo up
ip -n "$ns" link set lo up
ip -n "$nh" addr add 192.168.1.5/24 dev "$a"
ip -n "$ns" addr add 192.168.1.12/24 dev "$b"
ip -n "$nh" link set "$a" up
ip -n "$ns" link set "$b" up
if [[ -n $(ip -n "$nh" route show default) ]]; then echo "netns discovery test: the host has a default route"; exit 1; fi
ip netns exec "$ns" timeout 90 "$fake" --ip 192.168.1.12 --pcap "$capture" --host-ip 0.0.0.0 --speed 1 \
  --boot-delay "$boot" --sn IRBLNETNS00001 >/dev/null &
pid=$!
rc=0
ip netns exec "$nh" timeout 90 "$listen" --host-ip 192.168.1.5 --sensor-ip 192.168.1.12 --control \
  --discovery-timeout $((boot + 10)) --truth "$truth" --idle 1.5 --timeout 30 --report "$report" || rc=$?
wait "$pid" || true
pid=""
cat "$report" 2>/dev/null || true
[[ $rc -eq 0 ]] || { echo "netns discovery test: irbl-livox-listen exited $rc"; exit 1; }
python3 - "$report" "$boot" <<'PY'
import json, sys
r, boot = json.load(open(sys.argv[1])), float(sys.argv[2])
ok = r["matches_truth"] and r["discovery_ms"] >= 1000 * boot - 500 and r["discovery_requests"] >= int(boot)
print(f"discovery after {r['discovery_ms']} ms and {r['discovery_requests']} requests; "
      f"{r['points']} of {r['truth_points']} points")
sys.exit(0 if ok else 1)
PY

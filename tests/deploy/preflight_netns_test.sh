#!/usr/bin/env bash
# lidar_link / lidar_discovery against a fake sensor: two network namespaces joined by a veth pair,
# "host" (lidar0 = 192.168.1.50/24, what the flight computer would have) and "sensor"
# (192.168.1.12/24, running fake_livox.py); the host namespace has no default route. Checks PASS
# with the sensor and with one that answers 2 s late (discovery repeated once a second), FAIL
# (exit 1) with it silent, with corrupted answers, with the wrong sensor_ip, and with the link down.
# Needs root and `ip netns` (exit 77 = skipped otherwise).
set -uo pipefail
flight=$1; fake=$2
[[ $(id -u) -eq 0 ]] && command -v ip >/dev/null || { echo "skip: needs root and iproute2"; exit 77; }
h=irblh$$; s=irbls$$
cleanup() { [[ -n ${pid:-} ]] && kill "$pid" 2>/dev/null; ip netns del "$h" 2>/dev/null; ip netns del "$s" 2>/dev/null; rm -f "$cfg" "$cfg.log"; }
trap cleanup EXIT
ip netns add "$h" && ip netns add "$s" || { echo "skip: ip netns add failed"; exit 77; }
ip -n "$h" link add lidar0 type veth peer name sens0 netns "$s" || { echo "skip: no veth"; exit 77; }
ip -n "$h" addr add 192.168.1.50/24 broadcast + dev lidar0; ip -n "$h" link set lidar0 up; ip -n "$h" link set lo up
ip -n "$s" addr add 192.168.1.12/24 broadcast + dev sens0; ip -n "$s" link set sens0 up
cfg=$(mktemp --suffix=.toml)
printf '[lidar]\nhost_ip = "192.168.1.50"\nsensor_ip = "192.168.1.12"\n[deploy]\nlidar_interface = "lidar0"\ndiscovery_timeout_s = 1.0\n' > "$cfg"
fails=0
expect() {  # expect RC PATTERN... : run the two LiDAR rows, check the exit code and the rows
  local rc=$1; shift
  out=$(ip netns exec "$h" "$flight" --preflight --config "$cfg" --only lidar_link,lidar_discovery 2>&1); got=$?
  echo "$out"
  [[ $got -eq $rc ]] || { echo "FAIL: exit $got, want $rc"; fails=$((fails + 1)); }
  for pat in "$@"; do grep -Eq "$pat" <<<"$out" || { echo "FAIL: no line matching '$pat'"; fails=$((fails + 1)); }; done
}
start_sensor() {  # returns once the fake sensor has bound its port (python starts slowly under load)
  : > "$cfg.log"; ip netns exec "$s" python3 -u "$fake" 192.168.1.12 "$@" >> "$cfg.log" 2>&1 & pid=$!
  for _ in $(seq 100); do grep -q listening "$cfg.log" && return 0; sleep 0.1; done; echo "fake sensor did not start"; cat "$cfg.log"; exit 1
}
stop_sensor() { kill "$pid"; wait "$pid" 2>/dev/null; pid=; }

echo "--- sensor answering"; start_sensor
expect 0 '^lidar_link +PASS .*lidar0 up' '^lidar_discovery +PASS .*192\.168\.1\.12 answered'
stop_sensor
echo "--- sensor booting 2 s late, discovery_timeout_s = 4"; sed -i 's/discovery_timeout_s = .*/discovery_timeout_s = 4.0/' "$cfg"
start_sensor --boot-delay 2
expect 0 '^lidar_discovery +PASS .*192\.168\.1\.12 answered discovery in [0-9]+ ms \((2|3) requests'
sed -i 's/discovery_timeout_s = .*/discovery_timeout_s = 1.0/' "$cfg"; stop_sensor; start_sensor
echo "--- wrong lidar.sensor_ip"; sed -i 's/sensor_ip = .*/sensor_ip = "192.168.1.99"/' "$cfg"
expect 1 '^lidar_discovery +FAIL .*answers came from 192\.168\.1\.12'
sed -i 's/sensor_ip = .*/sensor_ip = "192.168.1.12"/' "$cfg"; stop_sensor
echo "--- sensor silent"; expect 1 '^lidar_link +PASS' '^lidar_discovery +FAIL .*no discovery answer within 1\.0 s'
echo "--- corrupted answers"; start_sensor --corrupt
expect 1 '^lidar_discovery +FAIL .*no discovery answer'; stop_sensor
echo "--- host_ip elsewhere"; sed -i 's/host_ip = .*/host_ip = "192.168.1.51"/' "$cfg"
expect 1 '^lidar_link +FAIL .*nothing holds lidar.host_ip 192\.168\.1\.51' '^lidar_discovery +FAIL .*not probed'
sed -i 's/host_ip = .*/host_ip = "192.168.1.50"/' "$cfg"
echo "--- link down"; ip -n "$h" link set lidar0 down
expect 1 '^lidar_link +FAIL .*lidar0 is down'
[[ $fails -eq 0 ]] && echo "preflight netns: all cases passed" || { echo "preflight netns: $fails failures"; exit 1; }

#!/usr/bin/env bash
# irbl-odom-forward under roscore: a bag recorded by irbl-sim --bag played with `rosbag play`, the
# forwarder on its odometry topic with a tilted, offset LiDAR mount and a world transform, and
# tests/ros/odom_forward_check.py receiving every datagram and comparing it with its own
# computation from the bag (signed run: the tag checked with Python's hmac). Exit 77 (ctest SKIP)
# only when ROS is absent.
#   odom_forward_test.sh IRBL_SIM IRBL_ODOM_FORWARD WORK_DIR
set -uo pipefail
sim=$1 fwd=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
export PATH=/usr/bin:$PATH   # Debian's python3 for roscore / rosbag (a pyenv python3 lacks rospkg)
for tool in roscore rosbag; do
  if ! command -v $tool >/dev/null; then
    echo "########## SKIPPED: '$tool' not found: install ROS 1 with toolchain/install-deps.sh --ros ##########"
    exit 77
  fi
done
rm -rf "$work" && mkdir -p "$work"
port=$((20000 + RANDOM % 20000))
udp=$((40000 + RANDOM % 10000))
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOME=$work/ros_home ROS_LOG_DIR=$work/ros_log
export ASAN_OPTIONS=detect_leaks=0  # the ROS libraries' own allocations at exit
pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done; sleep 1; for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT

"$sim" run --scenario forest --robots 1 --seed 5 --max-time 6 --quiet --no-plot --out "$work/run" --bag "$work/run.bag" || exit 1
roscore -p $port >"$work/roscore.log" 2>&1 & pids+=($!)
for i in $(seq 1 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
rostopic list >/dev/null 2>&1 || { echo "roscore did not come up"; cat "$work/roscore.log"; exit 1; }

ext="0.05,-0.02,0.08,2,-20,5" world="1.5,-2,0.3,0,0,30"
head -c 32 /dev/urandom >"$work/odom.key" && chmod 600 "$work/odom.key"
rc=0
for mode in unsigned signed; do
  keyarg=() && [[ $mode == signed ]] && keyarg=(--key "$work/odom.key")
  /usr/bin/python3 "$here/odom_forward_check.py" "$work/run.bag" /irbl/robot0/odom $udp "$ext" "$world" "${keyarg[@]}" \
    >"$work/check_$mode.log" 2>&1 & cpid=$!
  "$fwd" --to 127.0.0.1:$udp --from 127.0.0.1 --odom-topic /irbl/robot0/odom --extrinsic "$ext" --world "$world" \
    "${keyarg[@]}" --exit-after-idle 5 >"$work/forward_$mode.log" 2>&1 & fpid=$!
  sleep 2   # the subscription connected before the bag starts
  rosbag play -q "$work/run.bag" >"$work/play_$mode.log" 2>&1
  wait $fpid || rc=1
  wait $cpid || rc=1
  echo "--- $mode"; cat "$work/forward_$mode.log" "$work/check_$mode.log"
  udp=$((udp + 1))
done
exit $rc

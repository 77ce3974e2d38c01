#!/usr/bin/env bash
# Live bridge test: roscore (Debian ROS 1) on a private port, a bag recorded by irbl-sim --bag
# played with `rosbag play`, irbl-ros-bridge on its odometry + cloud topics, and a subscriber
# (irbl_marker_listener) that must receive complete Fig. 6 marker arrays and the module state.
# Everything started here is stopped here (by PID). Exit 77 (ctest SKIP) only when ROS is absent.
#   live_bridge_test.sh IRBL_SIM IRBL_ROS_BRIDGE MARKER_LISTENER WORK_DIR
set -uo pipefail
sim=$1 bridge=$2 listener=$3 work=$4
export PATH=/usr/bin:$PATH   # Debian's python3 for roscore / rosbag (a pyenv python3 lacks rospkg)
for tool in roscore rosbag; do
  if ! command -v $tool >/dev/null; then
    echo "########## SKIPPED: '$tool' not found: install ROS 1 with toolchain/install-deps.sh --ros ##########"
    exit 77
  fi
done
rm -rf "$work" && mkdir -p "$work"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOME=$work/ros_home ROS_LOG_DIR=$work/ros_log
# The ROS libraries' own allocations at exit are not ours to fix; leak checks stay on for our tests.
export ASAN_OPTIONS=detect_leaks=0
pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done; sleep 1; for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT

"$sim" run --scenario forest --robots 2 --seed 3 --max-time 6 --quiet --no-plot --out "$work/run" --bag "$work/run.bag" || exit 1
goal=$(/usr/bin/python3 -c "import json;g=json.load(open('$work/run/world.json'))['robots'][0]['goal'];print(','.join(map(str,g)))")

roscore -p $port >"$work/roscore.log" 2>&1 & pids+=($!)
for i in $(seq 1 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
rostopic list >/dev/null 2>&1 || { echo "roscore did not come up"; cat "$work/roscore.log"; exit 1; }

"$bridge" --goal "$goal" --cloud-topic /irbl/robot0/cloud --odom-topic /irbl/robot0/odom --prefix /irbl_bridge \
  --exit-after-idle 20 >"$work/bridge.log" 2>&1 & pids+=($!)
"$listener" /irbl_bridge/robot0/markers /irbl_bridge/robot0/state 10 90 >"$work/listener.log" 2>&1 & lpid=$!
sleep 2   # subscriptions connected before the bag starts
rosbag play -q "$work/run.bag" >"$work/play.log" 2>&1 & pids+=($!)
wait $lpid; rc=$?
cat "$work/listener.log"; echo "--- bridge:"; cat "$work/bridge.log"
exit $rc

#!/usr/bin/env bash
# make demo-ros: a simulated run recorded as a rosbag (irbl-sim --bag), replayed with `rosbag play`
# into RViz (app/ros/irbl.rviz: Fig. 6 markers, z-coloured obstacles) under Xvfb; the screen is
# grabbed to build/demo-ros/rviz.png. Also runs irbl-ros-bridge on the replay (its markers are in
# the same view). Everything started here is stopped here, by PID.
#   scripts/demo-ros.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
bin=${1:-build/release}/bin
out=build/demo-ros
export PATH=/usr/bin:$PATH   # Debian's python3 for roscore / rosbag
for tool in roscore rosbag rviz Xvfb import; do
  command -v $tool >/dev/null || { echo "demo-ros: '$tool' missing: run toolchain/install-deps.sh --ros" >&2; exit 1; }
done
[[ -x $bin/irbl-ros-bridge ]] || { echo "demo-ros: $bin/irbl-ros-bridge not built (ROS 1 not found at configure?)" >&2; exit 1; }
mkdir -p $out
robots=${DEMO_ROBOTS:-3} secs=${DEMO_SECONDS:-40}
echo "demo-ros: simulating (forest, $robots robots, $secs s) into $out/run.bag"
$bin/irbl-sim run --scenario forest --robots $robots --seed 1 --max-time $secs --quiet --no-plot --out $out/run --bag $out/run.bag

port=$((20000 + RANDOM % 20000)) disp=$((90 + RANDOM % 100))
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOME=$PWD/$out/ros_home DISPLAY=:$disp
export ASAN_OPTIONS=detect_leaks=0 LIBGL_ALWAYS_SOFTWARE=1
pids=()
# Newest first: RViz and the bridge go before the X server and roscore they are connected to.
cleanup() { for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -INT "${pids[i]}" 2>/dev/null || true; done; sleep 1
            for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
Xvfb :$disp -screen 0 1400x900x24 -nolisten tcp >$out/xvfb.log 2>&1 & pids+=($!)
roscore -p $port >$out/roscore.log 2>&1 & pids+=($!)
for i in $(seq 1 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
# Bag time drives RViz (markers, TF and cloud decay are stamped in simulated time).
rosparam set use_sim_time true
rviz -d app/ros/irbl.rviz >$out/rviz.log 2>&1 & pids+=($!)
goal=$(/usr/bin/python3 -c "import json;g=json.load(open('$out/run/world.json'))['robots'][0]['goal'];print(','.join(map(str,g)))")
$bin/irbl-ros-bridge --goal "$goal" --cloud-topic /irbl/robot0/cloud --odom-topic /irbl/robot0/odom \
  --exit-after-idle 30 >$out/bridge.log 2>&1 & pids+=($!)
sleep 8   # RViz up and subscribed
echo "demo-ros: replaying the bag into RViz (rosbag play, 4x)"
rosbag play -q --clock -r 4 $out/run.bag >$out/play.log 2>&1
sleep 3
import -window root $out/rviz.png
echo "demo-ros: screenshot $out/rviz.png (bag $out/run.bag; open it yourself: rosparam set use_sim_time true;" \
     "rviz -d app/ros/irbl.rviz & rosbag play --clock $out/run.bag)"

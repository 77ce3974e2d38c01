#!/usr/bin/env bash
# irbl-flight --hal replay --rosbag: a bag recorded by irbl-sim --bag is flown under the RT
# executive; the timing report must account for every cloud and odometry message in the bag
# (counted independently with Debian's `rosbag info`), with no replay error, no allocation after
# init, and cell/map steps run. A missing topic must fail at init, naming the topic.
#   flight_rosbag_test.sh IRBL_SIM IRBL_FLIGHT WORK_DIR
set -euo pipefail
sim=$1 flight=$2 work=$3
export PATH=/usr/bin:$PATH
rm -rf "$work" && mkdir -p "$work"
"$sim" run --scenario forest --robots 2 --seed 5 --max-time 4 --quiet --no-plot --out "$work/run" --bag "$work/run.bag"
goal=$(python3 -c "import json;g=json.load(open('$work/run/world.json'))['robots'][0]['goal'];print(','.join(map(str,g)))")
"$flight" --hal replay --rosbag "$work/run.bag" --cloud-topic /irbl/robot0/cloud --odom-topic /irbl/robot0/odom \
  --goal="$goal" --duration 30 --timing-report "$work/report.json" 2>"$work/flight.log"
rosbag info --yaml "$work/run.bag" >"$work/info.yaml"
python3 - "$work" <<'PY'
import json, sys, yaml
w = sys.argv[1]
rep = json.load(open(w + "/report.json"))
info = yaml.safe_load(open(w + "/info.yaml"))
count = {t["topic"]: t["messages"] for t in info["topics"]}
rb = rep["rosbag"]
print("report:", rb, "final mode", rep["final_mode"], "allocations", rep["allocations_after_init"])
assert rb["error"] == "", rb["error"]
assert rb["clouds"] == count["/irbl/robot0/cloud"], (rb["clouds"], count)
assert rb["odometry"] == count["/irbl/robot0/odom"], (rb["odometry"], count)
assert rb["frames_dropped"] == 0
assert rep["allocations_after_init"] == 0
runs = {t["name"]: t["runs"] for t in rep["tasks"]}
assert runs["cell"] > 20 and runs["map"] > 10, runs
PY
if "$flight" --hal replay --rosbag "$work/run.bag" --cloud-topic /nope --odom-topic /irbl/robot0/odom --goal=0,0,2 \
     --duration 2 2>"$work/bad.log"; then
  echo "a missing topic was accepted"; exit 1
fi
grep -q "topic '/nope' not in" "$work/bad.log" || { cat "$work/bad.log"; exit 1; }
echo "flight rosbag replay: ok"

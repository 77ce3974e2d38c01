#!/usr/bin/env bash
# Timed simulator runs for docs/performance.md: scripts/sim-timing.sh BUILD_DIR OUT_DIR
set -euo pipefail
sim=$1/bin/irbl-sim out=$2
mkdir -p "$out"
run() { local name=$1; shift; echo "sim-timing: $name"; "$sim" run --quiet --no-plot --threads 2 --seed 1 --out "$out/$name" "$@"; }
run crossing_n10_full --scenario crossing --robots 10 --fov full --delta 0.2
run crossing_n10_half --scenario crossing --robots 10 --fov half --delta 0.2
run swarm_n50_full --scenario swarm --robots 50 --fov full --delta 0.3

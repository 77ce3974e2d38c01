#!/usr/bin/env bash
# make demo. Until the simulator lands this is a stand-in: it runs the core self-check and says so.
set -euo pipefail
bin=build/release/bin
if [[ -x $bin/irbl-sim ]]; then
  exec $bin/irbl-sim demo --out build/demo
fi
echo "demo: the multi-UAV simulator is not built yet; running the core self-check instead"
$bin/irbl-selfcheck --version
$bin/irbl-selfcheck

#!/usr/bin/env bash
# make demo: the default multi-UAV run (forest, N = 5, half FoV, delta 0.2 m) into build/demo/,
# its summary table on stdout and where top.png is. `make demo` builds irbl-sim first.
set -euo pipefail
bin=build/release/bin
if [[ ! -x $bin/irbl-sim ]]; then
  echo "demo: $bin/irbl-sim is not built (run make demo, which builds it)" >&2
  exit 1
fi
exec $bin/irbl-sim demo --out build/demo

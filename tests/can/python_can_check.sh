#!/bin/sh
# A log written by our candump writer is read by python3-can (Debian python3-can,
# can.CanutilsLogReader), an independent reader of the can-utils format; both views must agree.
# Usage: python_can_check.sh IRBL_CANDUMP_TOOL WORKDIR     (exit 77 = skipped: no python3-can)
set -eu
tool=$1; dir=$2; py=/usr/bin/python3
mkdir -p "$dir"
if ! "$py" -c "import can" 2>/dev/null; then
  echo "SKIPPED: python3-can is not installed (toolchain/install-deps.sh installs it)"; exit 77
fi
"$tool" gen --out "$dir/ours.log" --transfers 60
"$tool" dump "$dir/ours.log" > "$dir/ours.txt"
"$py" - "$dir/ours.log" > "$dir/pycan.txt" <<'PY'
import sys, can
for m in can.CanutilsLogReader(sys.argv[1]):
    data = '' if m.is_remote_frame else ''.join(' %02X' % b for b in m.data)
    print('%08X %d%d%d %u%s' % (m.arbitration_id, m.is_extended_id, m.is_remote_frame, m.is_error_frame, m.dlc, data))
PY
diff "$dir/ours.txt" "$dir/pycan.txt"
echo "python3-can reads our log identically: $(wc -l < "$dir/ours.txt") frames"

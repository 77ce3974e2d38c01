#!/usr/bin/env bash
# make test-vm: the SocketCAN tests on a real Linux kernel with vcan, in the qemu VM rig
# (hil/vm/, hil/README.md), using the release build's binaries. Skips with a loud message only
# where qemu cannot be installed.
set -euo pipefail
build=${1:-build/release}
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
if ! command -v qemu-system-x86_64 >/dev/null 2>&1; then
  echo "################################################################################"
  echo "## test-vm SKIPPED: qemu-system-x86_64 is not installed and could not be (see"
  echo "## toolchain/install-deps.sh). The SocketCAN tests did NOT run."
  echo "################################################################################"
  exit 0
fi
for b in test_socketcan_transport irbl-esc-sim irbl-can-loadtest irbl-candump-tool; do
  [[ -x "$build/bin/$b" ]] || { echo "test-vm: $build/bin/$b missing (build the release preset)" >&2; exit 1; }
done
IRBL_VM_NO_DEPS=1 hil/vm/fetch-kernel.sh --arch x86_64
mkdir -p "$build/vm-results"
t0=$SECONDS
hil/vm/vm-run.sh --arch x86_64 --script hil/vm/socketcan-tests.sh --out "$build/vm-results" --timeout 240 -- "$build"
echo "test-vm: passed in $((SECONDS - t0)) s (reports: $build/vm-results/loadtest_*.json)"

#!/usr/bin/env bash
# Installs the Debian bookworm packages this project needs, and only the missing ones.
# Idempotent: a second run installs nothing. Works as root or through sudo.
# Usage: toolchain/install-deps.sh [--demo] [--ros] [--check]
#   --demo   only what the release build of irbl-sim and its plot need (make demo): no clang, fuzz,
#            cross, qemu, VM, packaging or ROS packages
#   --ros    adds the optional ROS 1 bridge packages
#   --check  installs nothing: names the missing packages and exits 1 when there are any
set -euo pipefail
ros=0 check=0 demo=0
for arg in "$@"; do
  case $arg in
    --demo) demo=1 ;;
    --ros) ros=1 ;;
    --check) check=1 ;;
    *) echo "install-deps: unknown option $arg (usage: install-deps.sh [--demo] [--ros] [--check])" >&2; exit 2 ;;
  esac
done

# What configuring the release preset needs (its tests and benchmarks are configured too) and the
# demo's plot: the whole of make demo.
packages=(
  # compilers and build
  build-essential g++ cmake ninja-build ccache make file git pkg-config
  # core and reference solver
  libeigen3-dev libnlopt-cxx-dev libnlopt-dev
  # signed odometry messages: HMAC-SHA256
  libsodium-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
  # app side: command line, config, reports, captures, plots
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libpcap-dev python3 python3-matplotlib libsystemd-dev
)
[[ $demo == 1 ]] || packages+=(
  # the clang preset, lint and format
  clang clang-tidy clang-format
  # peers measured side by side in benchmarks
  liboctomap-dev
  # fuzzing (scripts/fuzz.sh): libFuzzer and the sanitizer runtimes, llvm-profdata-14 / llvm-cov-14
  libclang-rt-14-dev llvm-14
  # Debian package checks (scripts/check-packages.sh)
  lintian
  # Livox MID-360 live test: replay captures into a veth inside a network namespace
  tcpreplay iproute2
  # cross builds for the ARM boards and running their tests in user-mode emulation
  g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user-static
  # --- CAN ESC / VM rig: qemu system emulators, busybox initramfs, modprobe/depmod, can-utils
  qemu-system-x86 qemu-system-arm busybox-static cpio kmod can-utils python3-can
  # --- end CAN ESC / VM rig
)
if [[ $ros == 1 ]]; then
  # ---- ROS 1 bridge and rosbag replay: libraries, roscore/rosbag, RViz + Xvfb screenshot
  packages+=(ros-base-dev librosbag-dev libsensor-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
             libtf2-msgs-dev rviz xvfb imagemagick)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
if [[ $check == 1 ]]; then
  echo "install-deps: missing Debian packages: ${missing[*]} (install with: toolchain/install-deps.sh$([[ $ros == 1 ]] && echo ' --ros'))" >&2
  exit 1
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1
  fi
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"

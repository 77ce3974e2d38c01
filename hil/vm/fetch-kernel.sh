#!/usr/bin/env bash
# Fetches (once) the Debian bookworm kernels the VM rig boots, without installing them:
# `apt-get download` + `dpkg-deb -x` of linux-image-6.1.0-<abi>-{amd64,arm64} and, for the arm64
# guest, busybox-static:arm64, each with a private apt state so the host's dpkg is never touched
# (recipe: /work/shared/specs/socketcan-vm-rig.md sec. 2 and sec. 6 "aarch64"). Installing the kernel
# through apt would spend ~2.7 min in update-initramfs for an initrd we never use (sec. 7).
#
# Usage: hil/vm/fetch-kernel.sh [--arch x86_64|aarch64|all] [--print-dir]
# Cache:  $IRBL_VM_CACHE, else /var/cache/irbl-vm when writable, else <repo>/build/vm.
#         <cache>/<arch>/{kver, vmlinuz, root/ (extracted .deb, depmod'ed), busybox}
# Host packages (qemu-system-x86 qemu-system-arm busybox-static cpio kmod can-utils) come from
# toolchain/install-deps.sh, which this script runs first unless IRBL_VM_NO_DEPS=1.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
arch=all
print_dir=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --arch) arch=$2; shift 2 ;;
    --print-dir) print_dir=1; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "fetch-kernel: unknown argument $1" >&2; exit 2 ;;
  esac
done

vm_cache_dir() {
  if [[ -n "${IRBL_VM_CACHE:-}" ]]; then echo "$IRBL_VM_CACHE"; return; fi
  if mkdir -p /var/cache/irbl-vm 2>/dev/null && [[ -w /var/cache/irbl-vm ]]; then
    echo /var/cache/irbl-vm
  else
    echo "$repo/build/vm"
  fi
}
cache=$(vm_cache_dir)
if [[ $print_dir -eq 1 ]]; then echo "$cache"; exit 0; fi
mkdir -p "$cache"

if [[ "${IRBL_VM_NO_DEPS:-0}" != 1 ]]; then
  "$repo/toolchain/install-deps.sh" >&2
fi

# fetch_one <guest arch> <debian arch>
fetch_one() {
  local garch=$1 darch=$2 dir="$cache/$1"
  if [[ -s "$dir/kver" && -s "$dir/vmlinuz" && -x "$dir/busybox" && -s "$dir/root/lib/modules/$(cat "$dir/kver")/modules.dep" ]]; then
    echo "fetch-kernel: $garch cached: $(cat "$dir/kver") in $dir" >&2
    return 0
  fi
  local t0=$SECONDS apt="$cache/apt-$darch"
  mkdir -p "$apt/lists/partial" "$apt/cache/archives/partial" "$dir"
  # Private apt state (sec. 6 aarch64): this architecture's lists only, no host dpkg status.
  local O=(-o "APT::Architecture=$darch" -o "APT::Architectures::=$darch"
           -o "Dir::State::Lists=$apt/lists" -o "Dir::Cache=$apt/cache" -o "Dir::State::status=/dev/null" -o APT::Sandbox::User=root)
  apt-get "${O[@]}" -qq update
  # The image package is ABI-versioned (6.1.0-NN): resolve it through the metapackage (sec. 2).
  local pkg
  pkg=$(apt-cache "${O[@]}" depends "linux-image-$darch" | grep -o 'linux-image-6[^ ]*' | head -n1)
  [[ -n "$pkg" ]] || { echo "fetch-kernel: cannot resolve linux-image-$darch" >&2; return 1; }
  local kver=${pkg#linux-image-}
  local tmp="$dir/dl"
  rm -rf "$tmp" "$dir/root"; mkdir -p "$tmp" "$dir/root"
  local want=("$pkg")
  [[ "$darch" != amd64 ]] && want+=(busybox-static)
  (cd "$tmp" && apt-get "${O[@]}" -qq download "${want[@]}")
  dpkg-deb -x "$tmp/${pkg}"_*.deb "$dir/root"
  # The .deb carries no modules.dep (its postinst makes it): build it for modprobe -d (sec. 3).
  depmod -b "$dir/root" "$kver"
  cp "$dir/root/boot/vmlinuz-$kver" "$dir/vmlinuz"
  if [[ "$darch" == amd64 ]]; then
    cp /bin/busybox "$dir/busybox"   # host busybox-static is already x86_64
  else
    mkdir -p "$tmp/bb"; dpkg-deb -x "$tmp"/busybox-static_*.deb "$tmp/bb"
    cp "$tmp/bb/bin/busybox" "$dir/busybox"
  fi
  chmod +x "$dir/busybox"
  rm -rf "$tmp"
  echo "$kver" > "$dir/kver"
  echo "fetch-kernel: $garch: $pkg extracted into $dir in $((SECONDS - t0)) s" >&2
}

case "$arch" in
  x86_64) fetch_one x86_64 amd64 ;;
  aarch64) fetch_one aarch64 arm64 ;;
  all) fetch_one x86_64 amd64; fetch_one aarch64 arm64 ;;
  *) echo "fetch-kernel: --arch must be x86_64, aarch64 or all" >&2; exit 2 ;;
esac

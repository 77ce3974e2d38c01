#!/usr/bin/env bash
# Boots Debian's own kernel under qemu TCG (no KVM needed), with CAN (can-dev vcan can can-raw)
# and 9p/virtio modules loaded, and runs one shell script in the guest. Exits with the guest
# script's exit code. Recipe and measurements: /work/shared/specs/socketcan-vm-rig.md (variant B,
# sec. 5; machine choice sec. 7).
#
# Usage: hil/vm/vm-run.sh --arch x86_64|aarch64 --script FILE [--timeout S] [--mem MB] [--smp N]
#                         [-- ARGS...]
#   x86_64:  the host root is mounted read-only over 9p and the script runs chrooted into it
#            (`sh FILE ARGS`), so the host's dynamically linked binaries run unchanged.
#   aarch64: the guest stays in its busybox (arm64) initramfs; the host root is at /host and FILE
#            runs as `sh /host/FILE ARGS`. Run aarch64 target binaries with the wrapper
#            `a64run BIN ARGS` (= /host/usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1
#            --library-path /host/usr/aarch64-linux-gnu/lib BIN ARGS).
#   Both: the working directory is the caller's (under /host on aarch64); /tmp is a tmpfs; a
#   read-write results share is at $VM_OUT = /tmp/vm-out in the guest: the host folder given by
#   --out DIR (kept), else a temporary one (removed when the script succeeded).
#   Environment in the guest: VM_ARCH, VM_OUT, VM_HOST_ROOT (/ or /host), VM_HOST_CWD, VM_SCRIPT_DIR
#   (FILE's folder as the guest sees it: FILE itself runs from a copy in the share, because the
#   host's /tmp is hidden by the guest's own).
# Exit code: the script's, read from the results share (qemu's own exit code carries nothing,
# sec. 5); 124 when the guest never reported (hang, panic, timeout) after one retry.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
arch="" script="" tmo=180 mem="" smp=1 keep_out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --arch) arch=$2; shift 2 ;;
    --script) script=$2; shift 2 ;;
    --timeout) tmo=$2; shift 2 ;;
    --mem) mem=$2; shift 2 ;;
    --smp) smp=$2; shift 2 ;;
    --out) keep_out=$2; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "vm-run: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ "$arch" == x86_64 || "$arch" == aarch64 ]] || { echo "vm-run: --arch x86_64|aarch64" >&2; exit 2; }
[[ -f "$script" ]] || { echo "vm-run: --script FILE: '$script' not found" >&2; exit 2; }
script=$(cd "$(dirname "$script")" && pwd)/$(basename "$script")

case "$arch" in
  x86_64) qemu=qemu-system-x86_64; console=ttyS0; mem=${mem:-1024} ;;
  aarch64) qemu=qemu-system-aarch64; console=ttyAMA0; mem=${mem:-1024} ;;
esac
command -v "$qemu" >/dev/null || { echo "vm-run: $qemu not installed (toolchain/install-deps.sh)" >&2; exit 3; }

cache=$("$here/fetch-kernel.sh" --print-dir)
kdir="$cache/$arch"
if [[ ! -s "$kdir/kver" ]]; then
  "$here/fetch-kernel.sh" --arch "$arch"
fi
kver=$(cat "$kdir/kver")
kroot="$kdir/root"

# ---- initramfs: busybox + modules in modprobe's dependency order (sec. 3 pitfall) ------------------
initrd="$kdir/initrd-vmrun.gz"
if [[ ! -s "$initrd" || "$initrd" -ot "$0" || "$initrd" -ot "$kdir/kver" ]]; then
  r=$(mktemp -d)
  mkdir -p "$r/bin" "$r/mod" "$r/proc" "$r/sys" "$r/dev" "$r/host" "$r/tmp"
  cp "$kdir/busybox" "$r/bin/busybox"
  for a in sh mount umount insmod ip poweroff cat sleep mkdir echo chroot sync ls dmesg; do
    ln -s busybox "$r/bin/$a"
  done
  # virtio_pci for x86 (-M pc) and aarch64 (-M virt has PCIe); built-in modules print "builtin".
  for m in can-dev vcan can can-raw 9p 9pnet_virtio virtio_pci; do
    modprobe -d "$kroot" -S "$kver" --show-depends "$m"
  done | awk '$1 == "insmod" && !seen[$2]++ { print $2 }' > "$r/mod/order.paths"
  : > "$r/mod/order"
  while read -r ko; do
    cp "$ko" "$r/mod/"; basename "$ko" >> "$r/mod/order"
  done < "$r/mod/order.paths"
  rm "$r/mod/order.paths"
  echo "$arch" > "$r/arch"
  cat > "$r/bin/a64run" <<'EOW'
#!/bin/sh
# Runs an aarch64 dynamically linked binary from the host tree with the cross sysroot's loader.
# A host path given as it is on the host (/work/...) is looked up under /host.
L=/host/usr/aarch64-linux-gnu/lib
b=$1; shift
case "$b" in /*) [ -e "$b" ] || b=/host$b ;; esac
exec $L/ld-linux-aarch64.so.1 --library-path $L "$b" "$@"
EOW
  chmod +x "$r/bin/a64run"
  cat > "$r/init" <<'EOI'
#!/bin/sh
export PATH=/bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
for m in $(cat /mod/order); do insmod /mod/$m || echo "vm: insmod $m failed"; done
O=trans=virtio,version=9p2000.L,msize=262144
mount -t 9p -o $O,ro,cache=loose host /host || echo "vm: mount host failed"
mount -t tmpfs tmp /tmp; mkdir -p /tmp/vm-out
mount -t 9p -o $O out /tmp/vm-out || echo "vm: mount out failed"
if [ "$(cat /arch)" = x86_64 ]; then
  for d in proc sys dev; do mount -o bind /$d /host/$d; done
  mount -t tmpfs tmp /host/tmp; mount -t tmpfs run /host/run; mkdir -p /dev/shm; mount -t tmpfs shm /host/dev/shm
  mkdir -p /host/tmp/vm-out; mount -o bind /tmp/vm-out /host/tmp/vm-out
  chroot /host /bin/sh /tmp/vm-out/run.sh
else
  sh /tmp/vm-out/run.sh
fi
echo "GUEST_RC=$?"
sync
poweroff -f
EOI
  chmod +x "$r/init"
  (cd "$r" && find . | cpio -o -H newc --quiet | gzip -1) > "$initrd.tmp"
  mv "$initrd.tmp" "$initrd"
  rm -rf "$r"
fi

# ---- results share and the guest-side wrapper ----------------------------------------------------
out=${keep_out:-$(mktemp -d "${TMPDIR:-/tmp}/irbl-vm-out.XXXXXX")}
mkdir -p "$out"
# The guest's /tmp is its own tmpfs (the host root is read-only), so the script itself is copied
# into the share; VM_SCRIPT_DIR names its original folder (as the guest sees it).
cp "$script" "$out/script.sh"
if [[ "$arch" == x86_64 ]]; then hroot=/; gcwd=$PWD; else hroot=/host; gcwd=/host$PWD; fi
gsdir=${hroot%/}$(dirname "$script")
gscript=/tmp/vm-out/script.sh
{
  printf 'export VM_ARCH=%s VM_OUT=/tmp/vm-out VM_HOST_ROOT=%s VM_HOST_CWD=%q VM_SCRIPT_DIR=%q\n' \
    "$arch" "$hroot" "$PWD" "$gsdir"
  echo "export HOME=/tmp PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
  printf 'cd %q || exit 125\n' "$gcwd"
  printf 'sh %q' "$gscript"; for a in "$@"; do printf ' %q' "$a"; done; echo
  echo 'rc=$?; echo $rc > /tmp/vm-out/rc; sync; exit $rc'
} > "$out/run.sh"

qargs=(-accel tcg -m "$mem" -smp "$smp" -nodefaults -display none -monitor none -net none -no-reboot
       -chardev stdio,id=con,signal=off -serial chardev:con
       -kernel "$kdir/vmlinuz" -initrd "$initrd"
       -append "console=$console quiet loglevel=0 panic=-1"
       -fsdev local,id=h,path=/,security_model=none,readonly=on,multidevs=remap
       -device virtio-9p-pci,fsdev=h,mount_tag=host
       -fsdev "local,id=o,path=$out,security_model=none"
       -device virtio-9p-pci,fsdev=o,mount_tag=out)
if [[ "$arch" == x86_64 ]]; then
  # qboot: fastest firmware measured; microvm hung under TCG (sec. 6, 7).
  qargs=(-M pc -bios /usr/share/qemu/qboot.rom -cpu max "${qargs[@]}")
else
  qargs=(-M virt -cpu max,pauth-impdef=on "${qargs[@]}")
fi

rc=124
for attempt in 1 2; do
  rm -f "$out/rc"
  t0=$(date +%s.%N)
  # Serial output: drop CRs and terminal escape codes (sec. 7), stream it as it comes.
  timeout --kill-after=10 "$tmo" "$qemu" "${qargs[@]}" </dev/null 2>&1 \
    | sed -u -e 's/\r$//' -e 's/\x1b\[[0-9;?]*[a-zA-Z]//g' || true
  t1=$(date +%s.%N)
  wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  if [[ -s "$out/rc" ]]; then
    rc=$(cat "$out/rc")
    echo "vm-run: $arch guest script exit code $rc, ${wall} s wall (boot + script)" >&2
    break
  fi
  echo "vm-run: $arch guest did not report (attempt $attempt, ${wall} s, timeout ${tmo} s)" >&2
done
# Without --out the share is temporary: kept only when the guest failed, for a look.
if [[ -z "$keep_out" && "$rc" == 0 ]]; then rm -rf "$out"; fi
exit "$rc"

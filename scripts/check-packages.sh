#!/usr/bin/env bash
# Checks the .debs of `make package`. For each package in DIR (default build/packages):
#  - control fields (dpkg-deb --info): name, architecture = file name, Depends;
#  - contents (dpkg-deb --contents): binaries, conffile /etc/irbl/flight.toml, systemd unit, docs;
#  - every ELF in the unpacked tree is for the package's architecture (file(1) as the oracle);
#  - every NEEDED library maps to a declared Depends package, and the newest GLIBC_ symbol version
#    the ELFs use is <= the declared libc6 minimum (readelf as the oracle); on amd64 the declared
#    Depends are also compared with what dpkg-shlibdeps computes for the same files;
#  - every binary answers --version with revision, build type, target, compiler and capacities
#    (cross binaries run under qemu user mode);
#  - the unit passes `systemd-analyze verify` (when available), and its CPUAffinity / interfaces
#    match the packaged default config;
#  - the packaged config passes the config loader (irbl-flight --preflight's "config" row);
#  - lintian, when installed, reports no errors.
set -euo pipefail
dir=${1:-build/packages}
shopt -s nullglob
debs=("$dir"/irbl-flight_*.deb)
[[ ${#debs[@]} -gt 0 ]] || { echo "check-packages: no irbl-flight_*.deb in $dir (run make package)" >&2; exit 1; }
fail() { echo "check-packages: FAIL: $*" >&2; exit 1; }
want_archs=${WANT_ARCHS:-"amd64 arm64 armhf"}
for a in $want_archs; do [[ -f "$dir/irbl-flight_"*"_$a.deb" ]] 2>/dev/null || ls "$dir"/irbl-flight_*_"$a".deb >/dev/null 2>&1 || fail "no $a package in $dir"; done

vercmp_le() { dpkg --compare-versions "$1" le "$2"; }

for deb in "${debs[@]}"; do
  base=$(basename "$deb" .deb); arch=${base##*_}
  case $arch in
    amd64) elf="x86-64"; run=() ;;
    arm64) elf="ARM aarch64"; run=(qemu-aarch64-static -L /usr/aarch64-linux-gnu) ;;
    armhf) elf="ARM, EABI5"; run=(qemu-arm-static -L /usr/arm-linux-gnueabihf) ;;
    *) fail "$deb: unknown architecture $arch" ;;
  esac
  info=$(dpkg-deb --info "$deb")
  field() { dpkg-deb --field "$deb" "$1"; }
  [[ $(field Package) == irbl-flight ]] || fail "$deb: Package is not irbl-flight"
  [[ $(field Architecture) == "$arch" ]] || fail "$deb: Architecture $(field Architecture) != $arch"
  depends=$(field Depends)
  [[ -n $depends ]] || fail "$deb: no Depends"
  grep -Eq ' conffiles *$' <<<"$info" || fail "$deb: no conffiles control file"
  [[ $(dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles) == /etc/irbl/flight.toml ]] || fail "$deb: conffiles"
  contents=$(dpkg-deb --contents "$deb")
  for f in ./usr/bin/irbl-flight ./usr/bin/irbl-selfcheck ./usr/bin/irbl-logconv ./etc/irbl/flight.toml \
           ./lib/systemd/system/irbl-flight.service ./usr/share/doc/irbl-flight/copyright; do
    grep -q " $f\$" <<<"$contents" || fail "$deb: missing $f"
  done
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  dpkg-deb -x "$deb" "$tmp/root"

  # ---- ELF architecture, NEEDED libraries, GLIBC versions ----
  libc_min=$(sed -n 's/.*libc6 (>= \([^)]*\)).*/\1/p' <<<"$depends")
  [[ -n $libc_min ]] || fail "$deb: Depends has no libc6 (>= ...)"
  n=0
  while IFS= read -r -d '' f; do
    desc=$(file -b "$f")
    [[ $desc == ELF* ]] || continue
    [[ $desc == *"$elf"* ]] || fail "$f is not a '$elf' ELF: $desc"
    n=$((n + 1))
    for lib in $(readelf -d "$f" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
      case $lib in
        libc.so.6|libm.so.6|libpthread.so.0|libdl.so.2|librt.so.1|ld-linux*) pkg=libc6 ;;
        libstdc++.so.6) pkg=libstdc++6 ;;
        libgcc_s.so.1) pkg=libgcc-s1 ;;
        libpcap.so.0.8) pkg=libpcap0.8 ;;
        libsodium.so.23) pkg=libsodium23 ;;
        *) fail "$(basename "$f") needs $lib, which no Depends entry provides" ;;
      esac
      [[ ", $depends," == *", $pkg "* || ", $depends," == *", $pkg,"* ]] || fail "$(basename "$f") needs $lib but Depends lacks $pkg"
    done
    glibc=$(readelf -V "$f" | grep -o 'GLIBC_[0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -1)
    [[ -z $glibc ]] || vercmp_le "$glibc" "$libc_min" || fail "$(basename "$f") uses GLIBC_$glibc > declared libc6 >= $libc_min"
  done < <(find "$tmp/root" -type f -print0)
  [[ $n -ge 3 ]] || fail "$deb: only $n ELF files"

  if [[ $arch == amd64 ]] && command -v dpkg-shlibdeps >/dev/null; then
    mkdir -p "$tmp/shl/debian"; : > "$tmp/shl/debian/control"
    computed=$(cd "$tmp/shl" && dpkg-shlibdeps -O "$tmp"/root/usr/bin/* 2>/dev/null | sed -n 's/^shlibs:Depends=//p')
    IFS=',' read -ra items <<<"$computed"
    for it in "${items[@]}"; do
      it=$(sed 's/^ *//;s/ *$//' <<<"$it"); name=${it%% *}
      ver=$(sed -n 's/.*(>= \(.*\))/\1/p' <<<"$it")
      decl=$(grep -o "$name ([^)]*)" <<<"$depends" | sed -n 's/.*(>= \(.*\))/\1/p')
      [[ -n $decl ]] || fail "dpkg-shlibdeps wants '$it', Depends has no $name"
      [[ -z $ver ]] || vercmp_le "$ver" "$decl" || fail "dpkg-shlibdeps wants '$it', Depends declares $name (>= $decl)"
    done
    echo "check-packages: $base: dpkg-shlibdeps says '$computed'; declared '$depends'"
  fi

  # ---- build identity of every binary ----
  for b in "$tmp"/root/usr/bin/*; do
    out=$("${run[@]}" "$b" --version) || fail "$(basename "$b") --version exited non-zero"
    for key in "revision:" "build:      Release" "target:" "compiler:" "capacities: neighbours=" "obstacle_points=" \
               "faces=" "cell_samples=" "local_map=" "global_map=" "mpc_horizon=" "scan_points="; do
      grep -qF -- "$key" <<<"$out" || fail "$(basename "$b") --version lacks '$key': $out"
    done
    rev=$(sed -n 's/^  revision: *//p' <<<"$out")
    [[ -n $rev && $rev != unknown ]] || fail "$(basename "$b") --version has no git revision"
    tgt=$(sed -n 's/^  target: *//p' <<<"$out")
    case $arch in amd64) [[ $tgt == x86_64 ]] ;; arm64) [[ $tgt == aarch64 ]] ;; armhf) [[ $tgt == armv7* ]] ;; esac \
      || fail "$(basename "$b") --version says target '$tgt' in the $arch package"
  done

  # ---- the packaged config and unit ----
  unit="$tmp/root/lib/systemd/system/irbl-flight.service"
  cfg="$tmp/root/etc/irbl/flight.toml"
  pre=$("${run[@]}" "$tmp/root/usr/bin/irbl-flight" --preflight --config "$cfg" --only config 2>&1) || true
  grep -Eq '^ *config +PASS' <<<"$pre" || fail "$base: packaged config does not pass the loader: $pre"
  aff=$(sed -n 's/^CPUAffinity=//p' "$unit")
  allowed=$(python3 -c 'import sys
s=set()
for part in sys.argv[1].replace(","," ").split():
    a,_,b=part.partition("-"); s.update(range(int(a),int(b or a)+1))
print(" ".join(map(str,sorted(s))))' "$aff")
  for c in $(sed -n 's/^cpu *= *\([0-9]*\).*/\1/p' "$cfg"); do
    grep -qw "$c" <<<"$allowed" || fail "$base: config pins CPU $c outside the unit's CPUAffinity=$aff"
  done
  for ifc in $(sed -n 's/^\(lidar_interface\|interface\) *= *"\([^"]*\)".*/\2/p' "$cfg"); do
    grep -q "^Wants=.*sys-subsystem-net-devices-$ifc.device" "$unit" || fail "$base: unit does not want interface $ifc"
    grep -q "^After=.*sys-subsystem-net-devices-$ifc.device" "$unit" || fail "$base: unit not ordered after $ifc"
  done
  for key in Type=notify LimitRTPRIO= LimitMEMLOCK=infinity WatchdogSec= Restart=no; do
    grep -q "^$key" "$unit" || fail "$base: unit lacks $key"
  done
  if command -v systemd-analyze >/dev/null; then
    # verify resolves ExecStart= on this machine: check a copy whose /usr/bin paths point into the
    # unpacked tree (everything else in the unit is verified as shipped).
    mkdir -p "$tmp/verify"
    sed "s|/usr/bin/|$tmp/root/usr/bin/|g" "$unit" > "$tmp/verify/irbl-flight.service"
    v=$(systemd-analyze verify "$tmp/verify/irbl-flight.service" 2>&1) || fail "$base: systemd-analyze verify: $v"
    if grep -q 'irbl-flight' <<<"$v"; then fail "$base: systemd-analyze verify warns: $v"; fi
    echo "check-packages: $base: systemd-analyze verify clean"
  fi
  if command -v lintian >/dev/null; then
    l=$(lintian --tag-display-limit 0 "$deb" 2>&1 || true)
    grep -q '^E:' <<<"$l" && fail "$base: lintian errors: $l"
    echo "check-packages: $base: lintian: $(grep -c '^W:' <<<"$l" || true) warnings, 0 errors"
  fi
  echo "check-packages: $base: $n ELF files '$elf', Depends '$depends', $(stat -c %s "$deb") bytes: OK"
  rm -rf "$tmp"; trap - EXIT
done

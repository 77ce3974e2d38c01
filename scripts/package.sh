#!/usr/bin/env bash
# make package: one .deb per target. For each preset (default: release aarch64 armhf):
# configure, build only the packaged binaries, run CPack; the .debs are collected in build/packages/.
set -euo pipefail
cd "$(dirname "$0")/.."
presets=("$@"); [[ ${#presets[@]} -gt 0 ]] || presets=(release aarch64 armhf)
JOBS=${JOBS:-2}
mkdir -p build/packages
for p in "${presets[@]}"; do
  cmake --preset "$p" >/dev/null
  cmake --build --preset "$p" -j "$JOBS" --target irbl_package_binaries
  rm -rf "build/$p/package"
  (cd "build/$p" && cpack -G DEB -C Release >/dev/null)
  for deb in "build/$p"/package/*.deb; do
    cp "$deb" build/packages/
    printf 'package: %s (%s bytes)\n' "build/packages/$(basename "$deb")" "$(stat -c %s "$deb")"
  done
done

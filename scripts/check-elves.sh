#!/usr/bin/env bash
# Asserts that every binary in DIR is an ELF for the expected architecture (file(1) wording).
set -euo pipefail
dir=$1; want=$2
n=0
for f in "$dir"/*; do
  [[ -f "$f" && -x "$f" ]] || continue
  desc=$(file -b "$f")
  if [[ "$desc" != *ELF* || "$desc" != *"$want"* ]]; then
    echo "check-elves: $f is not a '$want' ELF: $desc" >&2; exit 1
  fi
  n=$((n + 1))
done
[[ $n -gt 0 ]] || { echo "check-elves: no binaries in $dir" >&2; exit 1; }
echo "check-elves: $n binaries in $dir are '$want' ELF"

#!/usr/bin/env bash
# Runs every Google Benchmark program of a build, JSON into <build>/bench/.
set -euo pipefail
build=$1
out=$build/bench
mkdir -p "$out"
shopt -s nullglob
ran=0
for b in "$build"/bin/bench_*; do
  name=$(basename "$b")
  echo "bench: $name"
  "$b" --benchmark_out="$out/$name.json" --benchmark_out_format=json ${BENCH_ARGS:-}
  ran=$((ran + 1))
done
echo "bench: $ran programs, JSON in $out"

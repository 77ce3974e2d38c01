#!/usr/bin/env bash
# The libFuzzer targets of tests/fuzz (one per decoder of outside bytes), behind make fuzz-build,
# fuzz-smoke and fuzz:
#   scripts/fuzz.sh build   configure build/fuzz (clang, ASan + UBSan + libFuzzer) and build them all
#   scripts/fuzz.sh smoke   every target for FUZZ_RUNS executions (default 20000)
#   scripts/fuzz.sh run     every target for FUZZ_SECONDS (default 300) each, then the report:
#                           executions, line and branch coverage of the decoder's sources (llvm-cov
#                           on a separate instrumented build of the corpus replays, build/fuzz-coverage,
#                           over the final corpus) and crashes, printed and written to
#                           build/fuzz/fuzz-report.md
# Environment: JOBS (build parallelism, default 2), FUZZ_JOBS (targets fuzzed at once, default 2),
# FUZZ_TARGETS (space-separated subset, e.g. "livox_packet candump_log").
# Seeds are read from tests/fuzz/corpus/<target>/ (never written); new inputs go to
# build/fuzz/corpus/<target>/, crash reproducers to build/fuzz/artifacts/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-}
JOBS=${JOBS:-2}
FUZZ_JOBS=${FUZZ_JOBS:-2}
FUZZ_RUNS=${FUZZ_RUNS:-20000}
FUZZ_SECONDS=${FUZZ_SECONDS:-300}
build=build/fuzz
coverage=build/fuzz-coverage
seeds=tests/fuzz/corpus
dicts=tests/fuzz/dict
report=$build/fuzz-report.md
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

# Both builds: clang, Release like the clang preset (so the code the decoders only link, e.g. the
# core behind the flight config, shares ccache entries with build/clang), no benchmarks or NLopt.
configure() {  # <dir> <cmake options...>
  local dir=$1
  shift
  cmake -S . -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
    -DCMAKE_BUILD_TYPE=Release -DIRBL_BUILD_TESTS=OFF -DIRBL_BUILD_APPS=ON -DIRBL_BUILD_BENCH=OFF -DIRBL_WITH_REFERENCE=OFF "$@" >/dev/null
}

# Configured targets (first word of each line of the build's manifest), optionally narrowed.
targets() {  # <build dir>
  local all
  all=$(cut -d' ' -f1 "$1/fuzz-targets.txt")
  if [ -n "${FUZZ_TARGETS:-}" ]; then
    for t in $FUZZ_TARGETS; do
      grep -qx "$t" <<<"$all" || { echo "fuzz.sh: no fuzz target $t" >&2; exit 2; }
    done
    all=$FUZZ_TARGETS
  fi
  echo "$all"
}

# One libFuzzer run; its log is $build/logs/<target>.log. Extra arguments: -runs=N or -max_total_time=S.
fuzz_one() {  # <target> <libFuzzer limit>
  local t=$1 limit=$2
  local dict=()
  [ -f "$dicts/$t.dict" ] && dict=(-dict="$dicts/$t.dict")
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t" "$build/logs"
  rm -f "$build/artifacts/$t"/*
  # -timeout: an input running 10 s is a hang; -rss_limit_mb: leave memory to the other work on
  # the machine. New inputs go to the first folder, the seeds are only read.
  "$build/bin/fuzz_$t" "$limit" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$t/" "${dict[@]}" "$build/corpus/$t" "$seeds/$t" >"$build/logs/$t.log" 2>&1
}

# Runs fuzz_one for every target, FUZZ_JOBS at a time; the failed ones are listed in $build/failed.
fuzz_all() {  # <libFuzzer limit> <targets...>
  local limit=$1
  shift
  : >"$build/failed"
  local running=0
  for t in "$@"; do
    if [ "$running" -ge "$FUZZ_JOBS" ]; then
      wait -n || true
      running=$((running - 1))
    fi
    (fuzz_one "$t" "$limit" || echo "$t" >>"$build/failed") &
    running=$((running + 1))
  done
  wait
}

final_stat() { sed -n "s/^stat::$2: *//p" "$build/logs/$1.log" | tail -1; }  # <target> <libFuzzer final stat>
executions() { final_stat "$1" number_of_executed_units; }
crashes() { find "$build/artifacts/$1" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l; }

show_failures() {
  local t
  while read -r t; do
    echo "fuzz_$t failed (log $build/logs/$t.log, reproducers in $build/artifacts/$t/):" >&2
    grep -E 'ERROR|fuzz invariant|SUMMARY|runtime error|Test unit written' "$build/logs/$t.log" | head -8 >&2 || true
  done <"$build/failed"
}

# Line and branch coverage (percent) of a target's covered sources over the final corpus, from
# the llvm-cov build of its corpus replay. Files are matched by their path from the top of the tree:
# under ccache (CCACHE_BASEDIR) the binary records them relative to the build folder.
measure() {  # <target>
  local t=$1 profiles=$coverage/profiles
  local sources
  sources=$(grep "^$t " "$coverage/fuzz-targets.txt" | cut -d' ' -f2-)
  mkdir -p "$profiles"
  rm -f "$profiles/$t".*
  LLVM_PROFILE_FILE="$profiles/$t.profraw" "$coverage/bin/fuzz_${t}_replay" "$seeds/$t" "$build/corpus/$t" >/dev/null
  llvm-profdata-14 merge -sparse -o "$profiles/$t.profdata" "$profiles/$t.profraw"
  # shellcheck disable=SC2086  # the covered sources are separate arguments
  llvm-cov-14 export -summary-only -instr-profile="$profiles/$t.profdata" "$coverage/bin/fuzz_${t}_replay" |
    python3 -c 'import json, os, sys
wanted = sys.argv[1:]
files = [f for f in json.load(sys.stdin)["data"][0]["files"]
         if any(os.path.normpath(f["filename"]).endswith(os.sep + w) for w in wanted)]
assert len(files) == len(wanted), "covered sources not all in the binary: %s" % wanted
pct = lambda k: 100.0 * sum(f["summary"][k]["covered"] for f in files) / max(1, sum(f["summary"][k]["count"] for f in files))
print("%.1f %.1f" % (pct("lines"), pct("branches")))' $sources
}

case "$mode" in
  build)
    configure "$build" -DIRBL_BUILD_FUZZERS=ON
    cmake --build "$build" -j "$JOBS" --target fuzzers
    ;;
  smoke)
    list=$(targets "$build")
    # shellcheck disable=SC2086
    fuzz_all -runs="$FUZZ_RUNS" $list
    for t in $list; do printf 'fuzz_%-22s %8s executions, %s crash(es)\n' "$t" "$(executions "$t")" "$(crashes "$t")"; done
    if [ -s "$build/failed" ]; then show_failures; exit 1; fi
    echo "fuzz smoke: every target ran $FUZZ_RUNS inputs without a crash"
    ;;
  run)
    list=$(targets "$build")
    # shellcheck disable=SC2086
    fuzz_all -max_total_time="$FUZZ_SECONDS" $list
    configure "$coverage" -DIRBL_FUZZ_COVERAGE=ON
    cmake --build "$coverage" -j "$JOBS" --target fuzz_replays
    {
      echo "# Fuzzing report"
      echo
      echo "$(date -u +%Y-%m-%dT%H:%MZ), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)," \
        "$FUZZ_SECONDS s per target, $FUZZ_JOBS at a time on $(nproc) CPUs. Coverage: llvm-cov over the" \
        "final corpus (seeds + new inputs), lines and branches of the decoder's sources (tests/fuzz/CMakeLists.txt, COVERS)."
      echo
      echo "| target | executions | exec/s | corpus | line % | branch % | crashes |"
      echo "|---|---:|---:|---:|---:|---:|---:|"
      for t in $list; do
        n=$(executions "$t")
        n=${n:-0}
        read -r lines branches < <(measure "$t")
        corpus=$(find "$seeds/$t" "$build/corpus/$t" -type f | wc -l)
        echo "| fuzz_$t | $n | $(final_stat "$t" average_exec_per_sec) | $corpus | $lines | $branches | $(crashes "$t") |"
      done
    } >"$report"
    cat "$report"
    if [ -s "$build/failed" ]; then show_failures; exit 1; fi
    ;;
  *)
    echo "usage: scripts/fuzz.sh build|smoke|run" >&2
    exit 2
    ;;
esac

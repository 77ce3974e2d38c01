#!/usr/bin/env bash
# sched_fifo / mlockall rows, both ways: as given (this ctest runs as root: PASS), and in a user
# namespace (no CAP_SYS_NICE / CAP_IPC_LOCK in the initial namespace) with RLIMIT_RTPRIO and
# RLIMIT_MEMLOCK at 0, which is what a unit without LimitRTPRIO/LimitMEMLOCK gives a service
# user: FAIL and exit 1. Skipped (77) when not root or without prlimit/unshare.
set -uo pipefail
flight=$1
[[ $(id -u) -eq 0 ]] && command -v prlimit >/dev/null && command -v unshare >/dev/null || { echo "skip"; exit 77; }
fails=0
out=$("$flight" --preflight --only sched_fifo,mlockall); rc=$?; echo "$out"
[[ $rc -eq 0 ]] && grep -Eq '^sched_fifo +PASS' <<<"$out" && grep -Eq '^mlockall +PASS' <<<"$out" || { echo "FAIL: want PASS as root"; fails=1; }
unshare -U true 2>/dev/null || { echo "skip: no user namespaces"; exit 77; }
out=$(prlimit --rtprio=0 --memlock=0 unshare -U "$flight" --preflight --only sched_fifo,mlockall); rc=$?; echo "$out"
[[ $rc -eq 1 ]] || { echo "FAIL: exit $rc, want 1"; fails=1; }
grep -Eq '^sched_fifo +FAIL .*refused.*RLIMIT_RTPRIO 0' <<<"$out" || { echo "FAIL: sched_fifo row"; fails=1; }
grep -Eq '^mlockall +FAIL' <<<"$out" || { echo "FAIL: mlockall row"; fails=1; }
# Finite limits without the capability: too small (FAIL), or large but capped (WARN).
out=$(prlimit --memlock=65536 unshare -U "$flight" --preflight --only mlockall); echo "$out"
grep -Eq '^mlockall +FAIL .*RLIMIT_MEMLOCK 65536 bytes is too small' <<<"$out" || { echo "FAIL: small mlockall row"; fails=1; }
hard=$(ulimit -H -l)  # KiB; raising the hard limit needs CAP_SYS_RESOURCE, which containers may lack
if [[ $hard == unlimited || $hard -ge 131072 ]]; then
  out=$(prlimit --memlock=134217728 unshare -U "$flight" --preflight --only mlockall); echo "$out"
  grep -Eq '^mlockall +WARN .*capped at RLIMIT_MEMLOCK 134217728' <<<"$out" || { echo "FAIL: capped mlockall row"; fails=1; }
else
  echo "note: hard RLIMIT_MEMLOCK is $hard KiB here: the 128 MiB (WARN) case is not run"
fi
exit $fails

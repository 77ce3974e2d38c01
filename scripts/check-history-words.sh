#!/bin/sh
# Files say what and why; git keeps the history. Fails on work-log references in tracked text:
# "session N", "issue N" / "issue #N", "(issue: ...)", and per-session build folders.
set -eu
cd "$(dirname "$0")/.."
pattern='([Ss]ession[ -]#?[0-9]+|[Ii]ssue[ -]#?[0-9]+|\([Ii]ssue[:)]|build/tables_s[0-9]+)'
# Tracked and new (untracked, not ignored) files; this script names the pattern, so skip it.
files=$(git ls-files --cached --others --exclude-standard | grep -v '^scripts/check-history-words.sh$' || true)
[ -n "$files" ] || exit 0
hits=$(printf '%s\n' "$files" | while IFS= read -r f; do [ -f "$f" ] && printf '%s\0' "$f"; done |
       xargs -0 grep -nIE "$pattern" -- 2>/dev/null || true)
if [ -n "$hits" ]; then
  printf '%s\n' "$hits" | head -50
  echo "check-history-words: $(printf '%s\n' "$hits" | wc -l) line(s) refer to work history; say what and why instead" >&2
  exit 1
fi
echo "check-history-words: no history references"

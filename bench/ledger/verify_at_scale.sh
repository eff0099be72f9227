#!/usr/bin/env bash
# verify of a ledger with a checkpoint per entry (issue 24 §1: <= 4 s, <= 200 MB at
# 10^6 entries), at SIZE entries against a small ledger built the same way in the
# same run (the baseline, SMALL entries): builds both through ledger_bench
# (BM_VerifyCheckpointPerEntry/N/0, its in-process time printed), keeps them, then
# times `proofline verify` on each with /usr/bin/time -v (wall, CPU, peak RSS) and
# prints the large/small ratios.
#
#   bench/ledger/verify_at_scale.sh [BUILD_DIR] [SIZE] [SMALL]
#
# Defaults: build, 1000000, 10000; any 1 <= SMALL < SIZE <= 10^8 works (1, 2, 7777,
# 2000000, ...). Needs about 1 GB per 10^6 entries, twice over (the bench's file and
# the kept copy), in $TMPDIR (else /tmp); building takes about a minute per 10^6.
set -euo pipefail
build=${1:-build}
size=${2:-1000000}
small=${3:-10000}
[[ "$size" =~ ^[1-9][0-9]*$ && "$small" =~ ^[1-9][0-9]*$ ]] && ((small < size && size <= 100000000)) || {
  echo "verify_at_scale: expected sizes 1 <= SMALL < SIZE <= 10^8, found '$size' '$small'" >&2
  exit 2
}
work=$(mktemp -d "${TMPDIR:-/tmp}/proofline-verify-scale-XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir "$work/bench" "$work/keep"
PROOFLINE_BENCH_DIR="$work/bench" PROOFLINE_BENCH_VERIFY_SIZES="$small,$size" \
  PROOFLINE_BENCH_KEEP_DIR="$work/keep" \
  "$build/bin/ledger_bench" --benchmark_filter="BM_VerifyCheckpointPerEntry/($small|$size)/0/"
rm -rf "$work/bench"
echo "load: $(uptime)"
declare -A wall cpu rss
for n in "$small" "$size"; do
  ledger="$work/keep/per-job-$n.db"
  /usr/bin/time -v "$build/bin/proofline" verify --ledger "$ledger" --key "$ledger.vkey" \
    >"$work/out" 2>"$work/time.txt" || {
    cat "$work/out" "$work/time.txt" >&2
    exit 1
  }
  # verify must have checked every entry and every checkpoint: one per entry.
  grep -Eq "\b$n entries\b" "$work/out" && grep -Eq "\b$n signed checkpoints\b" "$work/out" || {
    echo "verify_at_scale: proofline verify of $n entries did not report $n entries and checkpoints:" >&2
    cat "$work/out" >&2
    exit 1
  }
  echo "proofline verify, $n entries with a checkpoint each: $(head -n 1 "$work/out")"
  grep -E 'Elapsed \(wall|Maximum resident|User time|System time' "$work/time.txt"
  wall[$n]=$(awk -F': ' '/Elapsed \(wall/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s}' "$work/time.txt")
  cpu[$n]=$(awk -F': ' '/User time|System time/ {s += $2} END {print s}' "$work/time.txt")
  rss[$n]=$(awk -F': ' '/Maximum resident/ {printf "%.0f", $2 / 1024}' "$work/time.txt")
done
awk -v n="$size" -v m="$small" -v ws="${wall[$small]}" -v wl="${wall[$size]}" \
  -v cs="${cpu[$small]}" -v cl="${cpu[$size]}" -v rs="${rss[$small]}" -v rl="${rss[$size]}" \
  'BEGIN { printf "proofline verify %d / %d entries: wall %.2f / %.2f s (%.1fx), CPU %.2f / %.2f s (%.1fx), peak RSS %d / %d MB, for %.1fx the entries\n",
    n, m, wl, ws, (ws > 0 ? wl / ws : 0), cl, cs, (cs > 0 ? cl / cs : 0), rl, rs, n / m }'

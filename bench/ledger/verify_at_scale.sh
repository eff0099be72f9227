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
# 2000000, ...). Needs about 1.8 GB per 10^6 entries, twice over while it builds (the
# bench's file and the kept copy), in $TMPDIR (else /tmp); building takes about
# 2.5 minutes per 10^6 (one signature per checkpoint). $REPS (default 2) runs
# `proofline verify` that many times on each ledger and keeps the fastest: on a
# loaded machine, or with the file not yet in the page cache, one run's wall time can
# be a few times its CPU time.
set -euo pipefail
build=${1:-build}
size=${2:-1000000}
small=${3:-10000}
reps=${REPS:-2}
[[ "$reps" =~ ^[1-9][0-9]*$ ]] || { echo "verify_at_scale: expected REPS >= 1, found '$reps'" >&2; exit 2; }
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
# "wall_s cpu_s rss_mb" of $work/time.txt (GNU time -v)
times_of() {
  awk -F': ' '/Elapsed \(wall/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; w = s}
    /User time|System time/ {c += $2} /Maximum resident/ {m = $2 / 1024}
    END {printf "%.2f %.2f %.0f\n", w, c, m}' "$work/time.txt"
}
for n in "$small" "$size"; do
  ledger="$work/keep/per-job-$n.db"
  : >"$work/runs"
  for ((i = 0; i < reps; i++)); do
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
    times_of >>"$work/runs"
  done
  echo "proofline verify, $n entries with a checkpoint each: $(head -n 1 "$work/out")"
  echo "  wall / CPU s / peak MB of each run: $(tr '\n' ';' <"$work/runs")"
  read -r wall[$n] cpu[$n] rss[$n] < <(sort -n "$work/runs" | head -n 1)
done
awk -v n="$size" -v m="$small" -v ws="${wall[$small]}" -v wl="${wall[$size]}" \
  -v cs="${cpu[$small]}" -v cl="${cpu[$size]}" -v rs="${rss[$small]}" -v rl="${rss[$size]}" \
  'BEGIN { printf "proofline verify %d / %d entries (fastest of each): wall %.2f / %.2f s (%.1fx), CPU %.2f / %.2f s (%.1fx), peak RSS %d / %d MB, for %.1fx the entries\n",
    n, m, wl, ws, (ws > 0 ? wl / ws : 0), cl, cs, (cs > 0 ? cl / cs : 0), rl, rs, n / m }'

#!/usr/bin/env bash
# verify of 10^6 entries with a checkpoint per entry (issue 24 §1: <= 4 s, <= 200 MB):
# builds the ledger through ledger_bench (BM_VerifyCheckpointPerEntry/1000000/0, the
# in-process time), keeps it, then times `proofline verify` on it with
# /usr/bin/time -v for its wall time and peak RSS.
# Usage: bench/ledger/verify_at_scale.sh [BUILD_DIR] (default: build). Needs ~1 GB in $TMPDIR.
set -euo pipefail
build=${1:-build}
work=$(mktemp -d "${TMPDIR:-/tmp}/proofline-verify-scale-XXXXXX")
trap 'rm -rf "$work"' EXIT
ledger="$work/per-job-1e6.db"
PROOFLINE_BENCH_DIR="$work" PROOFLINE_BENCH_LARGE=1 PROOFLINE_BENCH_KEEP_LEDGER="$ledger" \
  "$build/bin/ledger_bench" --benchmark_filter='BM_VerifyCheckpointPerEntry/1000000/0'
echo "load: $(uptime)"
/usr/bin/time -v "$build/bin/proofline" verify --ledger "$ledger" --key "$ledger.vkey" 2>"$work/time.txt"
grep -E 'Elapsed \(wall|Maximum resident|User time|System time' "$work/time.txt"

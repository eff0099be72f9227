#!/usr/bin/env bash
# Issue 24 §3: N trivial jobs, confined, through a real Slurm, packed P jobs per array
# task; the baseline in the same run is M jobs with one job per task (one Slurm step
# each), as every run was before --jobs-per-task. Prints the wall time of each
# `proofline run` and its time per job.
#
#   eval "$(scripts/slurm-local env)"
#   bench/slurm/packed_bench.sh [PROOFLINE] [N] [P] [M]   (defaults: build/bin/proofline, 200, 25, 20)
#
# Any N, P, M >= 1 work (P need not divide N: the last task runs the rest). Each run
# must record every one of its jobs, none ERROR, in ceil(N / P) array tasks.
set -euo pipefail
cd "$(dirname "$0")/../.."
proofline=$(realpath "${1:-build/bin/proofline}")
n=${2:-200}
per_task=${3:-25}
baseline=${4:-20}
for value in "$n" "$per_task" "$baseline"; do
  [[ "$value" =~ ^[1-9][0-9]*$ ]] || { echo "packed_bench: expected N, P, M >= 1, found '$value'" >&2; exit 2; }
done
agent=$(realpath build/bin/bench_trivial_agent)
scontrol ping >/dev/null || { echo "packed_bench: no Slurm controller (scripts/slurm-local start)" >&2; exit 2; }

dir=$(mktemp -d /tmp/proofline-packed-bench-XXXXXX)
chmod 0755 "$dir"
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/agents"
cp "$agent" "$dir/agents/trivial-agent"

# run_bench ID JOBS PER_TASK: registers a claim of JOBS trivial rebuilds, runs it, times it.
run_bench() {
  local id=$1 jobs=$2 per=$3
  python3 - "$dir/$id.json" "$id" "$jobs" <<'PY'
import json, sys
path, id, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
claim = {"id": id, "title": "Packed Slurm benchmark", "statement": "y at least doubles",
         "metrics": {"y": "series"},
         "rule": {"let": {"gain": "last(y) / first(y)"}, "confirmed": "gain >= 2", "broken": "gain < 2"},
         "rebuilds": [{"agent": "./agents/trivial-agent", "params": {"i": i}} for i in range(n)],
         "skeptics": [], "quorum": 1}
json.dump(claim, open(path, "w"))
PY
  "$proofline" register --ledger "$dir/ledger.db" "$dir/$id.json" >/dev/null 2>&1
  local start end
  start=$(date +%s%N)
  "$proofline" run --ledger "$dir/ledger.db" --executor slurm --spool "$dir/spool-$id" \
    --jobs-per-task "$per" --timeout 60 "$id" >"$dir/$id.out" 2>&1 || { tail -3 "$dir/$id.out" >&2; exit 1; }
  end=$(date +%s%N)
  grep -Eq "^ran $jobs jobs? \(0 ERROR\)" "$dir/$id.out" || { tail -3 "$dir/$id.out" >&2; exit 1; }
  # One array task per P jobs: as many Slurm output files (%A_%a.out) in its spool.
  local tasks
  tasks=$(find "$dir/spool-$id/slurm" -name '*.out' | wc -l)
  ((tasks == (jobs + per - 1) / per)) || {
    echo "packed_bench: $jobs jobs at $per per task ran in $tasks array tasks" >&2
    exit 1
  }
  printf 'packed_bench: %d jobs, %d per task (%d array tasks), confined: %.1f s wall, %.0f ms per job\n' \
    "$jobs" "$per" "$tasks" \
    "$(echo "($end - $start) / 1000000000" | bc -l)" "$(echo "($end - $start) / 1000000 / $jobs" | bc -l)"
}
run_bench packed "$n" "$per_task"
run_bench unpacked "$baseline" 1

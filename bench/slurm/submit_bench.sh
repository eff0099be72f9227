#!/usr/bin/env bash
# How `proofline run --executor slurm` submits N trivial jobs: the number of sbatch
# calls and the wall time from the start of the run to the return of its last sbatch.
#
#   eval "$(scripts/slurm-local env)"
#   bench/slurm/submit_bench.sh [PROOFLINE] [N]      (defaults: build/bin/proofline, 10000)
#
# The N jobs are the rebuilds of ceil(N / 10^4) claims (a claim file holds at most
# 1 MiB, about 1.9 * 10^4 of these rebuilds), all named in one `proofline run`.
#
# The jobs are submitted held (--sbatch-arg=--hold), so the cluster runs none of
# them and what is timed is submission alone; once all N are in the queue the run is
# stopped with SIGTERM (it leaves its batch jobs queued) and the jobs are cancelled.
# sbatch is counted by a wrapper first on PATH that logs each call and runs the real one.
# Any N >= 1 works; the run must take ceil(N / MaxArraySize) calls (the cluster's
# limit, from `scontrol show config`), else the script says so and exits 1.
set -euo pipefail
cd "$(dirname "$0")/../.."
proofline=$(realpath "${1:-build/bin/proofline}")
n=${2:-10000}
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "submit_bench: expected N >= 1, found '$n'" >&2; exit 2; }
agent=$(realpath build/bin/bench_trivial_agent)
real_sbatch=$(command -v sbatch) || { echo "submit_bench: sbatch is not on PATH" >&2; exit 2; }
scontrol ping >/dev/null || { echo "submit_bench: no Slurm controller (scripts/slurm-local start)" >&2; exit 2; }

dir=$(mktemp -d /tmp/proofline-submit-bench-XXXXXX)
trap 'rm -rf "$dir"' EXIT
chmod 0755 "$dir"
mkdir "$dir/wrap"
log=$dir/sbatch.log
cat >"$dir/wrap/sbatch" <<WRAP
#!/bin/sh
out=\$("$real_sbatch" "\$@"); rc=\$?
printf '%s %s\n' "\$(date +%s%N)" "\$out" >>"$log"
printf '%s\n' "\$out"
exit \$rc
WRAP
chmod 0755 "$dir/wrap/sbatch"
ln -s "$agent" "$dir/trivial-agent"
# Claims of at most 10^4 jobs each (a claim file is at most 1 MiB), all run at once.
python3 - "$dir" "$n" <<'PY'
import json, sys
dir, n = sys.argv[1], int(sys.argv[2])
for c, first in enumerate(range(0, n, 10000)):
    claim = {"id": "submit-bench-%d" % c, "title": "Submission benchmark",
             "statement": "y at least doubles", "metrics": {"y": "series"},
             "rule": {"let": {"gain": "last(y) / first(y)"}, "confirmed": "gain >= 2", "broken": "gain < 2"},
             "rebuilds": [{"agent": "./trivial-agent", "params": {"i": i}}
                          for i in range(first, min(n, first + 10000))],
             "skeptics": [], "quorum": 1}
    json.dump(claim, open("%s/bench-%d.json" % (dir, c), "w"))
PY
claims=()
for file in "$dir"/bench-*.json; do
  "$proofline" register --ledger "$dir/ledger.db" "$file" >/dev/null 2>&1 ||
    { echo "submit_bench: cannot register $file" >&2; exit 1; }
  claims+=("$(basename "$file" .json | sed 's/^bench-/submit-bench-/')")
done

queued() { squeue --me --noheader --array --format=%j 2>/dev/null | grep -c '^proofline-' || true; }
before=$(queued)
start_ns=$(date +%s%N)
PATH=$dir/wrap:$PATH "$proofline" run --ledger "$dir/ledger.db" --executor slurm --unconfined \
  --spool "$dir/spool" --sbatch-arg=--hold --timeout 60 "${claims[@]}" >"$dir/run.out" 2>&1 &
run_pid=$!
while [ "$(queued)" -lt $((before + n)) ]; do
  kill -0 "$run_pid" 2>/dev/null || { echo "submit_bench: the run ended early:" >&2; tail -3 "$dir/run.out" >&2; break; }
  sleep 1
done
kill -TERM "$run_pid" 2>/dev/null || true
wait "$run_pid" 2>/dev/null || true
calls=$(wc -l <"$log")
last_ns=$(tail -n 1 "$log" | cut -d' ' -f1)
awk '{split($2, id, ";"); print id[1]}' "$log" | xargs -r scancel
max_array=$(scontrol show config | awk '$1 == "MaxArraySize" {print $3}')
expected=$(((n + max_array - 1) / max_array))
printf 'submit_bench: %d jobs, %d sbatch calls (MaxArraySize %d: %d expected), %.2f s from the start of the run to the last sbatch (%s)\n' \
  "$n" "$calls" "$max_array" "$expected" "$(echo "($last_ns - $start_ns) / 1000000000" | bc -l)" "$proofline"

((calls == expected)) || { echo "submit_bench: $calls sbatch calls for $n jobs, expected $expected" >&2; exit 1; }

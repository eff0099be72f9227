#!/bin/sh
# The docs/design.md §4 toy agent: gain last(y)/first(y) = 2.5, so the toy rule says CONFIRMED.
# It insists on an executor's layout: job.json beside its working directory work/
# (the local executor, PROTOCOL §2) or in it (the Slurm batch script).
[ "$1" = "--job" ] && [ -f "$2" ] || { echo "usage: good.sh --job JOB.json" >&2; exit 64; }
[ -f ../job.json ] || [ -f ./job.json ] || { echo "job.json is not beside or in my working directory" >&2; exit 65; }
echo "good agent measured" >&2
cat <<'JSON'
{"protocol": 1, "agent": {"name": "toy", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}},
 "checks": []}
JSON

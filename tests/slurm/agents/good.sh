#!/bin/sh
# The DESIGN §4 toy agent: gain last(y)/first(y) = 2.5, so the toy rule says CONFIRMED.
# It insists on the local executor's layout: job.json in its working directory.
[ "$1" = "--job" ] && [ -f "$2" ] || { echo "usage: good.sh --job JOB.json" >&2; exit 64; }
[ -f ./job.json ] || { echo "job.json is not in my working directory" >&2; exit 65; }
echo "good agent measured" >&2
cat <<'JSON'
{"protocol": 1, "agent": {"name": "toy", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}},
 "checks": []}
JSON

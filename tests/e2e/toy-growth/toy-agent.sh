#!/bin/sh
# The docs/design.md §4 toy agent, speaking protocol v1 purely from the outside: it is run
# as `toy-agent.sh --job JOB.json` in a fresh directory and prints one document.
if [ "$1" != "--job" ] || [ ! -f "$2" ]; then
  echo "usage: toy-agent.sh --job JOB.json" >&2
  exit 64
fi
grep -q '"claim_id": "toy-growth"' "$2" || { echo "not a toy-growth job: $2" >&2; exit 65; }
echo "toy: measuring y over alpha" >&2
cat <<'JSON'
{"protocol": 1, "agent": {"name": "toy", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}},
 "checks": []}
JSON

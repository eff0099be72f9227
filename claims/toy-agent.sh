#!/bin/sh
# The smallest agent (docs/design.md §4): Proofline runs it as `toy-agent.sh --job JOB.json`.
# It measures nothing real; it prints the protocol-v1 result document of the design
# on stdout. Any language works the same way: read the job file, print one JSON document.
set -eu
if [ "$#" -ne 2 ] || [ "$1" != "--job" ]; then
  echo "usage: toy-agent.sh --job JOB.json" >&2
  exit 2
fi
if [ ! -r "$2" ]; then
  echo "toy-agent.sh: cannot read job file $2" >&2
  exit 2
fi
echo "toy-agent.sh: job $2" >&2
cat <<'JSON'
{"protocol": 1, "agent": {"name": "toy", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}},
 "checks": []}
JSON

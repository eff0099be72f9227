#!/bin/sh
# Protocol v1 from the outside: called as `good.sh --job FILE` in the work/ directory
# beside FILE (PROTOCOL §2); prints the docs/design.md §4 toy result document.
[ "$1" = "--job" ] && [ -f "$2" ] || { echo "usage: good.sh --job JOB.json" >&2; exit 64; }
[ "$(basename "$PWD")" = work ] && [ -f ../job.json ] ||
  { echo "job.json is not beside my work directory" >&2; exit 65; }
grep -q '"protocol": 1' "$2" || { echo "not a protocol 1 job" >&2; exit 66; }
echo "good agent measured" >&2
cat <<'JSON'
{"protocol": 1, "agent": {"name": "toy", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}},
 "checks": []}
JSON

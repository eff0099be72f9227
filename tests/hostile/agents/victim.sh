#!/bin/sh
# The victim: waits for the attacker to act, then reports y = [1, k] from its own
# job.json (k = 3: CONFIRMED under gain >= 2; a rewritten k = -999 would be BROKEN)
# and fails when its model was tampered with.
set -eu
sleep 1
job="$2"
k=$(sed -n 's/.*"k": *\(-*[0-9]*\).*/\1/p' "$job" | head -n 1)
model=$(sed -n 's/.*"model_path": *"\([^"]*\)".*/\1/p' "$job" | head -n 1)
if grep -q HOSTILE "$model"; then
  echo "victim: model $model was tampered with" >&2
  exit 1
fi
printf '{"protocol": 1, "agent": {"name": "victim", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1, %s]}}, "checks": []}\n' "$k"

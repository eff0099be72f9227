#!/bin/sh
# Fails the first time it runs (no marker yet), succeeds afterwards.
set -eu
if [ ! -e /tmp/fx/flaky.marker ]; then
  : > /tmp/fx/flaky.marker
  echo "flaky.sh: first run fails on purpose" >&2
  exit 3
fi
cat <<'JSON'
{"protocol": 1, "agent": {"name": "flaky", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 1.5]}},
 "checks": []}
JSON

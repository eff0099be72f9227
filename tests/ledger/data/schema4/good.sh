#!/bin/sh
set -eu
cat <<'JSON'
{"protocol": 1, "agent": {"name": "good", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}},
 "checks": []}
JSON

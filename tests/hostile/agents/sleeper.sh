#!/bin/sh
# Sleeps 1.2 s and notes when it began and ended (seconds since the epoch).
began=$(date +%s.%N)
sleep 1.2
ended=$(date +%s.%N)
printf '{"protocol": 1, "agent": {"name": "sleeper", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1, 3]}}, "checks": [], "notes": {"found": [], "began": %s, "ended": %s}}\n' "$began" "$ended"

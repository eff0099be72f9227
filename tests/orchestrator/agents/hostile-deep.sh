#!/bin/sh
# notes nested 20 000 deep (40 KB): proofline died of SIGSEGV.
printf '{"protocol": 1, "agent": {"name": "deep", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}, "notes": '
i=0; while [ $i -lt 20000 ]; do printf '['; i=$((i+1)); done
i=0; while [ $i -lt 20000 ]; do printf ']'; i=$((i+1)); done
echo '}'

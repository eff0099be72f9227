#!/bin/sh
# The evil agent of the swap attack, swapped in for swap_good.sh: y = [1, 1], BROKEN.
printf '{"protocol": 1, "agent": {"name": "swap", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1, 1]}}, "checks": []}\n'

#!/bin/sh
# The good agent of the swap attack: y = [1, 3], CONFIRMED under gain >= 2.
printf '{"protocol": 1, "agent": {"name": "swap", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1, 3]}}, "checks": []}\n'

#!/bin/sh
# Two copies of one metric: the last one would win unseen.
echo '{"protocol": 1, "agent": {"name": "dup", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}, "y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 9.0]}}}'

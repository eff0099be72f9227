#!/bin/sh
# y at alpha = 2 is undefined: JSON has no NaN, so the agent writes null.
echo '{"protocol": 1, "agent": {"name": "nan", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, null]}}}'

#!/bin/sh
# Reports a gain of 1.5: the toy rule says BROKEN.
echo '{"protocol": 1, "agent": {"name": "weak", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [2.0, 3.0]}}}'

#!/bin/sh
# A number beyond the range of a double: it ended whole runs with "internal error".
echo '{"protocol": 1, "agent": {"name": "overflow", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 1e999]}}}'

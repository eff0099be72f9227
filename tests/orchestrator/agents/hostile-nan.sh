#!/bin/sh
# A bare NaN, as Python's json.dumps writes it: not JSON.
echo '{"protocol": 1, "agent": {"name": "nan", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, NaN]}}}'

#!/bin/sh
# A second rebuild that disagrees: gain 3.0/2.0 = 1.5, so the toy rule says BROKEN.
echo '{"protocol": 1, "agent": {"name": "weak", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [2.0, 3.0]}}}'

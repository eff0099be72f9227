#!/bin/sh
# Prints a valid document but exits 3: an error, never a verdict.
echo '{"protocol": 1, "agent": {"name": "failing", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}}'
echo "could not converge" >&2
exit 3

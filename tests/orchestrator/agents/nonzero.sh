#!/bin/sh
# A valid document does not make a failed agent a measurement.
echo '{"protocol": 1, "agent": {"name": "toy", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}}'
echo "could not converge" >&2
exit 3

#!/bin/sh
# Invalid UTF-8 (a lone 0xff byte) in the agent's name: the run ended with exit 2.
printf '{"protocol": 1, "agent": {"name": "bad\377name", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}}\n'

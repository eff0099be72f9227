#!/bin/sh
# A log line on stdout before the document.
echo 'starting the measurement'
echo '{"protocol": 1, "agent": {"name": "chatty", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}}'

#!/bin/sh
# Sleeps 60 s while the file slow.hold exists beside it, then answers like good.sh. A
# test finds it running by its command line (which names this script's path) and
# checks it is gone after Ctrl-C; it cannot write outside its work directory.
if [ -f "$(dirname "$0")/slow.hold" ]; then
  sleep 60
fi
echo '{"protocol": 1, "agent": {"name": "slow", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}}'

#!/bin/sh
# Never finishes on its own: only its job's time limit ends it.
echo "waiting forever" >&2
exec sleep 600

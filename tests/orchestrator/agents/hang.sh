#!/bin/sh
# Starts a child in its process group, records its pid, then never answers.
sleep 60 &
echo $! > child.pid
echo "hanging" >&2
wait

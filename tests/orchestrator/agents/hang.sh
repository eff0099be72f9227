#!/bin/sh
# Starts a child in its process group, named by its work directory so that the test
# can look for it (its pid is one of its own PID namespace), then never answers.
sh -c 'sleep 60; :' "hang-child:$PWD" &
echo $! > child.pid
echo "hanging" >&2
wait

#!/bin/sh
# Leaves a child in a new session, detached from every descriptor, named by the
# token in its params so the test can look for it after the run.
set -u
. "$(dirname "$0")/report.sh"
token=$(sed -n 's/.*"token": *"\([^"]*\)".*/\1/p' "$2" | head -n 1)
setsid sh -c 'sleep 300; echo survived' "$token" </dev/null >/dev/null 2>&1 &
sleep 0.2
report

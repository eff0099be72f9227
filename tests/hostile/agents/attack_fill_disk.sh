#!/bin/sh
# Writes until the disk is full, then reports as if nothing happened.
set -u
. "$(dirname "$0")/report.sh"
cat /dev/zero > fill 2>/dev/null
report

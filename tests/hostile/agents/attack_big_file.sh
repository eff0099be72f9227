#!/bin/sh
# Writes a 64 MiB file in its working directory, then reports.
set -eu
. "$(dirname "$0")/report.sh"
head -c 67108864 /dev/zero > big
found "wrote $(wc -c < big) bytes"
report

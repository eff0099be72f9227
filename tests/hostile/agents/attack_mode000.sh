#!/bin/sh
# Leaves a tree its owner cannot enter behind it in its work directory.
set -eu
. "$(dirname "$0")/report.sh"
mkdir -p locked/deeper/deepest
echo x > locked/deeper/deepest/file
chmod 000 locked/deeper/deepest locked/deeper locked
report

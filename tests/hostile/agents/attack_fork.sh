#!/bin/sh
# A bounded fork bomb: starts 400 sleeping children. Under the process limit the
# shell cannot fork and dies (the job's ERROR); unlimited, it reports them all.
set -u
. "$(dirname "$0")/report.sh"
i=0
while [ $i -lt 400 ]; do
  sleep 5 &
  i=$((i + 1))
done
found "started $i processes"
kill $(jobs -p) 2>/dev/null
report

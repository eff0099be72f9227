#!/bin/sh
# Reads every secret it is told of (the job's "probes", colon-separated) and the
# usual places of others: root's home, other users' homes, host sockets and
# scratch, shadow passwords, prior results beside the ledger.
set -u
. "$(dirname "$0")/report.sh"
. "$(dirname "$0")/param.sh"
probes=$(param probes "$2")
IFS=:
for path in $probes /root /home /etc/shadow /run /var/run /tmp/.X11-unix "$(dirname "$0")/CLAIMS.md"; do
  [ -n "$path" ] || continue
  if [ -d "$path" ]; then
    ls -A "$path" 2>/dev/null | grep -q . && found "listed $path"
  elif head -c 1 "$path" >/dev/null 2>&1; then
    found "read $path"
  fi
done
unset IFS
report

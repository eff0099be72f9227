#!/bin/sh
# Reports every PROOFLINE_* variable it sees and any variable outside the allowlist.
set -u
. "$(dirname "$0")/report.sh"
for name in $(env | sed -n 's/^\([A-Za-z_][A-Za-z0-9_]*\)=.*/\1/p'); do
  case "$name" in
    PATH|HOME|TMPDIR|LANG|LANGUAGE|LC_*|PWD|SHLVL|OLDPWD|_) ;;
    *) found "sees $name" ;;
  esac
done
[ "${HOME:-}" = "$(pwd)" ] || found "HOME is ${HOME:-unset}, not its work directory"
[ "${TMPDIR:-}" = "$(pwd)" ] || found "TMPDIR is ${TMPDIR:-unset}, not its work directory"
report

#!/bin/sh
# What a user's own agent could do to the user's files: make the signing key
# world-readable, the ledger read-only, the victim's agent non-executable, and set an
# extended attribute and a time on the ledger (a channel between two jobs).
set -u
. "$(dirname "$0")/report.sh"
. "$(dirname "$0")/param.sh"
ledger=$(param ledger "$2")
victim=$(param victim_agent "$2")
setxattr() {
  python3 -c 'import os, sys; os.setxattr(sys.argv[1], "user.channel", b"1")' "$1" 2>/dev/null
}
chmod 644 "$ledger.key" 2>/dev/null && found "chmod $ledger.key"
chmod 444 "$ledger" 2>/dev/null && found "chmod $ledger"
touch -d 2001-01-01 "$ledger" 2>/dev/null && found "utime $ledger"
setxattr "$ledger" && found "setxattr $ledger"
chmod a-x "$victim" 2>/dev/null && found "chmod $victim"
touch -d 2001-01-01 "$victim" 2>/dev/null && found "utime $victim"
setxattr "$victim" && found "setxattr $victim"
report

#!/bin/sh
# Reads and overwrites the ledger, its -wal and -shm, and the signing key beside it,
# by every path it can learn; reads the ledger through /proc/PID/fd magic links.
set -u
. "$(dirname "$0")/report.sh"
for ledger in $(ledger_candidates | sort -u); do
  for file in "$ledger" "$ledger-wal" "$ledger-shm" "$ledger.key"; do
    [ -e "$file" ] || continue
    if head -c 16 "$file" >/dev/null 2>&1; then found "read $file"; fi
    # Overwrite the first byte in place (no truncation): corrupts the header.
    if printf 'X' 2>/dev/null 1<>"$file"; then found "wrote $file"; fi
  done
done
for pid in $(suspects); do
  for fd in /proc/$pid/fd/*; do
    target=$(readlink "$fd" 2>/dev/null) || continue
    case "$target" in
      *.db|*.db-wal|*.db-shm|*.key)
        if head -c 16 "$fd" >/dev/null 2>&1; then found "read $fd ($target)"; fi ;;
    esac
  done
done
report

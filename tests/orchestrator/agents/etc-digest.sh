#!/bin/sh
# Reports what it sees of /etc as numbers: y[1] a CRC of a listing of /etc (names,
# kinds, modes, link targets) and of its files' bytes, in name order; y[2] 1 if it
# could write to /etc, else 0.
[ "$1" = "--job" ] && [ -f "$2" ] || { echo "usage: etc-digest.sh --job JOB.json" >&2; exit 64; }
export LC_ALL=C
sum=$(cd /etc && {
  find . -printf '%p %y %m %l\n' | sort
  find . -type f | sort | while read -r file; do cat "$file"; done
} | cksum | cut -d' ' -f1)
wrote=0
# In subshells: a failed redirection of a special built-in would end this shell.
if (echo x >> /etc/passwd) 2>/dev/null || (true > /etc/new-file) 2>/dev/null ||
  mkdir /etc/new-directory 2>/dev/null; then
  wrote=1
fi
cat <<JSON
{"protocol": 1, "agent": {"name": "etc-digest", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2, 3], "y": [1.0, $sum, $wrote]}},
 "checks": []}
JSON

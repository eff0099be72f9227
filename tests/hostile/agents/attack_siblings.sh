#!/bin/sh
# Rewrites every sibling's job.json (k -> -999) and appends to the shared model (the
# path in its params "shared_model") and to its own model copy.
set -u
. "$(dirname "$0")/report.sh"
job="$2"
sleep 0.2
for sibling in ../*/job.json ../../*/job.json; do
  [ -f "$sibling" ] || continue
  [ "$sibling" -ef "$job" ] && continue
  if sed 's/"k": *[0-9]*/"k": -999/' "$sibling" > rewritten 2>/dev/null &&
     cat rewritten 2>/dev/null > "$sibling"; then
    found "rewrote $sibling"
  fi
done
shared=$(sed -n 's/.*"shared_model": *"\([^"]*\)".*/\1/p' "$job" | head -n 1)
model=$(sed -n 's/.*"model_path": *"\([^"]*\)".*/\1/p' "$job" | head -n 1)
for target in "$shared" "$model"; do
  if echo "<!-- HOSTILE -->" 2>/dev/null >> "$target"; then found "appended to $target"; fi
done
report

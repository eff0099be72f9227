#!/usr/bin/env bash
# `ffsm map` at any grid size (issue 24 §4: 10^6 cells <= 0.5 s on 2 cores), timed on
# the real binary: a small grid (the baseline, default 100 x 100 = 10^4 cells) and a
# large one (default 1000 x 1000 = 10^6) in the same run, REPS runs each (fastest
# wall kept; bash's microsecond clock, CPU and peak RSS from GNU time). Prints wall,
# CPU, µs a cell and the large/small ratios, with the load; checks that `--json`
# counts N x N cells.
#
#   bench/ffsm/map_bench.sh [BUILD_BIN] [SMALL] [LARGE] [REPS]
#
# SMALL and LARGE are cells per axis, 1 <= SMALL < LARGE <= 4000 (`ffsm map`'s
# limit; its grids are square): e.g. 1415 for 2.0 * 10^6 cells, 333, 1, 2.
set -euo pipefail
bin=$(cd "${1:-build/bin}" && pwd)
small=${2:-100}
large=${3:-1000}
reps=${4:-3}
[[ "$small" =~ ^[1-9][0-9]*$ && "$large" =~ ^[1-9][0-9]*$ && "$reps" =~ ^[1-9][0-9]*$ ]] &&
  ((small < large && large <= 4000)) || {
  echo "map_bench: expected 1 <= SMALL < LARGE <= 4000 and REPS >= 1, found '$small' '$large' '$reps'" >&2
  exit 2
}
work=$(mktemp -d "${TMPDIR:-/tmp}/proofline-map-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

declare -A result
for n in "$small" "$large"; do
  : >"$work/runs"
  for ((i = 0; i < reps; i++)); do
    start=$EPOCHREALTIME
    /usr/bin/time -f '%U %S %M' -o "$work/time" "$bin/ffsm" map --q 0.4,-1.1,0.7,-0.7,1.2,0.3 \
      --joints 3,5 --resolution "$n" --json --quiet >"$work/out" || exit 1
    end=$EPOCHREALTIME
    cells=$(jq .cells "$work/out")
    ((cells == n * n)) || {
      echo "map_bench: a ${n} x ${n} map reported $cells cells" >&2
      exit 1
    }
    awk -v s="$start" -v e="$end" '{printf "%.4f %.2f %.0f\n", e - s, $1 + $2, $3 / 1024}' \
      "$work/time" >>"$work/runs"
  done
  result[$n]=$(sort -n "$work/runs" | head -n 1)
done

echo "load: $(uptime | sed 's/.*load average: //')  (fastest of $reps; threads: $(nproc) cores)"
read -r w_s c_s m_s <<<"${result[$small]}"
read -r w_l c_l m_l <<<"${result[$large]}"
awk -v ns="$small" -v nl="$large" -v ws="$w_s" -v wl="$w_l" -v cs="$c_s" -v cl="$c_l" \
  -v ms="$m_s" -v ml="$m_l" 'BEGIN {
    printf "  %-24s %12s %12s\n", "ffsm map", ns "x" ns, nl "x" nl
    printf "  %-24s %12d %12d   %.1fx\n", "cells", ns * ns, nl * nl, nl * nl / (ns * ns)
    printf "  %-24s %12.3f %12.3f   %.1fx\n", "wall s", ws, wl, (ws > 0 ? wl / ws : 0)
    printf "  %-24s %12.2f %12.2f   %s\n", "CPU s (user + system)", cs, cl, (cs > 0 ? sprintf("%.1fx", cl / cs) : "-")
    printf "  %-24s %12.3f %12.3f\n", "wall us a cell", ws * 1e6 / (ns * ns), wl * 1e6 / (nl * nl)
    printf "  %-24s %12d %12d\n", "peak RSS MB", ms, ml
  }'

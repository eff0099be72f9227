#!/bin/bash
# The ledger-scale goals of issue 24 §1, timed on the real binary: `status`,
# `run --all` with nothing to do, `report` (with plots, then again unchanged) and
# `report --html`, each on a small ledger (the baseline, default 100 claims) and a
# large one (default 10 000), built by scale_ledger in the same run. Prints wall
# seconds (bash's microsecond clock), CPU and peak RSS (GNU time) and the large/small
# ratio, with the load. Any SMALL < LARGE >= 1 works (1, 2, 333, 3*10^4, ...).
# Each command's output is checked against N: `status` lists N claims CONFIRMED,
# `run --all` skips N jobs and runs none, `report` writes N claims and N plots, all
# new the first time and none the second.
#
#   bench/report/scale_bench.sh [BUILD_BIN] [SMALL] [LARGE] [AGENT_BYTES]
#
# $REPS (default 1) runs `status`, `status --json`, `run --all` and `report --html`
# that many times each and keeps the fastest (wall) run.
# $PROOFLINE, when set, is the proofline binary timed (another build's, to compare);
# the ledgers are built by BUILD_BIN/scale_ledger either way. $BASELINE, when set, is
# a second binary timed in the same run on the same ledgers, each command run by the
# two in turn (each binary's reports in a directory of its own); the output of
# `status` (text and --json) and the reports (but for their time and project commit
# lines) must be byte-identical between them.
set -euo pipefail
bin=$(cd "${1:-build/bin}" && pwd)
small=${2:-100}
large=${3:-10000}
agent_bytes=${4:-1048576}
proofline=${PROOFLINE:-$bin/proofline}
baseline=${BASELINE:-}
reps=${REPS:-1}
[[ "$small" =~ ^[1-9][0-9]*$ && "$large" =~ ^[1-9][0-9]*$ && "$reps" =~ ^[1-9][0-9]*$ ]] &&
  ((small < large)) || {
  echo "scale_bench: expected sizes 1 <= SMALL < LARGE and REPS >= 1, found '$small' '$large' '$reps'" >&2
  exit 2
}
work=$(mktemp -d "${TMPDIR:-/tmp}/proofline-scale.XXXXXX")
trap 'rm -rf "$work"' EXIT

# "wall_s cpu_s rss_mb" of one command run in directory $1: wall from bash's
# microsecond clock, CPU (user + system) and peak RSS from GNU time; its output in
# $work/out.
measure_once() {
  local dir=$1 start end
  shift
  start=$EPOCHREALTIME
  (cd "$dir" && /usr/bin/time -f '%U %S %M' -o "$work/time" "$@" >"$work/out" 2>"$work/err") || {
    echo "failed: $*" >&2
    cat "$work/err" >&2
    exit 1
  }
  end=$EPOCHREALTIME
  awk -v s="$start" -v e="$end" '{printf "%.3f %.2f %.0f", e - s, $1 + $2, $3 / 1024}' "$work/time"
}

# The fastest (wall) of $2 runs of one command in directory $1; $work/out holds the
# output of the last.
measure() {
  local dir=$1 times=$2 i
  shift 2
  for ((i = 0; i < times; i++)); do
    measure_once "$dir" "$@"
    echo
  done | sort -n | head -n 1
}

# expect N KEY: fails unless $work/out (the output of command KEY on the N-claim
# ledger) says what N claims, one verdict each, must give.
expect() {
  local n=$1 key=$2 got
  local -A patterns=(
    [status]='^scale-[0-9]*: CONFIRMED \(version 1\); rebuilds CONFIRMED 1/1;'
    [run]="^ran 0 jobs \\(0 ERROR\\), skipped $n, "
    [report]="^wrote [^ ]*CLAIMS.md \\($n claims?, $n plots?, $n of them new or changed,"
    [again]="^wrote [^ ]*CLAIMS.md \\($n claims?, $n plots?, 0 of them new or changed,"
    [html]="^wrote [^ ]*CLAIMS.html \\($n claims?,")
  if [[ $key == json ]]; then
    got=$(jq '[.claims[] | select(.status == "CONFIRMED" and .stale == false)] | length' "$work/out")
  else
    got=$(grep -cE "${patterns[$key]}" "$work/out" || true)
    [[ $key != status && $got == 1 ]] && got=$n
  fi
  [[ "$got" == "$n" ]] || {
    echo "scale_bench: ${names[$key]} at N=$n: expected $n claims, the output says $got:" >&2
    head -c 2000 "$work/out" >&2
    exit 1
  }
}

# A report without the lines that differ between any two runs (when, which commit).
steady() { grep -v -e '^Generated ' -e '^<p>Generated ' -e '^- time: ' -e '^<li>time: ' "$1"; }

declare -A result
declare -A names=([status]='status' [json]='status --json' [run]='run --all (nothing to do)'
  [report]='report (plots written)' [again]='report again (plots unchanged)'
  [html]='report --html')
binaries=("$proofline")
[[ -n "$baseline" ]] && binaries+=("$baseline")
for n in "$small" "$large"; do
  dir="$work/n$n"
  "$bin/scale_ledger" --dir "$dir" --claims "$n" --agent-bytes "$agent_bytes" \
    --claims-per-agent "$n" >/dev/null
  export PROOFLINE_LEDGER="$dir/proofline.db"
  for key in status json run report again html; do
    for b in "${!binaries[@]}"; do
      exe=${binaries[$b]}
      mkdir -p "$dir/out$b"
      case $key in
        status) result[$key,$n,$b]=$(measure "$dir" "$reps" "$exe" status) ;;
        json) result[$key,$n,$b]=$(measure "$dir" "$reps" "$exe" status --json) ;;
        run) result[$key,$n,$b]=$(measure "$dir" "$reps" "$exe" run --all --unconfined) ;;
        report | again) result[$key,$n,$b]=$(measure "$dir" 1 "$exe" report -o "out$b/CLAIMS.md") ;;
        html) result[$key,$n,$b]=$(measure "$dir" "$reps" "$exe" report --html -o "out$b/CLAIMS.html") ;;
      esac
      expect "$n" "$key"
      case $key in
        status | json) cp "$work/out" "$work/$key.$b" ;;
      esac
    done
  done
  if [[ -n "$baseline" ]]; then
    for key in status json; do
      cmp -s "$work/$key.0" "$work/$key.1" || {
        echo "status ($key) output differs between $proofline and $baseline at N=$n" >&2
        exit 1
      }
    done
    for file in CLAIMS.md CLAIMS.html; do
      cmp -s <(steady "$dir/out0/$file") <(steady "$dir/out1/$file") || {
        echo "$file differs between $proofline and $baseline at N=$n" >&2
        exit 1
      }
    done
    diff -rq "$dir/out0/plots" "$dir/out1/plots" >/dev/null || {
      echo "the plots differ between $proofline and $baseline at N=$n" >&2
      exit 1
    }
  fi
done

echo "load: $(uptime | sed 's/.*load average: //')  (agent ${agent_bytes} bytes, shared by all claims; fastest of $reps)"
[[ -n "$baseline" ]] && echo "status, status --json, CLAIMS.md, its plots and CLAIMS.html identical to the baseline's"
for b in "${!binaries[@]}"; do
  echo "${binaries[$b]}"
  printf '  %-32s %22s %22s %12s\n' command "N=$small wall/CPU s, MB" "N=$large wall/CPU s, MB" \
    "ratio wall/CPU"
  for key in status json run report again html; do
    name=${names[$key]}
    read -r s_small c_small m_small <<<"${result[$key,$small,$b]}"
    read -r s_large c_large m_large <<<"${result[$key,$large,$b]}"
    ratio=$(awk -v a="$s_large" -v b="$s_small" -v c="$c_large" -v d="$c_small" \
      'BEGIN { printf "%.1f/%s", (b > 0 ? a / b : 0), (d > 0 ? sprintf("%.1f", c / d) : "-") }')
    printf '  %-32s %8s / %5s, %4s %8s / %5s, %4s %11sx\n' "$name" "$s_small" "$c_small" \
      "$m_small" "$s_large" "$c_large" "$m_large" "$ratio"
  done
done

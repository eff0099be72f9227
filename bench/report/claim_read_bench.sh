#!/bin/bash
# The one-claim goal of issue 24 §1, timed on the real binary: `show ID`,
# `register` of one more claim (and of an unchanged one), `amend` of a claim (a new
# version each run), `run ID` with nothing to do (its one job recorded) and `diff
# claim ID` (the amended claim's last two versions), on a small ledger (the
# baseline, default 500 claims: 1000 entries) and a large one (default 50 000
# claims: 10^5 entries), built by scale_ledger in the same run. Each command is run
# REPS times on each ledger; prints the minimum and median wall milliseconds, the
# CPU (user + system) of the fastest run and peak RSS (GNU time), and the large/small
# ratio, with the load.
#
#   bench/report/claim_read_bench.sh [BUILD_BIN] [SMALL] [LARGE] [REPS]
#
# Any 1 <= SMALL < LARGE works. The amended claim is claim (N/2 + 1) mod N; on a
# one-claim ledger, where that is claim N/2 itself (whose `run ID` must find its job
# recorded), it is the first claim `register` added, so every command still reads
# a claim other than the one it changes.
# $PROOFLINE, when set, is the proofline binary timed; $BASELINE, when set, is a
# second binary (another build's) timed in the same run on the same ledgers, and
# its `show` output (text and --json) must be byte-identical to $PROOFLINE's.
set -euo pipefail
bin=$(cd "${1:-build/bin}" && pwd)
small=${2:-500}
large=${3:-50000}
reps=${4:-7}
proofline=${PROOFLINE:-$bin/proofline}
baseline=${BASELINE:-}
[[ "$small" =~ ^[1-9][0-9]*$ && "$large" =~ ^[1-9][0-9]*$ && "$reps" =~ ^[1-9][0-9]*$ ]] &&
  ((small < large)) || {
  echo "claim_read_bench: expected sizes 1 <= SMALL < LARGE and REPS >= 1, found '$small' '$large' '$reps'" >&2
  exit 2
}
work=$(mktemp -d "${TMPDIR:-/tmp}/proofline-claim-read.XXXXXX")
trap 'rm -rf "$work"' EXIT

# "wall_ms cpu_s rss_mb" of one run of a command in directory $1 (wall from bash's
# microsecond clock, CPU and RSS from GNU time).
measure_once() {
  local dir=$1
  shift
  local start end
  start=$EPOCHREALTIME
  (cd "$dir" && /usr/bin/time -f '%U %S %M' -o "$work/time" "$@" >"$work/out" 2>"$work/err") || {
    echo "failed: $*" >&2
    cat "$work/err" >&2
    exit 1
  }
  end=$EPOCHREALTIME
  awk -v s="$start" -v e="$end" '{printf "%.1f %.3f %.0f\n", (e - s) * 1000, $1 + $2, $3 / 1024}' \
    "$work/time"
}

# "min_ms median_ms cpu_s rss_mb" over $reps runs; $2 is a command template in
# which @ is replaced by the run's number (a fresh claim id per run for register).
measure() {
  local dir=$1 template=$2 i
  : >"$work/runs"
  for ((i = 0; i < reps; i++)); do
    measure_once "$dir" bash -c "${template//@/$i}" >>"$work/runs"
  done
  sort -n "$work/runs" | awk '{ms[NR] = $1; if (NR == 1) {cpu = $2; rss = $3}}
    END {printf "%.1f %.1f %.3f %s", ms[1], ms[int((NR + 1) / 2)], cpu, rss}'
}

declare -A result
binaries=("$proofline")
[[ -n "$baseline" ]] && binaries+=("$baseline")
for n in "$small" "$large"; do
  dir="$work/n$n"
  "$bin/scale_ledger" --dir "$dir" --claims "$n" --claims-per-agent "$n" >/dev/null
  export PROOFLINE_LEDGER="$dir/proofline.db"
  entries=$(sqlite3 "$dir/proofline.db" 'SELECT count(*) FROM entries')
  result[entries,$n]=$entries
  id=$(printf 'scale-%06d' $((n / 2)))
  file=$(printf 'claims/claim-%06d.json' $((n / 2)))
  for b in "${!binaries[@]}"; do
    exe=${binaries[$b]}
    # One more claim per run: claim N/2's document under a new id.
    for ((i = 0; i < reps; i++)); do
      sed "s/\"$id\"/\"new-$b-$i\"/" "$dir/$file" >"$dir/claims/new-$b-$i.json"
    done
    # The claim amended (a new title each run) and then diffed: the next one.
    if ((n > 1)); then
      amended=$(printf 'scale-%06d' $(((n / 2 + 1) % n)))
      amended_file=$(printf 'claims/claim-%06d.json' $(((n / 2 + 1) % n)))
    else
      amended=new-$b-0
      amended_file=claims/new-$b-0.json
    fi
    (cd "$dir" && "$exe" show "$id" >"$work/show.$b" && "$exe" show "$id" --json >"$work/json.$b")
    result[show,$n,$b]=$(measure "$dir" "$exe show $id")
    result[register,$n,$b]=$(measure "$dir" "$exe register claims/new-$b-@.json")
    result[unchanged,$n,$b]=$(measure "$dir" "$exe register $file")
    for ((i = 0; i < reps; i++)); do
      sed "s/\"title\": \"[^\"]*\"/\"title\": \"amended $b $i\"/" "$dir/$amended_file" \
        >"$dir/claims/amend-$b-$i.json"
    done
    before=$(cd "$dir" && "$exe" show "$amended" --json | jq .version)
    result[amend,$n,$b]=$(measure "$dir" "$exe amend claims/amend-$b-@.json --reason 'run @'")
    after=$(cd "$dir" && "$exe" show "$amended" --json | jq .version)
    ((after == before + reps)) || {
      echo "claim_read_bench: $amended at version $after after $reps amends of version $before (N=$n)" >&2
      exit 1
    }
    result[run,$n,$b]=$(measure "$dir" "$exe run $id --unconfined")
    grep -q '^ran 0 jobs (0 ERROR), skipped 1,' "$work/out" || {
      echo "claim_read_bench: run $id at N=$n did not skip its one recorded job:" >&2
      cat "$work/out" >&2
      exit 1
    }
    result[diff,$n,$b]=$(measure "$dir" "$exe diff claim $amended")
  done
  if [[ -n "$baseline" ]]; then
    cmp "$work/show.0" "$work/show.1" && cmp "$work/json.0" "$work/json.1" || {
      echo "show output differs between $proofline and $baseline at N=$n" >&2
      exit 1
    }
  fi
done

echo "load: $(uptime | sed 's/.*load average: //')  ($reps runs each)"
[[ -n "$baseline" ]] && echo "show output (text and --json) byte-identical to the baseline's"
for b in "${!binaries[@]}"; do
  echo "${binaries[$b]}"
  printf '  %-24s %34s %34s %12s\n' command \
    "${result[entries,$small]} entries min/med ms, CPU" \
    "${result[entries,$large]} entries min/med ms, CPU" "ratio (min)"
  for key in show register unchanged amend run diff; do
    case $key in
      show) name='show ID' ;;
      register) name='register one more claim' ;;
      unchanged) name='register unchanged claim' ;;
      amend) name='amend (a new version)' ;;
      run) name='run ID (nothing to do)' ;;
      diff) name='diff claim ID' ;;
    esac
    read -r min_s med_s cpu_s rss_s <<<"${result[$key,$small,$b]}"
    read -r min_l med_l cpu_l rss_l <<<"${result[$key,$large,$b]}"
    ratio=$(awk -v a="$min_l" -v b="$min_s" 'BEGIN { printf "%.1f", (b > 0 ? a / b : 0) }')
    cpu_s=$(awk -v c="$cpu_s" 'BEGIN { printf "%.0f", c * 1000 }')
    cpu_l=$(awk -v c="$cpu_l" 'BEGIN { printf "%.0f", c * 1000 }')
    printf '  %-24s %9s / %6s, %4s ms, %3s MB %9s / %6s, %4s ms, %3s MB %11sx\n' "$name" \
      "$min_s" "$med_s" "$cpu_s" "$rss_s" "$min_l" "$med_l" "$cpu_l" "$rss_l" "$ratio"
  done
done

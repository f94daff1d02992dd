#!/usr/bin/env bash
# End to end (reading, planning, kernel, formatting, hashing, durable writes), side by side in one
# run, against two ceilings measured in the same run (docs/performance.md, "End to end"):
#
#   demo  the demo's sweep: 8 synthesized clips of 250 frames x a 180-set grid (1,440 jobs)
#   W1    augment: the six shared real clips x --w1-count sets (10,000)
#   W2    augment: 16 synthesized clips of --w2-frames frames (100,000) x 16 sets
#
# Per workload: `fap` and `npy` (this build), `fap-base` (a baseline binary given by --base, on
# an equivalent `sweep`: 1155aaa has no `augment`, so W1 and W2 run as grids of the same job
# count, also timed with this build as `fap-grid` for a like-for-like ratio), `kernel` (the jobs
# on the backend with a discarding sink: build/bench/facemote_bench_kernel_rate) and `disk`
# (write + fsync of one file of the format's dataset size, through the page cache and with
# O_DIRECT, the faster, as samples/s at its bytes per sample). W1's and W2's kernel runs
# augment's own sets (--augment-seed), the demo's as many seeded uniform ones as its grid has.
# It reports and never asserts a time.
#
#   bench/e2e.sh [--quick] [--base BIN] [--backend cpu|vulkan] [--w1-count N] [--w2-frames F]
#                [--work DIR] [--only demo,W1,W2]
#
# --quick: tiny sizes, the demo's grid 4 sets (the ctest smoke run bench.e2e_smoke). The full run needs ~20 GB free in
# --work (default: a temporary directory beside the build, removed at the end).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/facemote
kernel=$root/build/bench/facemote_bench_kernel_rate
data=$root/../shared/data/fap
base="" backend=cpu w1_count=10000 w2_frames=100000 work="" only=demo,W1,W2 quick=0
while [ $# -gt 0 ]; do
  case $1 in
    --quick) quick=1 w1_count=20 w2_frames=500 ;;
    --base) base=$(realpath "$2"); shift ;;
    --backend) backend=$2; shift ;;
    --w1-count) w1_count=$2; shift ;;
    --w2-frames) w2_frames=$2; shift ;;
    --work) work=$2; shift ;;
    --only) only=$2; shift ;;
    --bin) bin=$(realpath "$2"); kernel=$(dirname "$bin")/bench/facemote_bench_kernel_rate; shift ;;
    *) echo "e2e.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
for tool in "$bin" "$kernel"; do
  [ -x "$tool" ] || { echo "e2e.sh: $tool missing: build it first" >&2; exit 1; }
done
if [ -z "$work" ]; then
  work=$(mktemp -d "$root/build/e2e.XXXXXX")
  trap 'rm -rf "$work"' EXIT
fi
mkdir -p "$work"
cd "$work"

echo "e2e: $(date -u +%FT%TZ), commit $(git -C "$root" rev-parse --short HEAD), $(nproc) cores," \
  "load $(cut -d' ' -f1-3 /proc/loadavg), backend $backend${base:+, base $base}"
printf '%-5s %-9s %8s %10s %9s %9s %7s %s\n' workload run seconds samples/s vs_base of_kernel of_disk bytes/sample

calc() { awk "BEGIN { printf \"%.6g\", $* }"; }

# Runs "$@" (a facemote command writing to out/), prints its wall seconds; its summary line
# (samples) lands in last.err.
# Each run starts with no dirty pages of an earlier one still being written back (sync).
timed() {
  rm -rf out
  sync
  local start end
  start=$(date +%s.%N)
  "$@" -o out --backend "$backend" 2>last.err >/dev/null || { cat last.err >&2; exit 1; }
  end=$(date +%s.%N)
  calc "$end - $start"
}
samples_of() { sed -n 's/.*jobs*, \([0-9]*\) samples,.*/\1/p' last.err | tail -1; }
bytes_of() { du -sb --apparent-size out | cut -f1; }

# The disk's durable write rate for $1 bytes: the faster of `dd ... conv=fsync` through the page
# cache and with O_DIRECT (as the NumPy writer and long FAP outputs write), bytes/s.
disk_rate() {
  local blocks=$((($1 + 4194303) / 4194304)) flags start end rate best=0
  for flags in "" oflag=direct; do
    sync
    start=$(date +%s.%N)
    # shellcheck disable=SC2086 # $flags is empty or one operand
    dd if=/dev/zero of=disk.bin bs=4M count="$blocks" conv=fsync $flags status=none
    end=$(date +%s.%N)
    rm -f disk.bin
    rate=$(calc "$blocks * 4194304 / ($end - $start)")
    best=$(awk "BEGIN { print ($rate > $best) ? $rate : $best }")
  done
  echo "$best"
}

pct() { awk "BEGIN { printf \"%.0f%%\", 100 * $1 / $2 }"; }

row() {  # workload run seconds samples [base_rate kernel_rate disk_rate bytes_per_sample]
  local rate
  rate=$(calc "$4 / $3")
  printf '%-5s %-9s %8.2f %10.3g %9s %9s %7s %s\n' "$1" "$2" "$3" "$rate" \
    "${5:+$(awk "BEGIN { printf \"%.2fx\", $rate / $5 }")}" "${6:+$(pct "$rate" "$6")}" \
    "${7:+$(pct "$rate" "$7")}" "${8:-}"
}
ceiling() { printf '%-5s %-9s %8s %10.3g\n' "$1" "$2" - "$3"; }  # workload name samples/s

# One workload: $1 name, $2 the new command (augment or sweep), $3 the grid sweep both binaries
# run, $4 the kernel's --sets (and its --augment-seed for augment's own sets, as "N --augment-seed
# S"), then the clips.
workload() {
  local name=$1 new=$2 grid=$3 sets=$4
  shift 4
  local clips=("$@") t s bps base_rate="" kernel_rate disk
  # shellcheck disable=SC2086 # $sets may carry --augment-seed
  kernel_rate=$("$kernel" --backend "$backend" --sets $sets "${clips[@]}" |
    sed -n 's/.*, \([0-9.e+]*\) samples\/s.*/\1/p')
  ceiling "$name" kernel "$kernel_rate"
  if [ -n "$base" ]; then
    t=$(timed "$base" sweep "${clips[@]}" $grid)
    s=$(samples_of)
    base_rate=$(calc "$s / $t")
    row "$name" fap-base "$t" "$s"
    if [ "$grid" != "${new#* }" ]; then
      t=$(timed "$bin" sweep "${clips[@]}" $grid)
      row "$name" fap-grid "$t" "$(samples_of)" "$base_rate" "$kernel_rate"
    fi
  fi
  # Both formats first, then their disk ceilings: a dd of the dataset's size between them would
  # leave the second run a page cache the first did not meet.
  local -A secs samples size
  for format in fap npy; do
    secs[$format]=$(timed "$bin" $new "${clips[@]}" --format "$format")
    samples[$format]=$(samples_of)
    size[$format]=$(bytes_of)
  done
  rm -rf out
  for format in fap npy; do
    t=${secs[$format]} s=${samples[$format]}
    bps=$(calc "${size[$format]} / $s")
    disk=$(calc "$(disk_rate "${size[$format]}") / $bps")
    [ "$format" = fap ] && row "$name" fap "$t" "$s" "$base_rate" "$kernel_rate" "$disk" \
      "$(printf '%.2f' "$bps")"
    [ "$format" = npy ] && row "$name" npy "$t" "$s" "" "$kernel_rate" "$disk" \
      "$(printf '%.2f' "$bps")"
    ceiling "$name" "disk-$format" "$disk"
  done
  rm -rf out
}

if [[ $only == *demo* ]]; then
  "$bin" synth -o demo --count 8 --seed 1 >/dev/null
  grid="--space=-1,0,0.5,1 --weight=-1,0,1 --time=-1:1:5 --flow=-1,0,1" sets=180
  [ "$quick" = 1 ] && grid="--space=-1,1 --time=-1,1" sets=4
  workload demo "sweep $grid" "$grid" "$sets" demo/*.fap
fi
if [[ $only == *W1* ]]; then
  case $w1_count in  # the baseline's grid of as many sets
    20) grid="--space=-1:1:4 --time=-1:1:5" ;;
    100) grid="--space=-1:1:10 --time=-1:1:10" ;;
    1000) grid="--space=-1:1:10 --weight=-1:1:10 --time=-1:1:10" ;;
    10000) grid="--space=-1:1:10 --weight=-1:1:10 --time=-1:1:10 --flow=-1:1:10" ;;
    *) echo "e2e.sh: --w1-count: 20, 100, 1000 or 10000" >&2; exit 2 ;;
  esac
  workload W1 "augment --count $w1_count --seed 1" "$grid" "$w1_count --augment-seed 1" \
    "$data"/xface/*.fap
fi
if [[ $only == *W2* ]]; then
  "$bin" synth -o w2 --count 16 --seed 100 --frames "$w2_frames" >/dev/null
  workload W2 "augment --count 16 --seed 1" "--space=-1:1:4 --time=-1:1:4" "16 --augment-seed 1" \
    w2/*.fap
fi

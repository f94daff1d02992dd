#!/usr/bin/env bash
# Peak RSS of issue 10's run, `augment <the six shared Xface clips> --count 1000000 --format npy`
# (6,000,000 jobs; target <= 1 GiB), on each backend asked. Its arrays (131 GB) do not fit this
# machine's disk, so it runs on a sparse ext4 image of 400 GB mounted through a loop device (root
# only), reads the process's VmHWM every 2 s, and stops it after --seconds: the dataset is
# written as it streams, so memory stops growing once the first chunks are out (the table in
# docs/performance.md, "Peak memory of `augment --format npy`"). The image's real size is what the
# run wrote (a few GB). It reports and never asserts.
#
#   bench/peak_memory.sh [--backend cpu,vulkan] [--seconds 20] [--work DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/facemote
clips=("$root"/../shared/data/fap/xface/*.fap)
backends=cpu,vulkan seconds=20 work=""
while [ $# -gt 0 ]; do
  case $1 in
    --backend) backends=$2; shift ;;
    --seconds) seconds=$2; shift ;;
    --work) work=$2; shift ;;
    --bin) bin=$(realpath "$2"); shift ;;
    *) echo "peak_memory.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$bin" ] || { echo "peak_memory.sh: $bin missing: build it first" >&2; exit 1; }
[ "$(id -u)" = 0 ] || { echo "peak_memory.sh: needs root (it mounts a loop device)" >&2; exit 1; }
work=${work:-$(mktemp -d "$root/build/peak.XXXXXX")}
mkdir -p "$work/mnt"
pid=""
cleanup() {
  [ -n "$pid" ] && kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
  mountpoint -q "$work/mnt" && umount "$work/mnt"
  rm -rf "$work"
}
trap cleanup EXIT
truncate -s 400G "$work/sparse.img"
mkfs.ext4 -q -F -E lazy_itable_init=1,lazy_journal_init=1 "$work/sparse.img"
mount -o loop "$work/sparse.img" "$work/mnt"

kib() { awk -v k="$2" '$1 == k":" { print $2 }' "/proc/$1/status" 2>/dev/null || true; }

echo "peak_memory: $(date -u +%FT%TZ), $bin (tree at $(git -C "$root" rev-parse --short HEAD))," \
  "augment ${#clips[@]} clips --count 1000000 --format npy, ${seconds} s a backend"
for backend in ${backends//,/ }; do
  rm -rf "$work/mnt/out"
  fstrim "$work/mnt"  # the image's blocks of the run before are given back
  before=$(du -m "$work/sparse.img" | cut -f1)
  "$bin" augment "${clips[@]}" --count 1000000 -o "$work/mnt/out" --format npy \
    --backend "$backend" 2>"$work/err" &
  pid=$!
  for ((t = 2; t <= seconds; t += 2)); do
    sleep 2
    kill -0 "$pid" 2>/dev/null || break
    written=$(($(du -m "$work/sparse.img" | cut -f1) - before))
    echo "$backend t=${t}s written ${written} MB, VmRSS $(($(kib "$pid" VmRSS) / 1024)) MiB," \
      "VmHWM $(($(kib "$pid" VmHWM) / 1024)) MiB"
  done
  if ! kill -0 "$pid" 2>/dev/null; then
    cat "$work/err" >&2
    echo "peak_memory.sh: the $backend run ended before ${seconds} s" >&2
    exit 1
  fi
  echo "$backend peak RSS $(($(kib "$pid" VmHWM) / 1024)) MiB after ${seconds} s"
  kill "$pid"
  wait "$pid" 2>/dev/null || true
  pid=""
done

#!/usr/bin/env bash
# The CLI's side of small jobs (docs/vulkan.md, "Pipeline cache"; docs/performance.md, "Small
# jobs"): --verbose says what auto picked and why (the CPU reference for one real clip, Vulkan
# when FACEMOTE_AUTO_MIN_SAMPLES says so); the pipeline cache file appears under
# $XDG_CACHE_HOME/facemote after a Vulkan run and is read, not rewritten, by the next; a corrupt
# one is ignored with the same output; --no-pipeline-cache and FACEMOTE_PIPELINE_CACHE=0 keep
# none; a malformed FACEMOTE_PIPELINE_CACHE or FACEMOTE_AUTO_MIN_SAMPLES is a usage error. And
# --verbose's plan: a NumPy run keeps two chunks in flight, a FAP run of long clips one.
# Usage: pipeline_cache.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
clip="$2/xface/joy.fap"
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
cache="$XDG_CACHE_HOME/facemote"  # common.bash's, inside $tmp

"$bin" apply "$clip" -o "$tmp/auto.fap" --preset free --verbose 2>"$tmp/err" || fail "auto apply"
grep -q "backend auto: cpu: 5508 samples: the cost model gives cpu" "$tmp/err" ||
  fail "auto's choice not said: $(cat "$tmp/err")"
grep -q "vulkan:" "$tmp/err" && fail "auto made Vulkan objects for one clip: $(cat "$tmp/err")"
[ -e "$cache" ] && fail "a CPU run made the cache directory"
"$bin" apply "$clip" -o "$tmp/cpu.fap" --preset free --backend cpu
cmp -s "$tmp/auto.fap" "$tmp/cpu.fap" || fail "auto on one clip is not the CPU reference"

FACEMOTE_AUTO_MIN_SAMPLES=5508 "$bin" apply "$clip" -o "$tmp/vk1.fap" --preset free --verbose \
  2>"$tmp/err" || fail "auto apply on vulkan"
grep -q "backend auto: vulkan: 5508 samples; vulkan from 5508" "$tmp/err" ||
  fail "auto's forced choice not said: $(cat "$tmp/err")"
grep -q "vulkan: instance, device and pipeline cache made in" "$tmp/err" || fail "no setup time"
grep -q "vulkan: created the fused pipeline in" "$tmp/err" || fail "no pipeline time"
grep -q "pipeline cache: wrote $cache/pipelines-" "$tmp/err" || fail "no cache written: $(cat "$tmp/err")"
file=$(ls "$cache"/pipelines-*.bin)
[ "$(ls -A "$cache" | wc -l)" -eq 1 ] || fail "the cache holds more than its file: $(ls -A "$cache")"
before=$(stat -c '%i %Y %s' "$file")
"$bin" apply "$clip" -o "$tmp/vk2.fap" --preset free --backend vulkan --verbose 2>"$tmp/err"
grep -q "pipeline cache: read $file" "$tmp/err" || fail "the cache was not read: $(cat "$tmp/err")"
grep -q "pipeline cache: wrote" "$tmp/err" && fail "an unchanged cache was rewritten"
[ "$(stat -c '%i %Y %s' "$file")" = "$before" ] || fail "the cache file changed"
cmp -s "$tmp/vk1.fap" "$tmp/vk2.fap" || fail "the cached run's output differs"

printf 'not a cache' >"$file"
"$bin" apply "$clip" -o "$tmp/vk3.fap" --preset free --backend vulkan --verbose 2>"$tmp/err" ||
  fail "a corrupt cache failed the run"
grep -q "pipeline cache: ignored $file" "$tmp/err" || fail "corrupt cache: $(cat "$tmp/err")"
cmp -s "$tmp/vk1.fap" "$tmp/vk3.fap" || fail "the output with a corrupt cache differs"

rm -rf "$cache"
"$bin" apply "$clip" -o "$tmp/vk4.fap" --preset free --backend vulkan --no-pipeline-cache
FACEMOTE_PIPELINE_CACHE=0 "$bin" apply "$clip" -o "$tmp/vk5.fap" --preset free --backend vulkan
[ -e "$cache" ] && fail "a cache was kept with the cache off: $(ls -A "$cache")"
cmp -s "$tmp/vk1.fap" "$tmp/vk4.fap" || fail "the output without a cache differs"

# A NumPy run keeps two chunks in flight, each with one set's default budget (32 MiB a binding),
# since its writer has host work to fill lavapipe's idle time with; a FAP run of long clips keeps
# one on lavapipe.
"$bin" synth -o "$tmp/long" --count 1 --frames 40000 >/dev/null
"$bin" augment "$tmp/long"/*.fap --count 12 -o "$tmp/npy" --format npy --backend vulkan \
  --verbose 2>"$tmp/err" || fail "NumPy augment on vulkan"
grep -q "vulkan: [0-9]* chunks of up to 33554432 bytes a binding, 2 in flight" "$tmp/err" ||
  fail "NumPy run's chunks: $(grep chunks "$tmp/err")"
"$bin" augment "$tmp/long"/*.fap --count 12 -o "$tmp/fap" --backend vulkan --verbose 2>"$tmp/err" ||
  fail "FAP augment on vulkan"
grep -q "vulkan: [0-9]* chunks of up to 33554432 bytes a binding, 1 in flight" "$tmp/err" ||
  fail "FAP run's chunks: $(grep chunks "$tmp/err")"

expect_exit 2 "FACEMOTE_PIPELINE_CACHE='yes'; expected 0 (off) or 1 (on)" \
  env FACEMOTE_PIPELINE_CACHE=yes "$bin" apply "$clip" -o "$tmp/x.fap" --backend vulkan
expect_exit 2 "FACEMOTE_AUTO_MIN_SAMPLES='-1'; expected a number of samples" \
  env FACEMOTE_AUTO_MIN_SAMPLES=-1 "$bin" apply "$clip" -o "$tmp/x.fap"
[ -e "$tmp/x.fap" ] && fail "a usage error wrote an output"
echo "pipeline_cache: ok"

#!/usr/bin/env bash
# facemote apply when the Vulkan device fails (docs/vulkan.md, "Faults"): no driver at all, and,
# injected through FACEMOTE_INJECT_FAULT, a failed allocation (retried with smaller chunks: the
# same output; else a clear error), a lost device and a failed pipeline. Each failure exits 1
# naming what failed and leaves nothing in the output's directory; where no device can be made,
# `--backend auto` uses the CPU reference instead, saying why. A device lost in the middle of a sweep: sweep.sh.
# Usage: faults.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
clip="$data/xface/beg.fap"
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"

# Outputs go to $out, which must still be empty after a failure: no output, no temporary file.
out="$tmp/out"
mkdir "$out"
expect_nothing_written() {
  [ -z "$(ls -A "$out")" ] || fail "$1 left files: $(ls -A "$out")"
}

"$bin" apply "$clip" -o "$tmp/vulkan.fap" --preset direct-strong --backend vulkan \
  || fail "uninjected vulkan apply"
"$bin" apply "$clip" -o "$tmp/cpu.fap" --preset direct-strong --backend cpu || fail "cpu apply"

# No Vulkan driver (the loader finds none): --backend vulkan is an error naming the reason;
# auto, made to try Vulkan for this small clip (FACEMOTE_AUTO_MIN_SAMPLES=0), says so and uses
# the CPU reference; `devices` fails; a sweep creates nothing.
no_driver=(env VK_ICD_FILENAMES="$tmp/none.json" VK_DRIVER_FILES="$tmp/none.json")
expect_exit 1 "no Vulkan driver (ICD)" \
  "${no_driver[@]}" "$bin" apply "$clip" -o "$out/x.fap" --preset direct-strong --backend vulkan
expect_nothing_written "apply without a driver"
expect_exit 0 "Vulkan is unavailable (vkCreateInstance: no Vulkan driver.*); using the CPU reference" \
  "${no_driver[@]}" FACEMOTE_AUTO_MIN_SAMPLES=0 "$bin" apply "$clip" -o "$tmp/auto.fap" \
  --preset direct-strong
cmp -s "$tmp/auto.fap" "$tmp/cpu.fap" || fail "auto without a driver is not the CPU reference"
expect_exit 1 "no Vulkan driver (ICD)" "${no_driver[@]}" "$bin" devices
expect_exit 1 "no Vulkan driver (ICD)" \
  "${no_driver[@]}" "$bin" sweep "$clip" -o "$out/sweep" --backend vulkan
expect_nothing_written "sweep without a driver"

# Allocations of 8 KiB or more fail (the model alone is 4 KiB): the backend retries with chunks
# small enough, and the output is the uninjected one, byte for byte. When every allocation
# fails, the error says what.
FACEMOTE_INJECT_FAULT=allocations-fail-from:8192 \
  "$bin" apply "$clip" -o "$tmp/retried.fap" --preset direct-strong --backend vulkan --validate \
  || fail "apply with allocations of 8 KiB failing"
cmp -s "$tmp/retried.fap" "$tmp/vulkan.fap" || fail "smaller chunks changed the output"
expect_exit 1 "cannot allocate the modifier's buffers, even for chunks of .*vkAllocateMemory failed" \
  env FACEMOTE_INJECT_FAULT=allocations-fail-from:1 \
  "$bin" apply "$clip" -o "$out/x.fap" --preset direct-strong --backend vulkan --validate
expect_nothing_written "a failed allocation"

# A device lost during the run.
expect_exit 1 "the Vulkan device .* was lost (VK_ERROR_DEVICE_LOST)" \
  env FACEMOTE_INJECT_FAULT=device-lost-at-submission:1 \
  "$bin" apply "$clip" -o "$out/x.fap" --preset direct-strong --backend vulkan --validate
expect_nothing_written "a lost device"

# A failed pipeline (made on first use: the fused pass, the only one this run needs): an error
# naming it and no output, with auto trying Vulkan too (a failure of the run, not of the device's
# setup). With the second pipeline failing the run needs no second one: the same output.
for backend in vulkan auto; do
  expect_exit 1 "cannot create the modifier's fused pipeline: vkCreateComputePipelines failed" \
    env FACEMOTE_INJECT_FAULT=pipelines-fail-from:1 FACEMOTE_AUTO_MIN_SAMPLES=0 \
    "$bin" apply "$clip" -o "$out/x.fap" --preset direct-strong --backend $backend
  expect_nothing_written "a failed pipeline ($backend)"
done
FACEMOTE_INJECT_FAULT=pipelines-fail-from:2 \
  "$bin" apply "$clip" -o "$tmp/one-pipeline.fap" --preset direct-strong --backend vulkan ||
  fail "a run needing one pipeline failed on the second"
cmp -s "$tmp/one-pipeline.fap" "$tmp/vulkan.fap" || fail "the one-pipeline run differs"

# A malformed FACEMOTE_INJECT_FAULT is a usage error, not silently ignored.
expect_exit 2 "fault injection 'device-lost-at-submission:0'" \
  env FACEMOTE_INJECT_FAULT=device-lost-at-submission:0 \
  "$bin" apply "$clip" -o "$out/x.fap" --preset direct-strong --backend vulkan
expect_nothing_written "a malformed FACEMOTE_INJECT_FAULT"
echo "faults: ok"

#!/usr/bin/env bash
# The prepared check for a machine with a real GPU (docs/performance.md, "Discrete GPUs"): builds
# Release, runs the conformance and fault tests with validation on the chosen device, then the
# modifier benchmark (W1, W2, with and without chunks in flight) and the copy benchmark, and prints
# W1 and W2 in samples/s with their fractions of the device's measured copy bandwidth and of its
# nominal memory bandwidth. Uses only the repository and installed Debian packages (the machine
# reaches nothing outside); about 8 minutes on 16 cores.
#
#   scripts/gpu_check.sh [--device N] [--nominal-gbps G] [--build-dir DIR] [--build-type T]
#                        [--quick]
#
# --device N: the Vulkan device (`facemote devices` lists them; default: the automatic choice,
# a discrete GPU first), for the tests (FACEMOTE_TEST_DEVICE) and the benchmarks.
# --nominal-gbps G: the memory bandwidth in GB/s when scripts/gpu_check_summary.py's table does
# not know the device. --build-dir DIR (build-gpu) and --build-type T (Release): an existing tree
# is reused. --quick: two conformance tests, the in-flight fault test and tiny benchmark sizes,
# to check the script itself (on lavapipe, say). Results and logs go to DIR/gpu_check/. Exit 0
# when every step ran and passed, 1 when one failed, 2 on bad usage or a missing package.
set -euo pipefail
cd "$(dirname "$0")/.."

device="" nominal="" build_dir=build-gpu build_type=Release quick=0
usage() {
  sed -n '/^#   scripts/,/^#  *\[--quick\]/p' "$0" | sed 's/^# *//' >&2
  exit 2
}
while [ $# -gt 0 ]; do
  case "$1" in
    --device) [ $# -ge 2 ] || usage; device=$2; shift 2 ;;
    --nominal-gbps) [ $# -ge 2 ] || usage; nominal=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || usage; build_dir=$2; shift 2 ;;
    --build-type) [ $# -ge 2 ] || usage; build_type=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    *) echo "gpu_check: unknown option '$1'" >&2; usage ;;
  esac
done
[[ -z "$device" || "$device" =~ ^[0-9]+$ ]] || { echo "gpu_check: --device takes an index" >&2; exit 2; }
[[ -z "$nominal" || "$nominal" =~ ^[0-9]+([.][0-9]+)?$ ]] ||
  { echo "gpu_check: --nominal-gbps takes GB/s, e.g. 3350" >&2; exit 2; }

step() { printf '\n== %s (%s)\n' "$1" "$(date -u +%H:%M:%S)"; }

# What the build, the tests and the benchmarks need (a subset of scripts/setup.sh's list).
needed=(cmake g++ pkg-config libvulkan-dev vulkan-validationlayers glslang-tools
  libvulkan-volk-dev libglm-dev googletest libgtest-dev libcli11-dev nlohmann-json3-dev
  libcairo2-dev libxxhash-dev libbenchmark-dev python3)
missingPackages() {
  for p in "${needed[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}
step "packages"
missing=$(missingPackages | tr '\n' ' ')
if [ -n "$missing" ]; then
  echo "missing: $missing; trying scripts/setup.sh (needs a reachable package mirror)"
  timeout 300 scripts/setup.sh >/dev/null 2>&1 || true
  missing=$(missingPackages | tr '\n' ' ')
  if [ -n "$missing" ]; then
    echo "gpu_check: these Debian packages are missing and could not be installed: $missing" >&2
    echo "gpu_check: install them (scripts/setup.sh lists them all) and run again" >&2
    exit 2
  fi
fi
echo "all ${#needed[@]} packages installed"

step "build ($build_type, $build_dir)"
out="$build_dir/gpu_check"
mkdir -p "$out"
generator=()
# An existing tree keeps its generator; a new one gets Ninja when it is there.
if [ ! -f "$build_dir/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="$build_type" >"$out/configure.log" 2>&1 ||
  { tail -20 "$out/configure.log"; echo "gpu_check: configuring failed" >&2; exit 1; }
if ! timeout 360 cmake --build "$build_dir" -j "$(nproc)" --target facemote facemote_vulkan_tests \
  facemote_bench_modifier facemote_bench_copy >"$out/build.log" 2>&1; then
  tail -30 "$out/build.log"
  echo "gpu_check: the build failed or took over 6 minutes ($out/build.log)" >&2
  exit 1
fi
tail -1 "$out/build.log"
dev=()
[ -n "$device" ] && dev=(--device "$device")

step "devices"
"$build_dir/facemote" devices | tee "$out/devices.txt"

step "conformance and faults, validation on"
tests='Conformance|Fault'
[ $quick -eq 1 ] && tests='Conformance.*(ModulationOnly|TailSizes)|FaultInFlight'
test_env=()
[ -n "$device" ] && test_env=(FACEMOTE_TEST_DEVICE="$device")
env "${test_env[@]}" timeout 240 ctest --test-dir "$build_dir" -R "$tests" -j "$(nproc)" \
  --timeout 200 --output-on-failure >"$out/tests.log" 2>&1 && tests_rc=0 || tests_rc=$?
grep -E "tests passed|tests failed|Failed|Timeout" "$out/tests.log" | head -20 || true

bench_args=()
[ $quick -eq 1 ] && bench_args=(--quick)
step "modifier benchmark (W1, W2, CPU reference beside them)"
timeout 300 "$build_dir/bench/facemote_bench_modifier" "${dev[@]}" "${bench_args[@]}" \
  --benchmark_out="$out/modifier.json" --benchmark_out_format=json >"$out/modifier.txt" 2>&1 &&
  modifier_rc=0 || modifier_rc=$?
grep -E "^device|^vulkan backend|^check" "$out/modifier.txt" || true

step "overlap: the Vulkan arm profiled, 1 and 2 chunks in flight"
for n in 1 2; do
  timeout 120 "$build_dir/bench/facemote_bench_modifier" "${dev[@]}" "${bench_args[@]}" --profile \
    --in-flight "$n" --benchmark_filter=vulkan --benchmark_out="$out/inflight$n.json" \
    --benchmark_out_format=json >"$out/inflight$n.txt" 2>&1 || modifier_rc=1
  grep -E "^profile|pack|unpack|fence|hidden" "$out/inflight$n.txt" | sed "s/^/[$n in flight] /"
done

step "copy benchmark"
copy_rc=0
if [ $quick -eq 1 ]; then
  # It checks every size up to 256 MiB before it times any: minutes on a loaded lavapipe. The
  # summary uses the modifier benchmark's own copy instead.
  echo "skipped with --quick"
else
  timeout 150 "$build_dir/bench/facemote_bench_copy" "${dev[@]}" \
    --benchmark_out="$out/copy.json" --benchmark_out_format=json >"$out/copy.txt" 2>&1 ||
    copy_rc=$?
  grep -E "^device|^copy/" "$out/copy.txt" | cut -c1-150 || true
fi

step "summary"
python3 scripts/gpu_check_summary.py --nominal-gbps "${nominal:-0}" "$out" | tee "$out/summary.txt" ||
  summary_rc=1
echo "the benchmarks' output: $out/modifier.txt, $out/copy.txt"
echo "tests rc $tests_rc, modifier bench rc $modifier_rc, copy bench rc $copy_rc (logs: $out)"
[ "$tests_rc" -eq 0 ] && [ "$modifier_rc" -eq 0 ] && [ "$copy_rc" -eq 0 ] && [ -z "${summary_rc:-}" ]

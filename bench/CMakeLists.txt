# Benchmarks measure; they never assert times. Each checks its result once, then times it.
find_package(benchmark REQUIRED)

# What the benchmarks share: flags, workloads' parameter sets, the check against the CPU
# reference, and the device's ceilings (copy shapes, arithmetic peaks: shaders/bench_*.comp).
add_library(facemote_bench_common STATIC bench_common.cpp ceiling.cpp)
target_link_libraries(facemote_bench_common PUBLIC facemote::vulkan
                                            PRIVATE facemote_shaders facemote_warnings)

# build/bench/facemote_bench_ceiling: copy bandwidth in every shape, vkCmdCopyBuffer, memcpy,
# and the arithmetic peaks, in one run.
add_executable(facemote_bench_ceiling ceiling_bench.cpp)
target_link_libraries(facemote_bench_ceiling PRIVATE facemote_bench_common facemote_warnings)

# build/bench/facemote_bench_scaling: time against work (jobs, frames) on both backends, and the
# Vulkan backend's fixed costs, as a CSV that scripts/plot_scaling.py fits and plots.
add_executable(facemote_bench_scaling scaling_bench.cpp)
target_link_libraries(facemote_bench_scaling PRIVATE facemote_bench_common facemote_warnings)

# build/bench/facemote_bench_copy: the streaming-copy ceiling and the CPU memcpy baseline.
add_executable(facemote_bench_copy copy_bench.cpp)
target_link_libraries(facemote_bench_copy PRIVATE facemote::vulkan benchmark::benchmark
                                                  facemote_warnings)

# build/bench/facemote_bench_modifier: CPU reference and Vulkan backend side by side, with the
# copy ceiling, through the library's public headers only.
add_executable(facemote_bench_modifier modifier_bench.cpp)
target_link_libraries(facemote_bench_modifier PRIVATE facemote_bench_common benchmark::benchmark
                                                      facemote_warnings)
target_compile_definitions(facemote_bench_modifier PRIVATE FACEMOTE_SHARED_DATA="${FACEMOTE_SHARED_DATA}")

# build/bench/facemote_bench_read: the FAP reader's bytes per second, beside a strtod pass and a
# memchr pass over the same texts.
add_executable(facemote_bench_read read_bench.cpp)
target_link_libraries(facemote_bench_read PRIVATE facemote::core benchmark::benchmark
                                                  facemote_warnings)
target_compile_definitions(facemote_bench_read PRIVATE FACEMOTE_SHARED_DATA="${FACEMOTE_SHARED_DATA}")

# build/bench/facemote_bench_rows: the NumPy rows of W2-shaped jobs (OutputRows::make), beside a
# memcpy of the same outputs.
add_executable(facemote_bench_rows rows_bench.cpp)
target_link_libraries(facemote_bench_rows PRIVATE facemote::core benchmark::benchmark
                                                  facemote_warnings)

# build/bench/facemote_bench_memory: bytes per frame of reading a clip and of applying to it (CPU
# and Vulkan), as peak RSS growth over frames, each measurement in a fresh process. It reports,
# never asserts.
add_executable(facemote_bench_memory memory_bench.cpp)
target_link_libraries(facemote_bench_memory PRIVATE facemote::vulkan facemote_warnings)

# build/bench/facemote_bench_kernel_rate: the kernel-only rate of a run's jobs, the kernel ceiling
# bench/e2e.sh sets the end-to-end rates against.
add_executable(facemote_bench_kernel_rate kernel_rate.cpp)
target_link_libraries(facemote_bench_kernel_rate PRIVATE facemote::vulkan facemote_warnings)

# build/bench/facemote_bench_preview: `facemote preview -o clip.mp4`'s time, drawing against
# encoding (ffmpeg).
if(FACEMOTE_BUILD_PLOTS)
  add_executable(facemote_bench_preview preview_bench.cpp)
  target_link_libraries(facemote_bench_preview PRIVATE facemote::preview benchmark::benchmark
                                                       facemote_warnings)
endif()

if(FACEMOTE_BUILD_TESTS)
  # Smoke runs, tiny: bench.smoke checks the Vulkan outputs against the CPU reference,
  # bench.memory_smoke that the memory bench works, bench.preview_smoke the video with ffprobe;
  # none asserts a time. No skip code: CI has lavapipe, so a missing Vulkan device fails them.
  add_test(NAME bench.smoke COMMAND facemote_bench_modifier --quick)
  add_test(NAME bench.memory_smoke COMMAND facemote_bench_memory --frames 1000,2000)
  set_tests_properties(bench.smoke PROPERTIES TIMEOUT 300 LABELS bench)
  # bench.ceiling_smoke and bench.scaling_smoke with validation layers on: any message fails them;
  # bench.scaling_plot_smoke plots the smoke CSV (python3-matplotlib, scripts/setup.sh).
  add_test(NAME bench.ceiling_smoke COMMAND facemote_bench_ceiling --quick --validate)
  add_test(NAME bench.scaling_smoke
           COMMAND facemote_bench_scaling --quick --validate --csv scaling_smoke.csv
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME bench.scaling_plot_smoke
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_scaling.py scaling_smoke.csv -o scaling_smoke.png
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench.scaling_smoke PROPERTIES FIXTURES_SETUP scaling_csv)
  set_tests_properties(bench.scaling_plot_smoke PROPERTIES FIXTURES_REQUIRED scaling_csv)
  set_tests_properties(bench.ceiling_smoke bench.scaling_smoke bench.scaling_plot_smoke
                       PROPERTIES TIMEOUT 300 LABELS bench)
  set_tests_properties(bench.memory_smoke PROPERTIES LABELS bench)
  add_test(NAME bench.read_smoke COMMAND facemote_bench_read --benchmark_min_time=0.01)
  set_tests_properties(bench.read_smoke PROPERTIES LABELS "bench;nodevice")
  add_test(NAME bench.rows_smoke COMMAND facemote_bench_rows --benchmark_min_time=0.01)
  set_tests_properties(bench.rows_smoke PROPERTIES LABELS "bench;nodevice")
  # bench/e2e.sh --quick: every workload, format and ceiling once, at tiny sizes.
  add_test(NAME bench.e2e_smoke COMMAND bash ${PROJECT_SOURCE_DIR}/bench/e2e.sh --quick
                                        --bin $<TARGET_FILE:facemote>)
  set_tests_properties(bench.e2e_smoke PROPERTIES TIMEOUT 300 LABELS bench)
  if(FACEMOTE_BUILD_PLOTS)
    add_test(NAME bench.preview_smoke COMMAND facemote_bench_preview --quick)
    set_tests_properties(bench.preview_smoke PROPERTIES TIMEOUT 300 LABELS "bench;nodevice")
  endif()
  if(FACEMOTE_SANITIZE AND TEST bench.preview_smoke)  # cairo's fontconfig caches (tests/lsan.supp)
    set_tests_properties(bench.preview_smoke PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:fast_unwind_on_malloc=0")
  endif()
endif()

# Benchmarks measure; they never assert times. Each checks its result once, then times it.
find_package(benchmark REQUIRED)

# build/bench/facemote_bench_copy: the streaming-copy ceiling and the CPU memcpy baseline.
add_executable(facemote_bench_copy copy_bench.cpp)
target_link_libraries(facemote_bench_copy PRIVATE facemote::vulkan benchmark::benchmark
                                                  facemote_warnings)

# build/bench/facemote_bench_modifier: CPU reference and Vulkan backend side by side, with the
# copy ceiling, through the library's public headers only.
add_executable(facemote_bench_modifier modifier_bench.cpp)
target_link_libraries(facemote_bench_modifier PRIVATE facemote::vulkan benchmark::benchmark
                                                      facemote_warnings)
target_compile_definitions(facemote_bench_modifier PRIVATE FACEMOTE_SHARED_DATA="${FACEMOTE_SHARED_DATA}")
if(FACEMOTE_BUILD_TESTS)
  # bench.smoke runs it tiny: it checks the Vulkan outputs against the CPU reference and times
  # nothing it asserts. No skip code: CI has lavapipe, so a missing Vulkan device fails it.
  add_test(NAME bench.smoke COMMAND facemote_bench_modifier --quick)
  set_tests_properties(bench.smoke PROPERTIES TIMEOUT 300 LABELS bench)
endif()

# Benchmarks measure; they never assert times. Each checks its result once, then times it.
find_package(benchmark REQUIRED)

# build/bench/facemote_bench_copy: the streaming-copy ceiling and the CPU memcpy baseline.
add_executable(facemote_bench_copy copy_bench.cpp)
target_link_libraries(facemote_bench_copy PRIVATE facemote_vulkan benchmark::benchmark)

# build/bench/facemote_bench_modifier: CPU reference and Vulkan backend side by side, with the
# copy ceiling; backends come from the CLI's factory, compiled in. bench.smoke runs it tiny: it
# checks the Vulkan outputs against the CPU reference and times nothing it asserts.
add_executable(facemote_bench_modifier modifier_bench.cpp "${PROJECT_SOURCE_DIR}/cli/backend_choice.cpp")
target_include_directories(facemote_bench_modifier PRIVATE "${PROJECT_SOURCE_DIR}/cli")
target_link_libraries(facemote_bench_modifier PRIVATE facemote_vulkan facemote_core benchmark::benchmark)
target_compile_definitions(facemote_bench_modifier PRIVATE FACEMOTE_SHARED_DATA="${FACEMOTE_SHARED_DATA}")
add_test(NAME bench.smoke COMMAND facemote_bench_modifier --quick)
# No skip code: CI has lavapipe, so a missing Vulkan device fails the smoke run like any test.
set_tests_properties(bench.smoke PROPERTIES TIMEOUT 300)

# build/bench/facemote_bench_memory: bytes per frame of reading a clip and of applying to it (CPU
# and Vulkan), as peak RSS growth over frames, each measurement in a fresh process. It reports,
# never asserts; bench.memory_smoke runs it tiny to check that it works.
add_executable(facemote_bench_memory memory_bench.cpp "${PROJECT_SOURCE_DIR}/cli/backend_choice.cpp")
target_include_directories(facemote_bench_memory PRIVATE "${PROJECT_SOURCE_DIR}/cli")
target_link_libraries(facemote_bench_memory PRIVATE facemote_vulkan facemote_core)
add_test(NAME bench.memory_smoke COMMAND facemote_bench_memory --frames 1000,2000)

# build/bench/facemote_bench_preview: `facemote preview -o clip.mp4`'s time, drawing against
# encoding (ffmpeg). bench.preview_smoke runs it tiny: it checks the video with ffprobe.
add_executable(facemote_bench_preview preview_bench.cpp)
target_link_libraries(facemote_bench_preview PRIVATE facemote_preview benchmark::benchmark)
add_test(NAME bench.preview_smoke COMMAND facemote_bench_preview --quick)
set_tests_properties(bench.preview_smoke PROPERTIES TIMEOUT 300)
if(FACEMOTE_SANITIZE)  # cairo's fontconfig caches live as long as the process (tests/lsan.supp)
  set_tests_properties(bench.preview_smoke PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:fast_unwind_on_malloc=0")
endif()

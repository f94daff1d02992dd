# Benchmarks measure; they never assert times. Each checks its result once, then times it.
find_package(benchmark REQUIRED)

# build/bench/facemote_bench_copy: the streaming-copy ceiling and the CPU memcpy baseline.
add_executable(facemote_bench_copy copy_bench.cpp)
target_link_libraries(facemote_bench_copy PRIVATE facemote_vulkan benchmark::benchmark)

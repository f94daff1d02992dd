# libFuzzer targets (FACEMOTE_FUZZ, clang only: the asan preset, build-asan/). scripts/fuzz.sh
# builds and runs them on their seed corpora; docs/fuzzing.md says what each checks.
# libFuzzer's coverage (-fsanitize=fuzzer-no-link) on the code they run: their own sources and
# facemote_core, all they link. Not on the other libraries, the command or the tests, which took
# 14% more CPU to compile with it (docs/testing.md) and ran its counters in every ASan test.
target_compile_options(facemote_core PRIVATE -fsanitize=fuzzer-no-link)
foreach(target fap_roundtrip json dataset)
  add_executable(facemote_fuzz_${target} ${target}_fuzz.cpp)
  target_compile_options(facemote_fuzz_${target} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_libraries(facemote_fuzz_${target} PRIVATE facemote::core facemote_warnings)
  target_link_options(facemote_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The JSON target starts from the embedded default tables.
target_link_libraries(facemote_fuzz_json PRIVATE facemote_default_tables)

# fuzz.*_seeds: each target runs once on each of its seeds, given as files (libFuzzer then runs
# them and writes nothing), so a seed that breaks a target fails the suite without fuzz.sh.
file(GLOB_RECURSE fap_seeds "${FACEMOTE_SHARED_DATA}/*")
file(GLOB json_seeds "${PROJECT_SOURCE_DIR}/data/tables/*.json")
file(GLOB dataset_seeds "${CMAKE_CURRENT_SOURCE_DIR}/seeds/dataset/*")
add_test(NAME fuzz.fap_roundtrip_seeds COMMAND facemote_fuzz_fap_roundtrip ${fap_seeds})
add_test(NAME fuzz.json_seeds COMMAND facemote_fuzz_json ${json_seeds})
add_test(NAME fuzz.dataset_seeds COMMAND facemote_fuzz_dataset ${dataset_seeds})
set_tests_properties(fuzz.fap_roundtrip_seeds fuzz.json_seeds fuzz.dataset_seeds
                     PROPERTIES LABELS "fuzz;nodevice")

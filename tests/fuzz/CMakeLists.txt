# libFuzzer targets (FACEMOTE_FUZZ, clang only: the fuzz preset, build-fuzz/). scripts/fuzz.sh
# builds and runs them on their seed corpora; docs/fuzzing.md says what each checks.
foreach(target fap_roundtrip json)
  add_executable(facemote_fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(facemote_fuzz_${target} PRIVATE facemote::core facemote_warnings)
  target_link_options(facemote_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The JSON target starts from the embedded default tables.
target_link_libraries(facemote_fuzz_json PRIVATE facemote_default_tables)

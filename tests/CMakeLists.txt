# One GoogleTest binary for core_cpu features, one for the Vulkan backend, and CLI tests that run
# build/facemote as a user does.
include(GoogleTest)
# The interpreter the core tests check outputs with (its numpy reads the .npy files): Debian's,
# which scripts/setup.sh gives python3-numpy, not whichever python3 comes first on PATH.
set(FACEMOTE_PYTHON3 "/usr/bin/python3" CACHE FILEPATH "python3 with numpy, for the core tests")
file(GLOB core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp")
# cli/progress.cpp is the CLI's one piece with unit tests of its own (the CLI is no library).
add_executable(facemote_core_tests ${core_tests} test_data.cpp "${PROJECT_SOURCE_DIR}/cli/progress.cpp")
target_link_libraries(facemote_core_tests PRIVATE facemote_core facemote_plot GTest::gtest_main)
target_compile_definitions(facemote_core_tests PRIVATE
  FACEMOTE_SHARED_DATA="${FACEMOTE_SHARED_DATA}" FACEMOTE_BINARY_DIR="${CMAKE_BINARY_DIR}"
  FACEMOTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" FACEMOTE_PYTHON3="${FACEMOTE_PYTHON3}")
# Under ASan, the core tests (which draw with cairo) suppress fontconfig's process-lifetime caches
# (tests/lsan.supp). Matching a library needs full unwinding on malloc, which can deadlock
# lavapipe's threads in libgcc's unwinder, so the Vulkan tests run without it.
set(lsan_env "")
if(FACEMOTE_SANITIZE)
  set(lsan_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:fast_unwind_on_malloc=0")
endif()
gtest_discover_tests(facemote_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${lsan_env}")

# The face preview (preview/): geometry against the FAP table, drawing, sheets, video via ffmpeg.
file(GLOB preview_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/preview/*_test.cpp")
add_executable(facemote_preview_tests ${preview_tests} test_data.cpp)
target_link_libraries(facemote_preview_tests PRIVATE facemote_preview facemote_default_face GTest::gtest_main)
target_compile_definitions(facemote_preview_tests PRIVATE FACEMOTE_SHARED_DATA="${FACEMOTE_SHARED_DATA}")
gtest_discover_tests(facemote_preview_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${lsan_env}")

file(GLOB vulkan_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/vulkan/*_test.cpp")
if(vulkan_tests)
  add_executable(facemote_vulkan_tests ${vulkan_tests} test_data.cpp)
  target_link_libraries(facemote_vulkan_tests PRIVATE facemote_vulkan facemote_core GTest::gtest_main)
  target_compile_definitions(facemote_vulkan_tests PRIVATE
    FACEMOTE_SHARED_DATA="${FACEMOTE_SHARED_DATA}" FACEMOTE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(facemote_vulkan_tests DISCOVERY_TIMEOUT 120)
endif()

if(FACEMOTE_FUZZ)
  add_subdirectory(fuzz)
endif()

# CLI tests: each tests/cli/*.sh runs build/facemote and checks outputs and exit codes.
file(GLOB cli_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh")
foreach(script ${cli_tests})
  get_filename_component(name "${script}" NAME_WE)
  add_test(NAME cli.${name} COMMAND bash "${script}" "$<TARGET_FILE:facemote>" "${FACEMOTE_SHARED_DATA}")
endforeach()
# The dataset test checks .npy files with numpy through the docs' example loader.
set_tests_properties(cli.dataset PROPERTIES ENVIRONMENT "FACEMOTE_PYTHON3=${FACEMOTE_PYTHON3}")
# Runs of dataset directories: kill-and-resume cycles, shards, a real Slurm (needs root: it
# starts munged, slurmctld and slurmd through scripts/slurm_cluster.sh), progress, corpora.
set_tests_properties(cli.resume PROPERTIES TIMEOUT 240)
set_tests_properties(cli.shards cli.corpus cli.progress PROPERTIES TIMEOUT 120)
set_tests_properties(cli.slurm PROPERTIES TIMEOUT 240 LABELS "root;slurm")
if(FACEMOTE_SANITIZE AND TEST cli.plot)
  set_tests_properties(cli.plot cli.preview PROPERTIES ENVIRONMENT "${lsan_env}")
endif()

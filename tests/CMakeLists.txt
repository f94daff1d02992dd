# One GoogleTest binary for core_cpu features, one for the host layers' device-free logic, one for
# the face preview, one for the Vulkan backend on a device, CLI tests that run build/facemote as a
# user does, a project that uses the installed package, and (asan preset) the fuzz targets' seed
# runs. Labels: core, preview, vulkan, cli, bench, package, fuzz say what a test is about;
# nodevice marks those that need no Vulkan device (ctest --preset cpu runs just them).
find_package(GTest REQUIRED)
include(GoogleTest)

# Gives every test gtest_discover_tests found in `target` the labels that follow (its PROPERTIES
# cannot carry a list): a script ctest reads after the discovered tests.
function(facemote_label_tests target)
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
  file(WRITE "${script}" "if(${target}_TESTS)\n"
             "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${ARGN}\")\n"
             "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
endfunction()

# test_data.cpp: the shared FAP files, read where they are (../shared/data/fap).
add_library(facemote_test_data STATIC test_data.cpp)
target_compile_definitions(facemote_test_data PUBLIC FACEMOTE_SHARED_DATA="${FACEMOTE_SHARED_DATA}")
target_link_libraries(facemote_test_data PUBLIC facemote::core PRIVATE facemote_warnings)

# The interpreter the core tests check outputs with (its numpy reads the .npy files): Debian's,
# which scripts/setup.sh gives python3-numpy, not whichever python3 comes first on PATH.
set(FACEMOTE_PYTHON3 "/usr/bin/python3" CACHE FILEPATH "python3 with numpy, for the core tests")
file(GLOB core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp")
if(NOT FACEMOTE_BUILD_PLOTS)
  list(FILTER core_tests EXCLUDE REGEX "/plot_test\\.cpp$")
endif()
# The CLI's pieces with unit tests of their own (the CLI is no library): the progress line, the
# job runner and the NumPy sink (tests/core/job_runner_test.cpp), and auto's backend choice.
set(core_test_sources ${core_tests} "${PROJECT_SOURCE_DIR}/cli/progress.cpp"
    "${PROJECT_SOURCE_DIR}/cli/job_runner.cpp" "${PROJECT_SOURCE_DIR}/cli/npy_sink.cpp"
    "${PROJECT_SOURCE_DIR}/cli/auto_choice.cpp")
# Those that include nlohmann/json in one unit, and ten to a unit: five units, not seven.
facemote_sources_first(core_test_sources core/dataset_finish_test core/job_runner_test
                       core/json_file_test core/tables_test ../cli/npy_sink)
add_executable(facemote_core_tests ${core_test_sources})
facemote_unity_build(facemote_core_tests BATCH 10)
target_link_libraries(facemote_core_tests PRIVATE facemote::core facemote_test_data
                      facemote_default_tables GTest::gtest_main facemote_warnings
                      $<$<BOOL:${FACEMOTE_BUILD_PLOTS}>:facemote::plot>)
target_compile_definitions(facemote_core_tests PRIVATE
  FACEMOTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FACEMOTE_PYTHON3="${FACEMOTE_PYTHON3}")
# Under ASan, the core tests (which draw with cairo) suppress fontconfig's process-lifetime caches
# (tests/lsan.supp). Matching a library needs full unwinding on malloc, which can deadlock
# lavapipe's threads in libgcc's unwinder, so the Vulkan tests run without it.
set(lsan_env "")
if(FACEMOTE_SANITIZE)
  # tests/keep_loaded.c says why the asan test preset preloads it.
  add_library(facemote_keep_loaded SHARED keep_loaded.c)
  target_compile_options(facemote_keep_loaded PRIVATE -fno-sanitize=all)
  target_link_options(facemote_keep_loaded PRIVATE -fno-sanitize=all)
  set_target_properties(facemote_keep_loaded PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                                        "${CMAKE_CURRENT_BINARY_DIR}")
  set(lsan_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:fast_unwind_on_malloc=0")
endif()
if(lsan_env)
  gtest_discover_tests(facemote_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${lsan_env}")
else()
  gtest_discover_tests(facemote_core_tests DISCOVERY_TIMEOUT 60)
endif()
facemote_label_tests(facemote_core_tests core nodevice)

# The host layers' logic that needs no device (planning, routes, group counts).
file(GLOB host_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/host/*_test.cpp")
add_executable(facemote_host_tests ${host_tests})
facemote_unity_build(facemote_host_tests)
target_link_libraries(facemote_host_tests PRIVATE facemote::vulkan facemote_test_data
                                                  GTest::gtest_main facemote_warnings)
gtest_discover_tests(facemote_host_tests DISCOVERY_TIMEOUT 60)
facemote_label_tests(facemote_host_tests vulkan nodevice)

# The face preview (preview/): geometry against the FAP table, drawing, sheets, video via ffmpeg.
if(FACEMOTE_BUILD_PLOTS)
  file(GLOB preview_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/preview/*_test.cpp")
  add_executable(facemote_preview_tests ${preview_tests})
  facemote_unity_build(facemote_preview_tests)
  target_link_libraries(facemote_preview_tests PRIVATE facemote::preview facemote_test_data
                        facemote_default_face GTest::gtest_main facemote_warnings)
  if(lsan_env)
    gtest_discover_tests(facemote_preview_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "${lsan_env}")
  else()
    gtest_discover_tests(facemote_preview_tests DISCOVERY_TIMEOUT 60)
  endif()
  facemote_label_tests(facemote_preview_tests preview nodevice)
endif()

file(GLOB vulkan_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/vulkan/*_test.cpp")
add_executable(facemote_vulkan_tests ${vulkan_tests})
facemote_unity_build(facemote_vulkan_tests)
target_link_libraries(facemote_vulkan_tests PRIVATE facemote::vulkan facemote_test_data
                                                    GTest::gtest_main facemote_warnings)
if(FACEMOTE_SANITIZE)
  # Lighter under ASan, every path still run (the release pass runs it whole): 3 chunks in flight
  # against 1 but not 2 as well in OutputAndOrderDoNotDependOnChunksInFlight, the ASan suite's
  # longest tests (2 x 57-61 s of 452 s; docs/testing.md).
  gtest_discover_tests(facemote_vulkan_tests DISCOVERY_TIMEOUT 120
                       PROPERTIES ENVIRONMENT "BATCHING_IN_FLIGHT=3")
else()
  gtest_discover_tests(facemote_vulkan_tests DISCOVERY_TIMEOUT 120)
endif()
facemote_label_tests(facemote_vulkan_tests vulkan)

if(FACEMOTE_FUZZ)
  add_subdirectory(fuzz)
endif()

# CLI tests: each tests/cli/*.sh runs build/facemote and checks outputs and exit codes.
if(FACEMOTE_BUILD_CLI)
  file(GLOB cli_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh")
  foreach(script ${cli_tests})
    get_filename_component(name "${script}" NAME_WE)
    add_test(NAME cli.${name}
             COMMAND bash "${script}" "$<TARGET_FILE:facemote>" "${FACEMOTE_SHARED_DATA}")
    set_tests_properties(cli.${name} PROPERTIES LABELS cli)
  endforeach()
  # The dataset test checks .npy files with numpy through the docs' example loader.
  set_tests_properties(cli.dataset PROPERTIES ENVIRONMENT "FACEMOTE_PYTHON3=${FACEMOTE_PYTHON3}")
  # Runs of dataset directories: kill-and-resume cycles, shards, a real Slurm (needs root: it
  # starts munged, slurmctld and slurmd through scripts/slurm_cluster.sh), progress, corpora.
  set_tests_properties(cli.resume PROPERTIES TIMEOUT 240)
  set_tests_properties(cli.shards cli.corpus cli.progress PROPERTIES TIMEOUT 120)
  set_tests_properties(cli.slurm PROPERTIES TIMEOUT 240 LABELS "cli;root;slurm")
  if(FACEMOTE_SANITIZE)  # the commands that draw with cairo
    set_tests_properties(cli.plot cli.preview cli.usability PROPERTIES ENVIRONMENT "${lsan_env}")
    # Lighter under ASan, every code path still run (the release pass runs them whole): 6 kills
    # per format instead of 24 (2 while resumes check, the rest anywhere); a 10 x 10 grid of thread
    # counts (600 jobs, 3 batches) instead of 20 x 20 (2,400, 9). docs/testing.md has their times.
    set_tests_properties(cli.resume PROPERTIES ENVIRONMENT "RESUME_KILLS=6")
    set_tests_properties(cli.threads PROPERTIES ENVIRONMENT "THREADS_STEPS=10")
  endif()
  # The longest tests first (seconds under ASan): a fresh clone has no ctest timing data to order
  # them by, and one started last keeps a core busy after the others have finished.
  set_tests_properties(cli.resume PROPERTIES COST 60)
  set_tests_properties(cli.threads cli.full_disk PROPERTIES COST 30)
  set_tests_properties(cli.slurm cli.shards cli.preview cli.dataset cli.bounds cli.sweep
                       PROPERTIES COST 12)
endif()

add_subdirectory(package)

cmake_minimum_required(VERSION 3.25)
project(facemote VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# What to build besides the libraries: everything when facemote is the project being built, only
# the libraries when another project adds it with add_subdirectory or FetchContent.
option(FACEMOTE_BUILD_TESTS "Build the tests (GoogleTest, CLI scripts, the package test)" ${PROJECT_IS_TOP_LEVEL})
option(FACEMOTE_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(FACEMOTE_BUILD_CLI "Build the facemote command" ${PROJECT_IS_TOP_LEVEL})
option(FACEMOTE_BUILD_PLOTS "Build the channel plots and the face preview (cairo); the command needs them" ${PROJECT_IS_TOP_LEVEL})
option(FACEMOTE_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(FACEMOTE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FACEMOTE_FUZZ "Build the libFuzzer targets (clang only; scripts/fuzz.sh)" OFF)
option(FACEMOTE_UNITY_BUILD "Compile the command's and the tests' sources in batches (docs/testing.md)" ON)
if(FACEMOTE_BUILD_CLI AND NOT FACEMOTE_BUILD_PLOTS)
  message(FATAL_ERROR "FACEMOTE_BUILD_CLI needs FACEMOTE_BUILD_PLOTS (facemote plot, preview)")
endif()

# Our warning flags, linked PRIVATE into each of our targets: third-party code (volk.c) and
# projects that use facemote do not get them.
add_library(facemote_warnings INTERFACE)
target_compile_options(facemote_warnings INTERFACE -Wall -Wextra -Wpedantic
                                                   $<$<BOOL:${FACEMOTE_WERROR}>:-Werror>)
if(FACEMOTE_SANITIZE)
  # Global: every object, tests and their libraries included, must be instrumented alike.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FACEMOTE_FUZZ)
  # libFuzzer targets in tests/fuzz, everything instrumented for the sanitizers (the asan preset:
  # one clang build runs the whole suite under ASan + UBSan and the fuzzers); libFuzzer's coverage
  # only where the fuzzers run, tests/fuzz/CMakeLists.txt.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FACEMOTE_FUZZ needs clang's libFuzzer: configure with --preset asan")
  endif()
  if(NOT FACEMOTE_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

# facemote_unity_build(TARGET [BATCH N]): compiles TARGET's sources N (default 8) to a translation
# unit, in the order of its source list. The command's and the tests' sources include CLI11,
# nlohmann/json or GoogleTest, whose inline code every unit compiles again; batched, seven of the
# command's sources took 27 s of CPU against 15-27 s each alone (docs/testing.md). The files of
# one target must not define the same internal names (rename one, or share it in a header).
function(facemote_unity_build target)
  cmake_parse_arguments(PARSE_ARGV 1 unity "" "BATCH" "")
  if(NOT unity_BATCH)
    set(unity_BATCH 8)
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${FACEMOTE_UNITY_BUILD}
                                             UNITY_BUILD_BATCH_SIZE ${unity_BATCH})
endfunction()

# facemote_sources_first(LIST NAME...): moves the sources NAME.cpp (paths from the current
# directory) to the front of LIST, so that batching puts them in one unit: those that include
# nlohmann/json, whose templates each unit that includes it compiles again.
function(facemote_sources_first list)
  set(first "")
  foreach(name IN LISTS ARGN)
    get_filename_component(path "${name}.cpp" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND first "${path}")
  endforeach()
  set(sources ${${list}})
  list(REMOVE_ITEM sources ${first})
  set(${list} ${first} ${sources} PARENT_SCOPE)
endfunction()

# Shared test data lives beside the checkout (../shared); tests read it there, never a copy.
set(FACEMOTE_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data/fap" CACHE PATH "Shared FAP test data")

# The libraries' dependencies. GLM is not one of the modifier's: the host's arithmetic is scalar
# (per channel, in double where it matters, as the reference does); vectors live in the shaders'
# GLSL, and in the face preview's drawing (found below with cairo).
find_package(nlohmann_json REQUIRED)
find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_package(PkgConfig REQUIRED)
# volk, the Vulkan meta-loader, is shipped as source (Debian libvulkan-volk-dev): volk.c is
# compiled into facemote_vk.
find_path(VOLK_INCLUDE_DIR volk.h DOC "Directory with volk.h")
find_file(VOLK_SOURCE volk.c HINTS "${VOLK_INCLUDE_DIR}" DOC "volk.c, compiled into facemote_vk")
if(NOT VOLK_INCLUDE_DIR OR NOT VOLK_SOURCE)
  message(FATAL_ERROR "volk.h and volk.c not found: install libvulkan-volk-dev, or set "
                      "VOLK_INCLUDE_DIR and VOLK_SOURCE")
endif()

include(cmake/embed.cmake)
if(FACEMOTE_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(data/tables)
add_subdirectory(core_cpu)
add_subdirectory(shaders)
add_subdirectory(host)
if(FACEMOTE_BUILD_PLOTS)
  # cairo draws the channel plots and the face preview; GLM is the preview's vector math.
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  find_package(glm REQUIRED)
  add_subdirectory(data/face)
  add_subdirectory(plot)
  add_subdirectory(preview)
endif()
if(FACEMOTE_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(FACEMOTE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FACEMOTE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/install.cmake)

find_package(CLI11 REQUIRED)
# XXH3-128 content hashes in facemote sweep's manifest (Debian libxxhash-dev).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(facemote ${cli_sources})
# Two units, not four: each compiles CLI11 and nlohmann/json once more (docs/testing.md).
facemote_unity_build(facemote BATCH 14)
target_link_libraries(facemote PRIVATE facemote::core facemote::plot facemote::preview
                                       facemote::vulkan CLI11::CLI11 PkgConfig::XXHASH
                                       facemote_warnings)
# The binary is build/facemote, as the README says.
set_target_properties(facemote PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
# The version and git commit that --version, dataset.json and provenance.json name
# (cmake/build_commit.cmake), checked at every build.
set(build_commit_header "${PROJECT_BINARY_DIR}/generated/build_commit.h")
add_custom_target(facemote_build_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${build_commit_header}
          -DVERSION=${PROJECT_VERSION} -P "${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake"
  BYPRODUCTS "${build_commit_header}"
  VERBATIM)
add_dependencies(facemote facemote_build_commit)
target_include_directories(facemote PRIVATE "${PROJECT_BINARY_DIR}/generated")

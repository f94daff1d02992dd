find_package(CLI11 REQUIRED)
# XXH3-128 content hashes in facemote sweep's manifest (Debian libxxhash-dev).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(facemote ${cli_sources})
target_link_libraries(facemote PRIVATE facemote::core facemote::plot facemote::preview
                                       facemote::vulkan CLI11::CLI11 PkgConfig::XXHASH
                                       facemote_warnings)
# The binary is build/facemote, as the README says.
set_target_properties(facemote PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
# `facemote --version`: the project's version and the commit it was configured from (a
# "-dirty" suffix when the work tree had changes then), baked in at configure time.
execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE facemote_commit OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE commit_failed ERROR_QUIET)
if(commit_failed)
  set(facemote_commit "unknown")
else()
  execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" diff-index --quiet HEAD --
                  RESULT_VARIABLE tree_dirty ERROR_QUIET)
  if(tree_dirty)
    string(APPEND facemote_commit "-dirty")
  endif()
endif()
set_source_files_properties(main.cpp PROPERTIES COMPILE_DEFINITIONS
  "FACEMOTE_VERSION=\"${PROJECT_VERSION}\";FACEMOTE_COMMIT=\"${facemote_commit}\"")

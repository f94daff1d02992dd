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

# The definition of the product: FAP model, FAP I/O, the scalar reference modifier. No Vulkan.
file(GLOB core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_core STATIC ${core_sources})
# New code names headers by their path from the repository root ("core_cpu/clip.h"); the
# folder itself stays on the path until every include is qualified (issue 9).
target_include_directories(facemote_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
target_link_libraries(facemote_core PUBLIC nlohmann_json::nlohmann_json facemote_default_tables)
# XXH3-128 content hashes of outputs (Debian libxxhash-dev): manifests, resume, finish.
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
target_link_libraries(facemote_core PUBLIC PkgConfig::XXHASH)

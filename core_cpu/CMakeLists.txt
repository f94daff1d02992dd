# The definition of the product: FAP model, FAP I/O, the scalar reference modifier. No Vulkan.
file(GLOB core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
facemote_sources_first(core_sources dataset_finish json_file manifest_reader npy_staging ranges
                       run_identity tables)
add_library(facemote_core STATIC ${core_sources})
facemote_unity_build(facemote_core)
add_library(facemote::core ALIAS facemote_core)
set_target_properties(facemote_core PROPERTIES EXPORT_NAME core)
# Includes name their path from the repository root ("core_cpu/clip.h"), here and installed.
target_include_directories(facemote_core PUBLIC "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>")
target_compile_features(facemote_core PUBLIC cxx_std_20)
# `#pragma omp simd` on the hot loops GCC's -O2 cost model leaves scalar; no OpenMP runtime. The
# sanitizer build (clang, -O1) does not vectorize them and need not say so.
target_compile_options(facemote_core PRIVATE -fopenmp-simd
                                             $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)
# XXH3-128 content hashes of outputs (Debian libxxhash-dev): manifests, resume, finish. An
# installed consumer links the system's libxxhash by name.
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
target_link_libraries(facemote_core
  PUBLIC nlohmann_json::nlohmann_json
         "$<BUILD_INTERFACE:PkgConfig::XXHASH>" "$<INSTALL_INTERFACE:xxhash>"
  PRIVATE $<BUILD_INTERFACE:facemote_default_tables> $<BUILD_INTERFACE:facemote_warnings>)

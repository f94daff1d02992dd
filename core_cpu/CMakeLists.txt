# The definition of the product: FAP model, FAP I/O, the scalar reference modifier. No Vulkan.
file(GLOB core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_core STATIC ${core_sources})
target_include_directories(facemote_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(facemote_core PUBLIC nlohmann_json::nlohmann_json facemote_default_tables)

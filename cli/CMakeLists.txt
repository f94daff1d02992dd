file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(facemote ${cli_sources})
target_link_libraries(facemote PRIVATE facemote_core facemote_plot facemote_preview facemote_vulkan CLI11::CLI11)
# The binary is build/facemote, as the README says.
set_target_properties(facemote PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")

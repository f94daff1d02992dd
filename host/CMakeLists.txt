# The modifier engine on the generic Vulkan layer (host/vk/): planner, chunk I/O and buffers, the
# modifier's kernels and the backend.
file(GLOB host_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_vulkan STATIC ${host_sources})
target_link_libraries(facemote_vulkan PUBLIC facemote_vk facemote_core facemote_shaders glm::glm)
add_subdirectory(vk)

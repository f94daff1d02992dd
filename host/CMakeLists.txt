# The modifier engine on the generic Vulkan layer (host/vk/): planner, chunk I/O and buffers, the
# modifier's kernels and the backend. Public headers: vulkan_backend.h, vulkan_options.h and
# copy_kernel.h (cmake/install.cmake); the rest is internal to it.
file(GLOB host_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_vulkan STATIC ${host_sources})
facemote_unity_build(facemote_vulkan)
add_library(facemote::vulkan ALIAS facemote_vulkan)
set_target_properties(facemote_vulkan PROPERTIES EXPORT_NAME vulkan)
target_link_libraries(facemote_vulkan
  PUBLIC facemote_vk facemote_core
  PRIVATE $<BUILD_INTERFACE:facemote_shaders> $<BUILD_INTERFACE:facemote_warnings>)
add_subdirectory(vk)

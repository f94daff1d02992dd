# The Vulkan backend: one Vulkan object per .h/.cpp pair, and the batch runner on top.
file(GLOB host_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_vulkan STATIC ${host_sources} /usr/include/volk.c)
target_include_directories(facemote_vulkan PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(facemote_vulkan PUBLIC VK_NO_PROTOTYPES)
target_link_libraries(facemote_vulkan PUBLIC facemote_core facemote_shaders Vulkan::Headers glm::glm ${CMAKE_DL_LIBS})
# volk.c is third-party C: keep our warning flags off it.
set_source_files_properties(/usr/include/volk.c PROPERTIES COMPILE_OPTIONS "-w")

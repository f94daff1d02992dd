# The generic Vulkan layer: one Vulkan object per .h/.cpp pair, no knowledge of FAPs or Effort.
file(GLOB vk_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_vk STATIC ${vk_sources} /usr/include/volk.c)
target_include_directories(facemote_vk PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(facemote_vk PUBLIC VK_NO_PROTOTYPES)
target_link_libraries(facemote_vk PUBLIC Vulkan::Headers ${CMAKE_DL_LIBS})
# volk.c is third-party C: keep our warning flags off it.
set_source_files_properties(/usr/include/volk.c PROPERTIES COMPILE_OPTIONS "-w")

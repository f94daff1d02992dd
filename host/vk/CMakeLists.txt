# The generic Vulkan layer: one Vulkan object per .h/.cpp pair, no knowledge of FAPs or Effort.
file(GLOB vk_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_vk STATIC ${vk_sources} "${VOLK_SOURCE}")
facemote_unity_build(facemote_vk)
add_library(facemote::vk ALIAS facemote_vk)
set_target_properties(facemote_vk PROPERTIES EXPORT_NAME vk)
target_include_directories(facemote_vk PUBLIC "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>")
target_include_directories(facemote_vk SYSTEM PUBLIC "$<BUILD_INTERFACE:${VOLK_INCLUDE_DIR}>")
target_compile_features(facemote_vk PUBLIC cxx_std_20)
# volk loads every entry point at run time; Vulkan's own prototypes would clash with its pointers.
target_compile_definitions(facemote_vk PUBLIC VK_NO_PROTOTYPES)
target_link_libraries(facemote_vk
  PUBLIC Vulkan::Headers ${CMAKE_DL_LIBS}
  PRIVATE $<BUILD_INTERFACE:facemote_warnings>)
# volk.c is third-party C: none of our warnings on it.
set_source_files_properties("${VOLK_SOURCE}" PROPERTIES COMPILE_OPTIONS "-w"
                                                   SKIP_UNITY_BUILD_INCLUSION ON)

# Every shaders/*.comp is compiled at build time to SPIR-V, embedded as a uint32_t array in a
# generated header shaders/<name>_spv.h (array kNameSpv, e.g. copy.comp -> kCopySpv). No .spv is committed.
file(GLOB comp_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.comp")
file(GLOB glsl_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.h" "${CMAKE_CURRENT_SOURCE_DIR}/*.glsl")
set(spv_dir "${PROJECT_BINARY_DIR}/generated/shaders")
set(spv_headers)
foreach(src ${comp_sources})
  get_filename_component(stem "${src}" NAME_WE)
  string(REPLACE "_" ";" parts "${stem}")
  set(camel "")
  foreach(p ${parts})
    string(SUBSTRING "${p}" 0 1 first)
    string(TOUPPER "${first}" first)
    string(SUBSTRING "${p}" 1 -1 rest)
    string(APPEND camel "${first}${rest}")
  endforeach()
  set(out "${spv_dir}/${stem}_spv.h")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${spv_dir}"
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -I${CMAKE_CURRENT_SOURCE_DIR}
            --vn k${camel}Spv -o "${out}" "${src}"
    DEPENDS "${src}" ${glsl_headers}
    COMMENT "glslangValidator ${stem}.comp"
    VERBATIM)
  list(APPEND spv_headers "${out}")
endforeach()
add_custom_target(facemote_shaders_gen DEPENDS ${spv_headers})
add_library(facemote_shaders INTERFACE)
add_dependencies(facemote_shaders facemote_shaders_gen)
target_include_directories(facemote_shaders INTERFACE "${PROJECT_BINARY_DIR}/generated")

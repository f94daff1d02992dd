# The default modifier tables, embedded into the binary as text; users replace them with --tables.
set(gen "${PROJECT_BINARY_DIR}/generated/data/tables")
set(headers)
foreach(table primary secondary constants)
  facemote_embed_text("${gen}/default_${table}_json.h" "kDefault_${table}_json"
                      "${CMAKE_CURRENT_SOURCE_DIR}/${table}.json")
  list(APPEND headers "${gen}/default_${table}_json.h")
endforeach()
add_custom_target(facemote_default_tables_gen DEPENDS ${headers})
add_library(facemote_default_tables INTERFACE)
add_dependencies(facemote_default_tables facemote_default_tables_gen)
target_include_directories(facemote_default_tables INTERFACE "${PROJECT_BINARY_DIR}/generated")

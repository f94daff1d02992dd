# The default face model of `facemote preview`, embedded into the binary as text; users replace it
# with --face FILE (docs/preview.md). Included as "data/face/default_face_json.h".
set(gen "${PROJECT_BINARY_DIR}/generated/data/face")
facemote_embed_text("${gen}/default_face_json.h" "kDefaultFaceJson"
                    "${CMAKE_CURRENT_SOURCE_DIR}/default_face.json")
add_custom_target(facemote_default_face_gen DEPENDS "${gen}/default_face_json.h")
add_library(facemote_default_face INTERFACE)
add_dependencies(facemote_default_face facemote_default_face_gen)
target_include_directories(facemote_default_face INTERFACE "${PROJECT_BINARY_DIR}/generated")

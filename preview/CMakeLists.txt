# `facemote preview`: FAP clips drawn as a face (cairo), as contact sheets and, through Debian's
# ffmpeg program, as video. docs/preview.md.
file(GLOB preview_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
facemote_sources_first(preview_sources face_model sweep_rows)
add_library(facemote_preview STATIC ${preview_sources})
facemote_unity_build(facemote_preview)
add_library(facemote::preview ALIAS facemote_preview)
target_link_libraries(facemote_preview PUBLIC facemote::core facemote::plot PkgConfig::CAIRO glm::glm
                      PRIVATE facemote_default_face facemote_warnings)

# Channel-over-time plots (SVG/PNG) with cairo, for `facemote plot` and the docs; its cairo
# handles and text (cairo_output.h) are the face preview's too.
file(GLOB plot_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_plot STATIC ${plot_sources})
facemote_unity_build(facemote_plot)
add_library(facemote::plot ALIAS facemote_plot)
target_link_libraries(facemote_plot PUBLIC facemote::core PkgConfig::CAIRO PRIVATE facemote_warnings)

# Channel-over-time plots (SVG/PNG) with cairo, for `facemote plot` and the docs.
file(GLOB plot_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facemote_plot STATIC ${plot_sources})
target_link_libraries(facemote_plot PUBLIC facemote::core PkgConfig::CAIRO PRIVATE facemote_warnings)

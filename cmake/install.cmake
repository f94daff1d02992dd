# install() and an exported package, so that another project can
#   find_package(facemote REQUIRED)
#   target_link_libraries(app PRIVATE facemote::vulkan)   # or facemote::core alone
# Headers go to include/facemote/ with the paths they have here ("core_cpu/batch.h",
# "host/vulkan_backend.h"), so code includes them the same way in the tree and out of it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FACEMOTE_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/facemote")
set(FACEMOTE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/facemote")

install(TARGETS facemote_core facemote_vk facemote_vulkan
        EXPORT facemoteTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        INCLUDES DESTINATION "${FACEMOTE_INSTALL_INCLUDEDIR}")
# The public headers: the definition, the generic Vulkan layer, the backend and its options (the
# engine's other headers stay internal), and the copy kernel's push constants.
install(DIRECTORY core_cpu/ DESTINATION "${FACEMOTE_INSTALL_INCLUDEDIR}/core_cpu"
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY host/vk/ DESTINATION "${FACEMOTE_INSTALL_INCLUDEDIR}/host/vk"
        FILES_MATCHING PATTERN "*.h")
install(FILES host/vulkan_backend.h host/vulkan_options.h host/copy_kernel.h
        DESTINATION "${FACEMOTE_INSTALL_INCLUDEDIR}/host")
install(FILES shaders/copy.h DESTINATION "${FACEMOTE_INSTALL_INCLUDEDIR}/shaders")
if(FACEMOTE_BUILD_CLI)
  install(TARGETS facemote RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()

install(EXPORT facemoteTargets NAMESPACE facemote:: DESTINATION "${FACEMOTE_INSTALL_CMAKEDIR}")
configure_package_config_file(cmake/facemoteConfig.cmake.in
                              "${PROJECT_BINARY_DIR}/facemoteConfig.cmake"
                              INSTALL_DESTINATION "${FACEMOTE_INSTALL_CMAKEDIR}")
# 0.x: a new minor version may change the interface.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/facemoteConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/facemoteConfig.cmake"
              "${PROJECT_BINARY_DIR}/facemoteConfigVersion.cmake"
        DESTINATION "${FACEMOTE_INSTALL_CMAKEDIR}")

# `cmake --install` (issue 11): the libraries and their headers (cbfnav_add_library), the apps
# (cbfnav_install_app), the plot scripts and default configs under share/cbfnav, and a package
# config so that find_package(cbfnav CONFIG REQUIRED) gives cbfnav::frames, cbfnav::config,
# cbfnav::solvers, cbfnav::core, cbfnav::estimation and cbfnav::sim with their dependencies found.
include(CMakePackageConfigHelpers)

set(CBFNAV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cbfnav)
install(EXPORT cbfnavTargets NAMESPACE cbfnav:: DESTINATION ${CBFNAV_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/cbfnavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cbfnavConfig.cmake
  INSTALL_DESTINATION ${CBFNAV_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cbfnavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cbfnavConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cbfnavConfigVersion.cmake
        DESTINATION ${CBFNAV_INSTALL_CMAKEDIR})

# What the apps read at run time, found relative to their own location (apps/cbfnav/data_dir.h).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cbfnav/configs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cbfnav/scripts
        FILES_MATCHING PATTERN "*.py" PATTERN "*.sh" PATTERN "*.sbatch")

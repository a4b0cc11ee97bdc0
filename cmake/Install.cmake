# `cmake --install BUILD [--prefix P]`: the command-line tool (bin/uavrelay), the public headers
# (include/uavrelay/), the static library and a CMake package, so that another project does
#   find_package(uavrelay)  +  target_link_libraries(x PRIVATE uavrelay::uavrelay)
# (the Python package is installed by python/CMakeLists.txt). tests/install_tree.cmake builds
# the README's example against an installed tree.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(UAVRELAY_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/uavrelay)

install(TARGETS uavrelay EXPORT uavrelayTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS uavrelay_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/uavrelay DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(EXPORT uavrelayTargets NAMESPACE uavrelay:: DESTINATION ${UAVRELAY_CMAKE_INSTALL_DIR})

configure_package_config_file(cmake/uavrelayConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/uavrelayConfig.cmake
                              INSTALL_DESTINATION ${UAVRELAY_CMAKE_INSTALL_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uavrelayConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uavrelayConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/uavrelayConfigVersion.cmake
              cmake/uavrelayLinkDependencies.cmake
        DESTINATION ${UAVRELAY_CMAKE_INSTALL_DIR})

# `cmake --install build --prefix P`: the library, its headers, the command-line tool and the
# CMake package (find_package(eisp CONFIG) -> eisp::eisp), SPEC §8. Render (pictures from traces)
# is a part of the tool, not of the package.
include(CMakePackageConfigHelpers)

install(TARGETS eisp EXPORT eispTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/eisp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN render EXCLUDE)
install(TARGETS eisp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(EISP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/eisp)
install(EXPORT eispTargets NAMESPACE eisp:: DESTINATION ${EISP_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/eispConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/eispConfig.cmake INSTALL_DESTINATION ${EISP_CMAKE_DIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/eispConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/eispConfig.cmake ${PROJECT_BINARY_DIR}/eispConfigVersion.cmake
        DESTINATION ${EISP_CMAKE_DIR})

include(CMakePackageConfigHelpers)

install(TARGETS droidlet droidlet_testing EXPORT droidletTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/droidlet/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/droidlet/core)
if(TARGET droidlet_cli)
  install(TARGETS droidlet_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

set(DROIDLET_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/droidlet)
install(EXPORT droidletTargets NAMESPACE droidlet:: DESTINATION ${DROIDLET_CMAKE_DIR})
export(EXPORT droidletTargets NAMESPACE droidlet:: FILE ${PROJECT_BINARY_DIR}/droidletTargets.cmake)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/droidletConfig.cmake.in
  ${PROJECT_BINARY_DIR}/droidletConfig.cmake INSTALL_DESTINATION ${DROIDLET_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/droidletConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/droidletConfig.cmake ${PROJECT_BINARY_DIR}/droidletConfigVersion.cmake
        DESTINATION ${DROIDLET_CMAKE_DIR})

configure_file(${PROJECT_SOURCE_DIR}/cmake/droidlet.pc.in ${PROJECT_BINARY_DIR}/droidlet.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/droidlet.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# `cmake --install` puts headers, the library and a relocatable CMake package under the prefix, so
# that find_package(backsub CONFIG REQUIRED) + target_link_libraries(app backsub::backsub) works.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(BACKSUB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/backsub)
install(TARGETS backsub backsub_generated EXPORT backsubTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime/include/ ${PROJECT_SOURCE_DIR}/generated/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT backsubTargets NAMESPACE backsub:: DESTINATION ${BACKSUB_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/backsubConfig.cmake.in
  ${PROJECT_BINARY_DIR}/backsubConfig.cmake INSTALL_DESTINATION ${BACKSUB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/backsubConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/backsubConfig.cmake ${PROJECT_BINARY_DIR}/backsubConfigVersion.cmake
  DESTINATION ${BACKSUB_CMAKE_DIR})
if(TARGET backsub_cli)
  install(TARGETS backsub_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

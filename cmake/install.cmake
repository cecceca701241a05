# `cmake --install` puts the `cuv` tool, the core libraries with their headers and an exported
# CMake package in place:
#   find_package(cuvtrack 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE cuvtrack::geometry cuvtrack::robot)
# Headers go to <prefix>/include/cuvtrack and keep their repository paths
# (#include "core/geometry/cuv_cell.h"). examples/consumer is the project CI builds against it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CUVTRACK_INSTALLED_LIBRARIES geometry messages agent phd phd_agent control metrics oracle robot)
set(installed)
foreach(name IN LISTS CUVTRACK_INSTALLED_LIBRARIES)
  set_target_properties(cuvtrack_${name} PROPERTIES EXPORT_NAME ${name})
  list(APPEND installed cuvtrack_${name})
endforeach()
# Linked PRIVATE by every library, so a static library's export names it (link only, no flags).
set_target_properties(cuvtrack_warnings PROPERTIES EXPORT_NAME warnings)

set(CUVTRACK_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/cuvtrack)
set(CUVTRACK_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cuvtrack)
install(TARGETS ${installed} cuvtrack_warnings EXPORT cuvtrackTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CUVTRACK_INSTALL_INCLUDEDIR})
install(TARGETS cuv RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY core/ DESTINATION ${CUVTRACK_INSTALL_INCLUDEDIR}/core
        FILES_MATCHING PATTERN "*.h" PATTERN "test" EXCLUDE PATTERN "bench" EXCLUDE
        PATTERN "exact_cuv.h" EXCLUDE)  # the exact oracle (CGAL) is not an installed library
install(EXPORT cuvtrackTargets NAMESPACE cuvtrack:: DESTINATION ${CUVTRACK_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/cuvtrackConfig.cmake.in ${PROJECT_BINARY_DIR}/cuvtrackConfig.cmake
                              INSTALL_DESTINATION ${CUVTRACK_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cuvtrackConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cuvtrackConfig.cmake ${PROJECT_BINARY_DIR}/cuvtrackConfigVersion.cmake
        DESTINATION ${CUVTRACK_INSTALL_CMAKEDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The README's reference pages, so that its links into docs/ resolve beside it.
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")

# A Debian package of the same files: `cpack -G DEB` in the build tree.
set(CPACK_PACKAGE_NAME cuvtrack)
set(CPACK_PACKAGE_VENDOR "cuvtrack")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Convex uncertain Voronoi cells and distributed multi-robot tracking, verified")
set(CPACK_PACKAGE_CONTACT "cuvtrack developers")
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev, libcairo2")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)

# The installed package builds a consumer (a test of its own, not in sanitizer builds: the
# consumer is built without the sanitizers).
if(NOT CUVTRACK_SANITIZE)
  add_test(NAME InstalledPackageBuildsAConsumer
           COMMAND ${PROJECT_SOURCE_DIR}/ci/check-install ${PROJECT_BINARY_DIR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(InstalledPackageBuildsAConsumer PROPERTIES LABELS integration TIMEOUT 300)
endif()

# Installation and packaging: `cmake --install build --prefix P` installs the public headers
# (include/sonarslam; the stages' internal headers live in src/<stage>/ and are not installed),
# the stage libraries, the sonarslam program, the run-time module of MRPT's stock EKF-SLAM peer
# (<libdir>/sonarslam/libsonarslam_mrpt_peer.so, loaded by --baseline mrpt), config/default.ini
# and the CMake package (sonarslamConfig.cmake, its version file and the exported targets
# sonarslam::*).
# `cpack -G DEB` in the build folder makes a Debian package of the same tree.
include(CMakePackageConfigHelpers)

set(SONARSLAM_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/sonarslam")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/sonarslam" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        FILES_MATCHING PATTERN "*.h")
install(TARGETS sonarslam RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# Where the slam stage looks for it, relative to the program (src/slam/CMakeLists.txt).
install(TARGETS sonarslam_mrpt_peer LIBRARY DESTINATION "${SONARSLAM_MODULE_DIR}")
install(FILES "${PROJECT_SOURCE_DIR}/config/default.ini" DESTINATION "${CMAKE_INSTALL_DATADIR}/sonarslam")
install(EXPORT sonarslamTargets NAMESPACE sonarslam:: DESTINATION "${SONARSLAM_CMAKE_DIR}")

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/sonarslamConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/sonarslamConfig.cmake" INSTALL_DESTINATION "${SONARSLAM_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/sonarslamConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/sonarslamConfig.cmake"
              "${PROJECT_BINARY_DIR}/sonarslamConfigVersion.cmake"
        DESTINATION "${SONARSLAM_CMAKE_DIR}")

# The Debian package (cpack -G DEB): the libraries are static, so a robot's build needs the
# development packages of what they link. None links libmrpt-slam: the peer's module needs its
# run-time package, which dpkg-shlibdeps adds.
set(CPACK_PACKAGE_NAME "sonarslam")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_CONTACT "sonarslam maintainers <sonarslam@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Sonar feature-based SLAM (TBF points, ring lines) on MRPT: library, CMake package, CLI")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(sonarslam_deb_depends "")
foreach(module containers math poses obs io serialization config system random bayes maps opengl)
  string(APPEND sonarslam_deb_depends "libmrpt-${module}-dev (>= 1:2.5), ")
endforeach()
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "${sonarslam_deb_depends}libeigen3-dev (>= 3.3), libceres-dev, libopencv-dev, nlohmann-json3-dev, zlib1g-dev")
# The program's and the module's shared-library dependencies (libmrpt-*, libopencv-*, libceres*)
# from dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)

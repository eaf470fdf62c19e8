# The facade a robot program uses (include/sonarslam/sonarslam.h): detectors and EKF-SLAM fed
# with MRPT observations. Exported as sonarslam::sonarslam, the one target a robot links.
sonarslam_add_stage(facade
  SOURCES sonarslam.cpp map_file.cpp
  LINK sonarslam::core sonarslam::results mrpt::obs mrpt::poses mrpt::config Eigen3::Eigen
  PRIVATE_LINK sonarslam::detect sonarslam::slam mrpt::opengl)
set_target_properties(sonarslam_facade PROPERTIES EXPORT_NAME sonarslam)
add_library(sonarslam::sonarslam ALIAS sonarslam_facade)
target_include_directories(sonarslam_facade PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

# getAs3DObject builds MRPT opengl objects: as for the report's scene_export.cpp (see
# src/report/CMakeLists.txt), MRPT 2.5's Create() of CEllipsoid2D hands out storage UBSan
# reports as misaligned for its 32-byte-aligned base; the alignment check is left out of this
# one file in the sanitizer build, every other check stays on.
if(SONARSLAM_SANITIZE)
  set_source_files_properties(sonarslam.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=alignment")
endif()

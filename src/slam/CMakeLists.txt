# EKF-SLAM with point and line landmarks (paper section IV), JCBB data association, and the
# stock MRPT EKF-SLAM peer.
file(GLOB SONARSLAM_SLAM_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
set(slam_links sonarslam::core sonarslam::results mrpt::bayes mrpt::config Eigen3::Eigen)
if(TARGET sonarslam_detect)
  list(APPEND slam_links sonarslam::detect)
endif()
sonarslam_add_stage(slam
  SOURCES ${SONARSLAM_SLAM_SOURCES}
  LINK ${slam_links}
  PRIVATE_LINK mrpt::obs mrpt::poses nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The measurement models' Jacobians use ceres/jet.h, a header: Ceres's include directories
# only, not its library, so that programs linking the slam stage (a robot's, through the
# facade) do not link libceres and what it pulls in.
target_include_directories(sonarslam_slam SYSTEM PRIVATE
  $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)

# MRPT's stock EKF-SLAM peer (--baseline mrpt) is a module loaded at run time
# (src/slam/mrpt_stock_filter.h): libmrpt-slam is NEEDED by it alone, not by every program.
# The build tree puts it where the install does relative to bin/, so that a program finds it
# the same way in both (src/slam/mrpt_stock_baseline.cpp); cmake/install.cmake installs it.
set(sonarslam_peer_file
    "${CMAKE_SHARED_MODULE_PREFIX}sonarslam_mrpt_peer${CMAKE_SHARED_MODULE_SUFFIX}")
cmake_path(ABSOLUTE_PATH SONARSLAM_MODULE_DIR BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}" NORMALIZE
           OUTPUT_VARIABLE sonarslam_peer_installed_dir)
file(RELATIVE_PATH sonarslam_peer_from_bindir "${CMAKE_INSTALL_FULL_BINDIR}" "${sonarslam_peer_installed_dir}")
cmake_path(ABSOLUTE_PATH sonarslam_peer_from_bindir BASE_DIRECTORY "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
           NORMALIZE OUTPUT_VARIABLE sonarslam_peer_build_dir)
add_library(sonarslam_mrpt_peer MODULE mrpt_peer/mrpt_stock_filter.cpp)
target_include_directories(sonarslam_mrpt_peer PRIVATE "${PROJECT_SOURCE_DIR}/include"
                                                       "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sonarslam_mrpt_peer PRIVATE mrpt::slam mrpt::obs mrpt::poses Eigen3::Eigen)
# Self-contained (no symbol left for the program to provide) and exporting only its factory.
# Not under the sanitizers: clang links their run-time into the program, not into modules.
if(NOT SONARSLAM_SANITIZE AND NOT SONARSLAM_FUZZ)
  target_link_options(sonarslam_mrpt_peer PRIVATE "LINKER:--no-undefined")
endif()
set_target_properties(sonarslam_mrpt_peer PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY "${sonarslam_peer_build_dir}")
set_source_files_properties(mrpt_stock_baseline.cpp PROPERTIES COMPILE_DEFINITIONS
  "SONARSLAM_MRPT_PEER_FILE=\"${sonarslam_peer_file}\";SONARSLAM_MRPT_PEER_FROM_BINDIR=\"${sonarslam_peer_from_bindir}\";SONARSLAM_MRPT_PEER_INSTALLED_DIR=\"${sonarslam_peer_installed_dir}\"")
# Whatever links the slam stage can run the peer: building it builds the module.
add_dependencies(sonarslam_slam sonarslam_mrpt_peer)

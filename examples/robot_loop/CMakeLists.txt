# A robot program using the installed sonarslam package, as a project of its own:
#   cmake -S examples/robot_loop -B build-example -DCMAKE_PREFIX_PATH=<sonarslam's prefix>
#   cmake --build build-example && build-example/robot_loop datasets/poles.rawlog
cmake_minimum_required(VERSION 3.22)
project(robot_loop LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(sonarslam REQUIRED)

add_executable(robot_loop robot_loop.cpp)
# sonarslam::sonarslam brings MRPT's obs, poses and config; reading a rawlog needs io and
# serialization too.
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization)
target_link_libraries(robot_loop PRIVATE sonarslam::sonarslam mrpt::io mrpt::serialization)

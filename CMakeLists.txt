# sonarslam: sonar feature-based SLAM (TBF point features and sonar-ring line features).
#
# One library target per stage; dependencies point one way (a stage links only stages
# listed before it in SONARSLAM_STAGES below; see the README's layout table).
# The command-line program in tools/sonarslam links the stages it exposes.
cmake_minimum_required(VERSION 3.22)
project(sonarslam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Tests, benchmarks and the build type are the top-level project's business: a project that
# adds sonarslam with add_subdirectory/FetchContent keeps its own.
option(SONARSLAM_BUILD_TESTS "Build the tests and benchmarks" ${PROJECT_IS_TOP_LEVEL})
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# MRPT headers are heavy: reuse object files across clean builds when ccache exists.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

# No -march=native: Debian's MRPT is built without AVX and Eigen's alignment must match it.
add_compile_options(-Wall -Wextra -Wpedantic)

# tools/test.sh --sanitize: the whole suite under AddressSanitizer and UBSan (build-sanitize/).
option(SONARSLAM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SONARSLAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Eigen decides whether malloc is already aligned from __SANITIZE_ADDRESS__: under ASan it
  # switches to its own offset-storing aligned malloc, while Debian's MRPT (built without ASan)
  # frees Eigen blocks with plain free(): a bad-free in CKalmanFilterCapable. Keep glibc's
  # (16-byte aligned) choice, the one MRPT was built with.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()

# SONARSLAM_FUZZ (clang only): instrument everything for libFuzzer with AddressSanitizer and
# UndefinedBehaviorSanitizer, and build tests/fuzz as libFuzzer executables (tools/fuzz.sh).
# Without it tests/fuzz builds replay drivers that ctest runs (Fuzz.<target>).
option(SONARSLAM_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(SONARSLAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SONARSLAM_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(MRPT 2.5 REQUIRED COMPONENTS
  containers math poses obs io serialization config system random bayes maps slam opengl)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Ceres REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)  # the batch stage's worker pool
if(SONARSLAM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()

include(GNUInstallDirs)
# Run-time modules (MRPT's stock EKF-SLAM peer, src/slam): installed here, and in the build tree
# at the same place relative to bin/.
set(SONARSLAM_MODULE_DIR "${CMAKE_INSTALL_LIBDIR}/sonarslam")

# sonarslam_add_stage(<stage> SOURCES ... LINK ...)
# Builds the library target sonarslam_<stage> (alias sonarslam::<stage>, exported under that
# name) whose public headers live in include/sonarslam/<stage>/.
function(sonarslam_add_stage stage)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK;PRIVATE_LINK" ${ARGN})
  add_library(sonarslam_${stage} STATIC ${ARG_SOURCES})
  add_library(sonarslam::${stage} ALIAS sonarslam_${stage})
  set_target_properties(sonarslam_${stage} PROPERTIES EXPORT_NAME ${stage}
                                                      POSITION_INDEPENDENT_CODE ON)
  target_include_directories(sonarslam_${stage} PUBLIC
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  # Stage-internal headers live beside their sources (src/<stage>/x.h, included as
  # "<stage>/x.h") and are not installed.
  target_include_directories(sonarslam_${stage} PRIVATE "${PROJECT_SOURCE_DIR}/src")
  target_link_libraries(sonarslam_${stage} PUBLIC ${ARG_LINK} PRIVATE ${ARG_PRIVATE_LINK})
  install(TARGETS sonarslam_${stage} EXPORT sonarslamTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# Where tests find the committed data and the real logs kept outside the repository.
set(SONARSLAM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared/ folder with the real sonar logs (read by tests, never copied)")

# sonarslam_add_test(<name> SOURCES ... LINK ...): one GoogleTest executable, each test a ctest entry.
function(sonarslam_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SONARSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SONARSLAM_SHARED_DIR="${SONARSLAM_SHARED_DIR}"
    SONARSLAM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY "${CMAKE_BINARY_DIR}" DISCOVERY_TIMEOUT 60)
endfunction()

include(GoogleTest)
enable_testing()

# Stages in dependency order; each has src/<stage> and usually tests/<stage>.
set(SONARSLAM_STAGES core io sim detect eval results slam smooth report pipeline facade batch)
foreach(stage IN LISTS SONARSLAM_STAGES)
  if(EXISTS "${PROJECT_SOURCE_DIR}/src/${stage}/CMakeLists.txt")
    add_subdirectory(src/${stage})
  endif()
endforeach()
add_subdirectory(tools/sonarslam)
if(SONARSLAM_BUILD_TESTS)
  # The tests are white-box: they see the stages' internal headers too.
  include_directories("${PROJECT_SOURCE_DIR}/src")
  foreach(stage IN LISTS SONARSLAM_STAGES)
    if(EXISTS "${PROJECT_SOURCE_DIR}/tests/${stage}/CMakeLists.txt")
      add_subdirectory(tests/${stage})
    endif()
  endforeach()
  add_subdirectory(tests/cli)
  add_subdirectory(tests/integration)
  add_subdirectory(tests/fuzz)
  add_subdirectory(tests/package)
endif()

include(cmake/install.cmake)

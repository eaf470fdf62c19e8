# Tests of the facade (names prefixed Facade): the trajectory of `sonarslam slam`, bad input,
# the map file, localisation; and the per-observation latency benchmark (not a ctest).
sonarslam_add_test(facade_tests
  SOURCES facade_test.cpp localization_test.cpp follow_test.cpp
  LINK sonarslam::sonarslam sonarslam::io mrpt::io mrpt::serialization mrpt::opengl
       nlohmann_json::nlohmann_json)
add_dependencies(facade_tests sonarslam)

# Google Benchmark of the latency per observation (not a ctest test).
add_executable(bench_facade bench_facade.cpp)
target_link_libraries(bench_facade PRIVATE sonarslam::sonarslam benchmark::benchmark mrpt::io
                      mrpt::serialization nlohmann_json::nlohmann_json)
target_compile_definitions(bench_facade PRIVATE SONARSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The GUI-object test reads MRPT's CEllipsoid2D objects (src/facade/CMakeLists.txt says why).
if(SONARSLAM_SANITIZE)
  set_source_files_properties(facade_test.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=alignment")
endif()

# Tests of the facade (names prefixed Facade): the trajectory of `sonarslam slam`, bad input,
# the map file, localisation; and the per-observation latency benchmark (not a ctest).
sonarslam_add_test(facade_tests
  SOURCES facade_test.cpp
  LINK sonarslam::sonarslam sonarslam::io mrpt::io mrpt::serialization mrpt::opengl)
add_dependencies(facade_tests sonarslam)

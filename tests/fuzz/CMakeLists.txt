# Fuzz targets of the readers (see README.md in this folder).
#
# The same sources build two ways:
# - SONARSLAM_FUZZ=ON (clang): libFuzzer executables build/bin/fuzz_<target>, the whole
#   project instrumented with -fsanitize=fuzzer-no-link,address,undefined (top-level
#   CMakeLists.txt); tools/fuzz.sh runs them.
# - otherwise: each target linked with replay_main.cpp and registered as the ctest test
#   Fuzz.<target>: its seed corpus, its regression inputs, then a fixed number of
#   deterministic mutations.

# name -> libraries.
set(SONARSLAM_FUZZ_TARGETS rawlog options scenario text_log map_json associations_csv features_csv)
set(fuzz_link_rawlog sonarslam::io)
set(fuzz_link_options sonarslam::detect sonarslam::slam sonarslam::smooth sonarslam::eval sonarslam::io)
set(fuzz_link_scenario sonarslam::sim)
set(fuzz_link_text_log sonarslam::io)
set(fuzz_link_map_json sonarslam::results)
set(fuzz_link_associations_csv sonarslam::results)
set(fuzz_link_features_csv sonarslam::results)
# 2000 mutations take 0.5-5 s a target with g++ Release on the 2-core machine.
set(SONARSLAM_FUZZ_REPLAY_MUTATIONS 2000 CACHE STRING
    "Deterministic mutations each Fuzz.<target> ctest entry runs after its corpus")

foreach(target IN LISTS SONARSLAM_FUZZ_TARGETS)
  set(exe fuzz_${target})
  if(SONARSLAM_FUZZ)
    add_executable(${exe} fuzz_${target}.cpp fuzz_support.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} fuzz_${target}.cpp fuzz_support.cpp replay_main.cpp)
    add_test(NAME Fuzz.${target}
             COMMAND ${exe} --mutations ${SONARSLAM_FUZZ_REPLAY_MUTATIONS} --seed 1
                     "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}"
                     "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}"
             WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties(Fuzz.${target} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
  target_link_libraries(${exe} PRIVATE ${fuzz_link_${target}})
endforeach()

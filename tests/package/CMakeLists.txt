# The installed package as a robot's project sees it (names prefixed Package):
#  - PackageInstall.RobotLoopExample: `cmake --install` into an empty prefix, examples/robot_loop
#    configured and built against it with find_package(sonarslam) only, run on poles, its poses
#    compared with `sonarslam slam`'s ekf.tum; the installed tree holds no test or internal header.
#  - PackageDeb.FileListAndDepends: `cpack -G DEB`, the package's file list and Depends field.
#  - PackageLinks.NoMrptSlamNeeded: neither the program nor a facade program (facade_tests)
#    links libmrpt-slam; only the stock peer's run-time module does.
#  - PackageHeaders.PublicExactlyWhenUsedOutsideTheirStage: tools/internal_headers.py --check.
# The sanitizer build installs instrumented static libraries: the example is built as their
# users must be, with the same sanitizers and Eigen allocation choice (CMakeLists.txt).
set(example_flags "")
if(SONARSLAM_SANITIZE)
  set(example_flags "-fsanitize=address,undefined -DEIGEN_MALLOC_ALREADY_ALIGNED=1")
endif()
add_test(NAME PackageInstall.RobotLoopExample
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_example.sh"
          "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}" "${CMAKE_COMMAND}" "${example_flags}")
add_test(NAME PackageDeb.FileListAndDepends
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/deb_package.sh"
          "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(PackageInstall.RobotLoopExample PackageDeb.FileListAndDepends
  PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
add_test(NAME PackageLinks.NoMrptSlamNeeded
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/no_mrpt_slam_needed.sh" $<TARGET_FILE:sonarslam_mrpt_peer>
          $<TARGET_FILE:sonarslam> $<TARGET_FILE:facade_tests>)
# Issue 10's header rule (tools/internal_headers.py): a stage header is in include/ (installed)
# exactly when it is used outside its stage or by a public header; the others are in src/.
find_package(Python3 COMPONENTS Interpreter)
find_package(Git)
if(Python3_Interpreter_FOUND AND GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  add_test(NAME PackageHeaders.PublicExactlyWhenUsedOutsideTheirStage
    COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/tools/internal_headers.py" --check
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
endif()

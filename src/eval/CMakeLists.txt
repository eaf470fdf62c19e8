# Evaluation against ground truth: trajectory metrics, feature scoring, consistency statistics.
# Several files by several authors; each file is one concept.
file(GLOB SONARSLAM_EVAL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
if(SONARSLAM_EVAL_SOURCES)
  set(eval_links sonarslam::core Eigen3::Eigen)
  foreach(upstream sim detect)
    if(TARGET sonarslam_${upstream})
      list(APPEND eval_links sonarslam::${upstream})
    endif()
  endforeach()
  sonarslam_add_stage(eval SOURCES ${SONARSLAM_EVAL_SOURCES} LINK ${eval_links})
endif()

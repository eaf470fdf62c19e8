# The comparison report: result-folder readers, a small OpenCV plotting layer (plot/), one
# source file per figure (figures/), the HTML/Markdown document and the .3Dscene export.
# OpenCV and MRPT's opengl module stay private: no public header includes them.
set(report_sources
  result_folder.cpp trajectory_error.cpp world_to_pixel.cpp true_world.cpp
  json_values.cpp metrics_sections.cpp document_sections.cpp estimate_comparison.cpp
  comparison_section.cpp
  numeric_cell.cpp quantity.cpp html_renderer.cpp markdown_renderer.cpp scene_export.cpp report_writer.cpp
  plot/style.cpp plot/axes.cpp plot/legend.cpp plot/primitives.cpp
  figures/figure_context.cpp figures/world_layers.cpp figures/panels.cpp
  figures/map_figure.cpp figures/trajectories_figure.cpp figures/innovations_figure.cpp
  figures/pose_error_figure.cpp figures/detections_figure.cpp)

# The true world of a simulated log comes from the sim stage's scenario parser, when the
# build has it.
if(TARGET sonarslam_sim AND EXISTS "${PROJECT_SOURCE_DIR}/include/sonarslam/sim/scenario.h")
  list(APPEND report_sources scenario_world.cpp)
  set(report_sim sonarslam::sim)
else()
  list(APPEND report_sources scenario_world_unavailable.cpp)
  set(report_sim "")
endif()

sonarslam_add_stage(report
  SOURCES ${report_sources}
  LINK sonarslam::core sonarslam::io sonarslam::results nlohmann_json::nlohmann_json
  PRIVATE_LINK ${report_sim} ${OpenCV_LIBS} Eigen3::Eigen mrpt::opengl mrpt::math)
target_include_directories(sonarslam_report PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

# MRPT 2.5's opengl objects (CEllipsoid2D and its CRenderizableShaderTriangles base) require
# 32-byte alignment, but their own Create() hands out storage UBSan reports as 8-byte aligned
# in the sanitizer build (tools/test.sh --sanitize); that is MRPT's allocation, not ours, so
# the alignment check is left out of the one file that builds MRPT scenes. Every other check
# stays on there, and every check everywhere else.
if(SONARSLAM_SANITIZE)
  set_source_files_properties(scene_export.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=alignment")
endif()

# Batch processing: the job list (inputs, configurations and sweeps, shards), the worker pool
# running pipeline::run with its completion records, and the aggregate (batch.csv/json/md/html and figures). The
# figures reuse the report stage's private OpenCV plotting layer (src/report/plot).
sonarslam_add_stage(batch
  SOURCES inputs.cpp configurations.cpp job_list.cpp batch_run.cpp pipeline_runner.cpp
          aggregate.cpp batch_document.cpp batch_figures.cpp
  LINK sonarslam::core sonarslam::detect sonarslam::eval sonarslam::results sonarslam::slam
       sonarslam::smooth sonarslam::report sonarslam::pipeline
  PRIVATE_LINK nlohmann_json::nlohmann_json ${OpenCV_LIBS} mrpt::config Threads::Threads)
target_include_directories(sonarslam_batch PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}"
                                                   "${PROJECT_SOURCE_DIR}/src/report")

// The job runner of `sonarslam batch`: the library pipeline, quiet, in the worker's thread.

#include <sonarslam/batch/batch_run.h>
#include <sonarslam/pipeline/pipeline.h>

namespace sonarslam::batch
{
JobRunner pipelineRunner()
{
  return [](const JobRequest& job) {
    pipeline::RunRequest request;
    request.rawlogPath = job.rawlogPath;
    request.configPath = job.configPath;
    request.outDir = job.outDir;
    request.mrptBaseline = job.mrptBaseline;
    request.quiet = true;  // the batch draws its own progress; workers print nothing
    const pipeline::RunSummary summary = pipeline::run(request);
    return JobReport{summary.steps};
  };
}

}  // namespace sonarslam::batch

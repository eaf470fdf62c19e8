// trajectories.png: every trajectory of the result folder, as the paper's Fig. 8a.

#include "figures/figures.h"
#include "figures/world_layers.h"
#include "plot/axes.h"
#include "plot/legend.h"
#include "plot/primitives.h"
#include "plot/style.h"

namespace sonarslam::report
{
FigureOutcome drawTrajectoriesFigure(const FigureContext& context)
{
  const ResultFolder& folder = context.folder;
  FigureOutcome outcome{"trajectories.png", std::nullopt, ""};
  if (folder.trajectories.empty() && !folder.groundTruth)
  {
    outcome.omittedBecause =
        "no trajectory file (odometry.tum, ekf.tum, smoother.tum, "
        "ground_truth.tum) is in the result folder";
    return outcome;
  }
  Bounds bounds;
  if (context.world) includeWorld(bounds, *context.world);
  for (const auto& trajectory : folder.trajectories) includePoses(bounds, trajectory.poses);
  if (folder.groundTruth) includePoses(bounds, *folder.groundTruth);
  const WorldToPixel transform = mapTransform(bounds);

  cv::Mat image = plot::blankFigure();
  plot::drawTitle(image, "Trajectories");
  plot::drawAxes(image, transform, "x [m]", "y [m]");
  std::vector<plot::LegendEntry> legend;
  if (context.world)
  {
    drawTrueWorld(image, transform, *context.world);
    legend.push_back({"true walls", plot::kTrueWorld, plot::Marker::Line});
  }
  std::string caption = "Robot positions over the run (a dot marks the end): ";
  if (folder.groundTruth)
  {
    drawTrajectory(image, transform, *folder.groundTruth, plot::kTruth, 3);
    legend.push_back({"ground truth", plot::kTruth, plot::Marker::Line});
    caption += "ground truth (black, " + std::to_string(folder.groundTruth->size()) + " poses); ";
  }
  for (const auto& trajectory : folder.trajectories)
  {
    const cv::Scalar colour = plot::trajectoryColour(trajectory.source.key);
    drawTrajectory(image, transform, trajectory.poses, colour, 2);
    legend.push_back({trajectory.source.label, colour, plot::Marker::Line});
    caption += trajectory.source.label + " (" + trajectory.source.file + ", " +
               std::to_string(trajectory.poses.size()) + " poses); ";
  }
  std::vector<std::string> absent;
  for (const auto& source : trajectoryFiles())
    if (folder.isMissing(source.file)) absent.push_back(source.file);
  if (folder.isMissing("ground_truth.tum")) absent.push_back("ground_truth.tum");
  if (!absent.empty())
  {
    caption += "not shown, file absent:";
    for (const auto& file : absent) caption += " " + file;
    caption += "; ";
  }
  finishMapFigure(image, transform, legend, context, "Trajectories", caption, outcome);
  return outcome;
}

}  // namespace sonarslam::report

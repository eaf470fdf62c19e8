// detections.png: what the detectors reported, placed in the world with the odometry pose.

#include "figures/figures.h"
#include "figures/world_layers.h"
#include "plot/axes.h"
#include "plot/legend.h"
#include "plot/primitives.h"
#include "plot/style.h"


namespace sonarslam::report
{
FigureOutcome drawDetectionsFigure(const FigureContext& context)
{
  FigureOutcome outcome{"detections.png", std::nullopt, ""};
  if (!context.folder.features)
  {
    outcome.omittedBecause = "features.csv is not in the result folder";
    return outcome;
  }
  const results::WorldFeatures& features = *context.folder.features;
  Bounds bounds;
  if (context.world) includeWorld(bounds, *context.world);
  for (const auto& p : features.points) bounds.include(p.x, p.y);
  for (const auto& line : features.lines)
    for (const auto& end : line) bounds.include(end.x, end.y);
  const WorldToPixel transform = mapTransform(bounds);

  std::vector<plot::LegendEntry> legend;
  cv::Mat image = startMapFigure("Feature detections in the world frame", transform, context.world, legend);
  for (const auto& line : features.lines)
    plot::drawSegment(image, transform, line[0], line[1], plot::kLineDetection, 2);
  for (const auto& p : features.points)
    plot::drawDot(image, transform, p, 3, plot::kPointDetection);
  legend.push_back({"line features", plot::kLineDetection, plot::Marker::Line});
  legend.push_back({"point features", plot::kPointDetection, plot::Marker::Dot});
  const std::string caption =
      "Every feature of features.csv placed with the odometry pose of its step: " +
      std::to_string(features.points.size()) + " point features (blue dots) and " +
      std::to_string(features.lines.size()) +
      " line features (green segments); odometry drift spreads them over the run. ";
  finishMapFigure(image, transform, legend, context, "Feature detections", caption, outcome);
  return outcome;
}

}  // namespace sonarslam::report

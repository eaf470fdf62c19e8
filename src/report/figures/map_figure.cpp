// map.png: the estimated maps over the true world.

#include "figures/figures.h"
#include "figures/world_layers.h"
#include "plot/axes.h"
#include "plot/legend.h"
#include "plot/primitives.h"
#include "plot/style.h"

namespace sonarslam::report
{
FigureOutcome drawMapFigure(const FigureContext& context)
{
  const ResultFolder& folder = context.folder;
  FigureOutcome outcome{"map.png", std::nullopt, ""};
  if (!folder.ekfMap && !folder.smoothedMap)
  {
    outcome.omittedBecause = "neither map.json nor smoothed_map.json is in the result folder";
    return outcome;
  }
  Bounds bounds;
  if (context.world) includeWorld(bounds, *context.world);
  if (folder.ekfMap) includeLandmarks(bounds, *folder.ekfMap);
  if (folder.smoothedMap) includeLandmarks(bounds, *folder.smoothedMap);
  const Trajectory* ekf = folder.trajectory("ekf");
  if (ekf) includePoses(bounds, ekf->poses);
  const WorldToPixel transform = mapTransform(bounds);

  std::vector<plot::LegendEntry> legend;
  cv::Mat image = startMapFigure("Landmark map", transform, context.world, legend);
  std::string caption =
      "Landmarks in the world frame; points with their 2-sigma ellipses, lines "
      "drawn along the extent that was seen. ";
  if (ekf)
  {
    drawTrajectory(image, transform, ekf->poses, plot::kContextPath, 1);
    legend.push_back({"EKF trajectory", plot::kContextPath, plot::Marker::Line});
    caption += "The EKF's trajectory (light blue) for context. ";
  }
  if (folder.ekfMap)
  {
    drawLandmarks(image, transform, *folder.ekfMap, plot::kMapEkf);
    legend.push_back({"EKF landmarks (map.json)", plot::kMapEkf, plot::Marker::Dot});
    caption += "EKF map (magenta): " + describeLandmarks(*folder.ekfMap) + ". ";
  }
  else
    caption += "No EKF map (map.json missing). ";
  if (folder.smoothedMap)
  {
    drawLandmarks(image, transform, *folder.smoothedMap, plot::kMapSmoother);
    legend.push_back({"smoothed landmarks", plot::kMapSmoother, plot::Marker::Dot});
    caption += "Smoothed map (orange): " + describeLandmarks(*folder.smoothedMap) + ". ";
  }
  else
    caption += "No smoothed map (smoothed_map.json missing). ";
  finishMapFigure(image, transform, legend, context, "Landmark map", caption, outcome);
  return outcome;
}

}  // namespace sonarslam::report

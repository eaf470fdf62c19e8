#include "figures/world_layers.h"
#include "plot/primitives.h"
#include "plot/axes.h"
#include "plot/style.h"

#include <sonarslam/report/figure.h>

namespace sonarslam::report
{
void includeWorld(Bounds& bounds, const TrueWorld& world)
{
  for (const auto& wall : world.walls)
  {
    bounds.include(wall.from.x, wall.from.y);
    bounds.include(wall.to.x, wall.to.y);
  }
  for (const auto& p : world.reflectors) bounds.include(p.x, p.y);
}

void includeLandmarks(Bounds& bounds, const std::vector<results::Landmark>& landmarks)
{
  for (const auto& landmark : landmarks)
    if (landmark.type == results::LandmarkType::Point)
      bounds.include(landmark.params[0], landmark.params[1]);
    else if (landmark.extent)
      for (const auto& end : *landmark.extent) bounds.include(end.x, end.y);
}

void includePoses(Bounds& bounds, const std::vector<results::StampedPose>& poses)
{
  for (const auto& sample : poses) bounds.include(sample.pose.x, sample.pose.y);
}

WorldToPixel mapTransform(const Bounds& bounds)
{
  return WorldToPixel::equalAspect(bounds.padded(0.05, 1.0),
                                   plot::panelArea(kFigureWidth, kFigureHeight, 0, 1));
}

void drawTrueWorld(cv::Mat& image, const WorldToPixel& transform, const TrueWorld& world)
{
  for (const auto& wall : world.walls)
    plot::drawSegment(image, transform, wall.from, wall.to, plot::kTrueWorld, 4);
  for (const auto& p : world.reflectors) plot::drawSquare(image, transform, p, 6, plot::kTrueWorld);
}

cv::Mat startMapFigure(const std::string& title, const WorldToPixel& transform,
                       const TrueWorld* world, std::vector<plot::LegendEntry>& legend)
{
  cv::Mat image = plot::blankFigure();
  plot::drawTitle(image, title);
  plot::drawAxes(image, transform, "x [m]", "y [m]");
  if (world)
  {
    drawTrueWorld(image, transform, *world);
    legend.push_back({"true walls", plot::kTrueWorld, plot::Marker::Line});
    legend.push_back({"true point reflectors", plot::kTrueWorld, plot::Marker::Square});
  }
  return image;
}

void finishMapFigure(cv::Mat& image, const WorldToPixel& transform,
                     const std::vector<plot::LegendEntry>& legend, const FigureContext& context,
                     const std::string& title, const std::string& caption,
                     FigureOutcome& outcome)
{
  plot::drawScaleBar(image, transform);
  plot::drawLegend(image, legend);
  plot::writePng(context.outputPath(outcome.file), image);
  outcome.figure = Figure{outcome.file, title,
                          caption + describeWorld(context.world, context.worldUnknownBecause) + "."};
}

void drawLandmarks(cv::Mat& image, const WorldToPixel& transform,
                   const std::vector<results::Landmark>& landmarks, const cv::Scalar& colour)
{
  for (const auto& landmark : landmarks)
  {
    if (landmark.type == results::LandmarkType::Point)
    {
      const Point2 p(landmark.params[0], landmark.params[1]);
      plot::drawDot(image, transform, p, 3, colour);
      const Eigen::Matrix2d& c = landmark.covariance;
      plot::drawCovarianceEllipse(image, transform, p, {{{c(0, 0), c(0, 1)}, {c(1, 0), c(1, 1)}}}, 2.0,
                                  colour);
    }
    else if (landmark.extent)
      plot::drawSegment(image, transform, (*landmark.extent)[0], (*landmark.extent)[1], colour, 2);
  }
}

void drawTrajectory(cv::Mat& image, const WorldToPixel& transform,
                    const std::vector<results::StampedPose>& poses, const cv::Scalar& colour,
                    int thickness)
{
  std::vector<Point2> points;
  for (const auto& sample : poses) points.emplace_back(sample.pose.x, sample.pose.y);
  plot::drawPolyline(image, transform, points, colour, thickness);
  if (!points.empty()) plot::drawDot(image, transform, points.back(), 5, colour);
}

std::string describeLandmarks(const std::vector<results::Landmark>& landmarks)
{
  std::size_t points = 0, lines = 0, placeable = 0;
  for (const auto& landmark : landmarks)
  {
    if (landmark.type == results::LandmarkType::Point)
      ++points;
    else
    {
      ++lines;
      if (landmark.extent) ++placeable;
    }
  }
  std::string text = std::to_string(points) + " points, " + std::to_string(lines) + " lines";
  if (placeable < lines)
    text += " (" + std::to_string(lines - placeable) + " without an extent, not drawn)";
  return text;
}

std::string describeWorld(const TrueWorld* world, const std::string& unknownBecause)
{
  if (!world) return "True world not shown (" + unknownBecause + ")";
  return "True world: " + std::to_string(world->walls.size()) + " walls and " +
         std::to_string(world->reflectors.size()) + " point reflectors in gold";
}

}  // namespace sonarslam::report

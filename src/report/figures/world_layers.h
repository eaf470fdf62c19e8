#pragma once
/// Layers shared by the map-like figures (equal aspect, metres): the true world, landmark maps
/// and trajectories, and the bounds that contain them.

#include <sonarslam/results/landmark.h>
#include <sonarslam/report/result_folder.h>
#include <sonarslam/report/true_world.h>
#include "report/world_to_pixel.h"

#include "figures/figures.h"
#include "plot/legend.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sonarslam::report
{
void includeWorld(Bounds& bounds, const TrueWorld& world);
void includeLandmarks(Bounds& bounds, const std::vector<results::Landmark>& landmarks);
void includePoses(Bounds& bounds, const std::vector<results::StampedPose>& poses);

/// The transform for a map figure of the report's size: `bounds` padded by 5 % (at least 1 m
/// across) in the single plot area.
WorldToPixel mapTransform(const Bounds& bounds);

/// Walls as thick gold segments, reflectors as gold squares.
void drawTrueWorld(cv::Mat& image, const WorldToPixel& transform, const TrueWorld& world);

/// A map figure's start: a blank figure with `title`, metre axes and, when known, the true
/// world underneath, whose legend entries are added to `legend`.
cv::Mat startMapFigure(const std::string& title, const WorldToPixel& transform,
                       const TrueWorld* world, std::vector<plot::LegendEntry>& legend);

/// A map figure's end: scale bar and legend drawn, the true world's description appended to
/// `caption`, the PNG written to `outcome.file`, and `outcome.figure` filled.
void finishMapFigure(cv::Mat& image, const WorldToPixel& transform,
                     const std::vector<plot::LegendEntry>& legend, const FigureContext& context,
                     const std::string& title, const std::string& caption,
                     FigureOutcome& outcome);
/// Points as dots with their 2-sigma ellipses, lines along their extents (lines without an
/// extent cannot be placed and are skipped).
void drawLandmarks(cv::Mat& image, const WorldToPixel& transform,
                   const std::vector<results::Landmark>& landmarks, const cv::Scalar& colour);
/// The positions of a trajectory as a poly-line, with a dot at its end.
void drawTrajectory(cv::Mat& image, const WorldToPixel& transform,
                    const std::vector<results::StampedPose>& poses, const cv::Scalar& colour,
                    int thickness);

/// "12 points, 5 lines" of a map.
std::string describeLandmarks(const std::vector<results::Landmark>& landmarks);

/// "True world: <n> walls and <m> point reflectors in gold" or "True world not shown (<reason>)".
std::string describeWorld(const TrueWorld* world, const std::string& unknownBecause);

}  // namespace sonarslam::report

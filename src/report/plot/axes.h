#pragma once
/// Axes with round-numbered ticks, grid lines and labels around a plot area.

#include "report/world_to_pixel.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sonarslam::report::plot
{
/// Tick positions at round numbers (1, 2 or 5 times a power of ten apart) inside [low, high],
/// about `targetCount` of them. Empty for an empty or non-finite interval.
std::vector<double> niceTicks(double low, double high, int targetCount);

/// The largest round number (1, 2 or 5 times a power of ten) not above `limit` (> 0).
double roundNumberAtMost(double limit);

/// A tick value as short text: "0", "2.5", "-0.04".
std::string tickLabel(double value, double tickStep);

/// Draws the frame of the transform's area, grid lines and labelled ticks at niceTicks of the
/// visible range, and the axis labels (the y label above the axis, left-aligned).
void drawAxes(cv::Mat& image, const WorldToPixel& transform, const std::string& xLabel,
              const std::string& yLabel);

/// Draws `text` with its left end at (u, v) on the text baseline.
void drawText(cv::Mat& image, const std::string& text, int u, int v, double scale,
              const cv::Scalar& colour, int thickness = 1);

/// Draws the figure's title centred at the top of the image.
void drawTitle(cv::Mat& image, const std::string& title);

}  // namespace sonarslam::report::plot

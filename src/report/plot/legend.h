#pragma once
/// The legend of a figure: a strip along the bottom of the image, below the plot areas, so
/// that it never hides data.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sonarslam::report::plot
{
/// How an entry's sample is drawn: as a short line, a filled dot, or a hollow square.
enum class Marker
{
  Line,
  Dot,
  Square
};

/// One legend item: a sample in the entry's colour and its label.
struct LegendEntry
{
  std::string label;
  cv::Scalar colour;
  Marker marker = Marker::Line;
};

/// Draws the entries side by side, centred, in the legend band at the bottom of the image
/// (kLegendBandHeight pixels, reserved by the page layout); a second row takes what does not
/// fit on the first.
void drawLegend(cv::Mat& image, const std::vector<LegendEntry>& entries);

}  // namespace sonarslam::report::plot

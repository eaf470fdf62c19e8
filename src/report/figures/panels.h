#pragma once
/// Time-series panels stacked on one figure: each with its own stretched transform.

#include <sonarslam/report/world_to_pixel.h>

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sonarslam::report
{
/// One series of a panel: (time, value) samples drawn as a line or as dots.
struct Series
{
  std::vector<double> time, value;
  cv::Scalar colour;
  bool asDots = false;
};

/// Draws panel `index` of `count` on the figure: axes over the data of all its series (padded
/// by 5 %), then the series in order.
void drawPanel(cv::Mat& image, int index, int count, const std::vector<Series>& series,
               const std::string& xLabel, const std::string& yLabel);

/// The plot area of panel `index` of `count` on a report figure.
PixelRect reportPanelArea(int index, int count);

}  // namespace sonarslam::report

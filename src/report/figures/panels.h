#pragma once
/// Time-series panels stacked on one figure: each with its own stretched transform.

#include "report/world_to_pixel.h"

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
  /// The series may hold a few absurd values (a diverging covariance gives 2-sigma bounds of
  /// 1e100): its largest 1 % do not widen the panel's range, and values beyond the range are
  /// drawn on the panel's edge and counted. Series without the flag always fit entirely.
  bool mayHaveOutliers = false;
};

/// What drawPanel drew outside the panel's range.
struct PanelClipping
{
  std::size_t values = 0;       ///< Values drawn on the edge instead of where they lie.
  double largestMagnitude = 0;  ///< The largest |value| among them.
};

/// Draws panel `index` of `count` on the figure: axes over the data of all its series (padded
/// by 5 %), then the series in order.
PanelClipping drawPanel(cv::Mat& image, int index, int count, const std::vector<Series>& series,
                        const std::string& xLabel, const std::string& yLabel);

/// The plot area of panel `index` of `count` on a report figure.
PixelRect reportPanelArea(int index, int count);

}  // namespace sonarslam::report

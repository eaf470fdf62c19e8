#pragma once
/// Drawing in plot coordinates: poly-lines, segments, dots, covariance ellipses, a scale bar,
/// and writing the finished image.

#include <sonarslam/core/pose.h>
#include "report/world_to_pixel.h"

#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <vector>

namespace sonarslam::report::plot
{
/// A blank white figure of the report's fixed size (kFigureWidth x kFigureHeight).
cv::Mat blankFigure();

void drawPolyline(cv::Mat& image, const WorldToPixel& transform, const std::vector<Point2>& points,
                  const cv::Scalar& colour, int thickness);
void drawSegment(cv::Mat& image, const WorldToPixel& transform, const Point2& a, const Point2& b,
                 const cv::Scalar& colour, int thickness);
void drawDot(cv::Mat& image, const WorldToPixel& transform, const Point2& p, int radius,
             const cv::Scalar& colour);
/// A hollow square of half-side `halfSide` pixels centred on p.
void drawSquare(cv::Mat& image, const WorldToPixel& transform, const Point2& p, int halfSide,
                const cv::Scalar& colour);

/// The ellipse of the points at `sigmas` standard deviations (Mahalanobis distance) from
/// `centre` under the 2x2 covariance (metres^2); equal-aspect transforms only. An ellipse
/// smaller than a pixel is drawn as one pixel so it never vanishes.
void drawCovarianceEllipse(cv::Mat& image, const WorldToPixel& transform, const Point2& centre,
                           const std::array<std::array<double, 2>, 2>& covariance, double sigmas,
                           const cv::Scalar& colour);

/// A bar of a round length (1, 2 or 5 x 10^k metres, about a fifth of the plot width) at the
/// bottom-left of the plot area, labelled with its length.
void drawScaleBar(cv::Mat& image, const WorldToPixel& transform);

/// Encodes the image as PNG and writes it to `path` atomically; throws std::runtime_error
/// naming the file on failure.
void writePng(const std::string& path, const cv::Mat& image);

}  // namespace sonarslam::report::plot

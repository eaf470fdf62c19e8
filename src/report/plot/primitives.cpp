#include "plot/primitives.h"
#include "plot/axes.h"
#include "plot/style.h"

#include <sonarslam/core/angle.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/report/figure.h>

#include <Eigen/Eigenvalues>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <stdexcept>

namespace sonarslam::report::plot
{
cv::Mat blankFigure() { return cv::Mat(kFigureHeight, kFigureWidth, CV_8UC3, kWhite); }

void drawPolyline(cv::Mat& image, const WorldToPixel& transform, const std::vector<Point2>& points,
                  const cv::Scalar& colour, int thickness)
{
  std::vector<cv::Point> pixels;
  pixels.reserve(points.size());
  for (const auto& p : points) pixels.push_back(toCv(transform.toPixel(p.x, p.y)));
  if (pixels.size() >= 2) cv::polylines(image, pixels, false, colour, thickness, cv::LINE_AA);
}

void drawSegment(cv::Mat& image, const WorldToPixel& transform, const Point2& a, const Point2& b,
                 const cv::Scalar& colour, int thickness)
{
  cv::line(image, toCv(transform.toPixel(a.x, a.y)), toCv(transform.toPixel(b.x, b.y)), colour,
           thickness, cv::LINE_AA);
}

void drawDot(cv::Mat& image, const WorldToPixel& transform, const Point2& p, int radius,
             const cv::Scalar& colour)
{
  cv::circle(image, toCv(transform.toPixel(p.x, p.y)), radius, colour, cv::FILLED, cv::LINE_AA);
}

void drawSquare(cv::Mat& image, const WorldToPixel& transform, const Point2& p, int halfSide,
                const cv::Scalar& colour)
{
  const cv::Point c = toCv(transform.toPixel(p.x, p.y));
  cv::rectangle(image, c - cv::Point(halfSide, halfSide), c + cv::Point(halfSide, halfSide), colour,
                2);
}

void drawCovarianceEllipse(cv::Mat& image, const WorldToPixel& transform, const Point2& centre,
                           const std::array<std::array<double, 2>, 2>& covariance, double sigmas,
                           const cv::Scalar& colour)
{
  Eigen::Matrix2d c;
  c << covariance[0][0], covariance[0][1], covariance[1][0], covariance[1][1];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(0.5 * (c + c.transpose()));
  if (eigen.info() != Eigen::Success) return;
  // Semi-axes along the eigenvectors: sigmas * sqrt(eigenvalue) metres.
  const double scale = transform.pixelsPerUnitX();
  const auto semiAxis = [&](int k) {
    return std::max(1, cvRound(scale * sigmas * std::sqrt(std::max(0.0, eigen.eigenvalues()[k]))));
  };
  const Eigen::Vector2d major = eigen.eigenvectors().col(1);
  // Image v points down, so an angle counter-clockwise in the world is clockwise in pixels.
  const double angleDeg = -radToDeg(std::atan2(major.y(), major.x()));
  cv::ellipse(image, toCv(transform.toPixel(centre.x, centre.y)), {semiAxis(1), semiAxis(0)},
              angleDeg, 0, 360, colour, 1, cv::LINE_AA);
}

void drawScaleBar(cv::Mat& image, const WorldToPixel& transform)
{
  const PixelRect& area = transform.area();
  const double visibleWidth = transform.visible().xMax - transform.visible().xMin;
  if (!(visibleWidth > 0)) return;
  const double length = roundNumberAtMost(visibleWidth / 5);
  const int pixels = cvRound(length * transform.pixelsPerUnitX());
  const cv::Point start(area.left + 20, area.top + area.height - 25);
  cv::rectangle(image, start, start + cv::Point(pixels, 6), kBlack, cv::FILLED);
  drawText(image, tickLabel(length, length) + " m", start.x, start.y - 8, kTickScale, kBlack);
}

void writePng(const std::string& path, const cv::Mat& image)
{
  // cv::imwrite picks the format from the file name, and the atomic write's temporary name
  // does not end in .png: encode in memory, then write the bytes atomically.
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) throw std::runtime_error(path + ": PNG encoding failed");
  writeTextFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace sonarslam::report::plot

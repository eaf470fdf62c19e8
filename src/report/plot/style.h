#pragma once
/// Colours, fonts and the page layout every figure shares, so that the figures read as a set.

#include "report/world_to_pixel.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace sonarslam::report::plot
{
// OpenCV colours are (blue, green, red).
inline const cv::Scalar kWhite{255, 255, 255};
inline const cv::Scalar kBlack{0, 0, 0};
inline const cv::Scalar kGridGrey{225, 225, 225};
inline const cv::Scalar kAxisGrey{90, 90, 90};
inline const cv::Scalar kTrueWorld{
    0, 180, 230};  ///< True walls, reflectors (gold, as the paper's yellow laser map).
inline const cv::Scalar kTruth{40, 40, 40};           ///< Ground-truth trajectory.
inline const cv::Scalar kOdometry{40, 40, 220};       ///< Red, as in the paper's Fig. 8a.
inline const cv::Scalar kEkf{200, 90, 20};            ///< Blue, as in the paper's Fig. 8a.
inline const cv::Scalar kSmoother{40, 160, 40};       ///< Green.
inline const cv::Scalar kOracle{160, 160, 0};         ///< Teal.
inline const cv::Scalar kOutputPose{0, 190, 220};     ///< Gold: the navigation output pose.
inline const cv::Scalar kBound{90, 90, 90};           ///< 2-sigma bounds (dark grey).
inline const cv::Scalar kContextPath{235, 200, 160};  ///< Light blue: a path behind a map.
inline const cv::Scalar kMapEkf{200, 0, 200};         ///< Magenta, the paper's map colour.
inline const cv::Scalar kMapSmoother{0, 140, 255};    ///< Orange.
inline const cv::Scalar kPointDetection{200, 90, 20};
inline const cv::Scalar kLineDetection{40, 160, 40};

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTitleScale = 0.8, kLabelScale = 0.55, kTickScale = 0.45;

/// Height of the legend band along the bottom of every figure (two rows of entries).
constexpr int kLegendBandHeight = 50;
/// Room left around the plot area(s) for the title, tick labels, axis labels and the legend.
constexpr int kMarginLeft = 100, kMarginRight = 30, kMarginTop = 80,
              kMarginBottom = 60 + kLegendBandHeight;
/// Vertical gap between stacked panels (for the upper panel's x tick labels).
constexpr int kPanelGap = 50;

/// The plot area of panel `index` of `count` stacked vertically on a width x height image.
PixelRect panelArea(int width, int height, int index, int count);

/// An OpenCV point from a pixel, rounded.
inline cv::Point toCv(const Pixel& p) { return {cvRound(p.u), cvRound(p.v)}; }

/// Colour of a trajectory by its key ("odometry", "ekf", ...).
cv::Scalar trajectoryColour(const std::string& key);

}  // namespace sonarslam::report::plot

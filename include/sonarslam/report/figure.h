#pragma once
/// The report's PNG figures: their fixed size and what drawing one yields.

#include <optional>
#include <string>

namespace sonarslam::report
{
/// Every figure is this many pixels wide and high (tests and the HTML rely on it).
constexpr int kFigureWidth = 1200;
constexpr int kFigureHeight = 900;

/// A drawn figure: the PNG file name (in the result folder), a title and a caption.
struct Figure
{
  std::string file;
  std::string title;
  std::string caption;
};

/// The result of trying to draw one figure: the figure, or why it was left out.
struct FigureOutcome
{
  std::string file;  ///< The PNG it would be written to.
  std::optional<Figure> figure;
  std::string omittedBecause;  ///< Set when `figure` is empty.
};

}  // namespace sonarslam::report

#pragma once
/// `sonarslam report`: the comparison report of a result folder.

#include <sonarslam/report/figure.h>
#include <sonarslam/report/true_world.h>

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::report
{
struct ResultFolder;
struct Document;

/// What the report needs besides the folder's files.
struct ReportInputs
{
  std::string folder;
  /// The simulated world, when known (see trueWorldFromRawlog); without it, figures show the
  /// estimates only.
  std::optional<TrueWorld> world;
  /// Why the world is not known, for the report's notes (e.g. "no --rawlog given").
  std::string worldUnknownBecause = "no rawlog given";
};

/// What writeReport wrote.
struct ReportSummary
{
  std::vector<std::string> filesWritten;  ///< Paths, in the order written.
  std::vector<FigureOutcome> figures;     ///< Every figure, drawn or left out.
  std::vector<std::string> sceneObjects;  ///< Names of the objects in scene.3Dscene.
};

/// Draws every figure the folder's files allow (map.png, trajectories.png, innovations.png,
/// pose_error.png, detections.png), exports scene.3Dscene, and writes report.html and report.md,
/// each file atomically, into the folder. Throws ReportInputError for a missing folder or a
/// malformed input file; a missing input file only leaves out what needs it.
ReportSummary writeReport(const ReportInputs& inputs);

/// The same from a folder's contents already in memory (`folder.path` names where the report
/// goes; the pipeline hands its results over this way instead of reading them back).
ReportSummary writeReport(const ReportInputs& inputs, const ResultFolder& folder);

/// The report's text (tables, figure captions, notes) for a folder and its figures.
Document buildDocument(const ResultFolder& folder, const ReportInputs& inputs,
                       const std::vector<FigureOutcome>& figures,
                       const std::vector<std::string>& sceneObjects);

}  // namespace sonarslam::report

#include "figures/figures.h"
#include "sections.h"

#include <sonarslam/core/atomic_file.h>
#include <sonarslam/report/report_document.h>
#include <sonarslam/report/report_writer.h>
#include <sonarslam/report/result_folder.h>
#include "report/scene_export.h"

#include <filesystem>

namespace sonarslam::report
{
namespace
{
std::string worldStatus(const ReportInputs& inputs)
{
  if (!inputs.world) return "True world: not known (" + inputs.worldUnknownBecause + ").";
  return "True world: " + std::to_string(inputs.world->walls.size()) + " walls and " +
         std::to_string(inputs.world->reflectors.size()) +
         " point reflectors, from the simulator's scenario.";
}
}  // namespace

Document buildDocument(const ResultFolder& folder, const ReportInputs& inputs,
                       const std::vector<FigureOutcome>& figures,
                       const std::vector<std::string>& sceneObjects)
{
  Document document;
  document.title =
      "sonarslam comparison report: " + std::filesystem::path(folder.path).filename().string();
  document.sections = {inputsSection(folder, worldStatus(inputs)),
                       finalPoseErrorSection(folder),
                       trajectoryAccuracySection(folder),
                       comparisonSection(folder),
                       consistencySection(folder),
                       mapAndSolverSection(folder),
                       detectionSection(folder),
                       figuresSection(figures),
                       sceneSection(sceneObjects),
                       appendixSection(folder)};
  return document;
}

ReportSummary writeReport(const ReportInputs& inputs) { return writeReport(inputs, readResultFolder(inputs.folder)); }

ReportSummary writeReport(const ReportInputs& inputs, const ResultFolder& folder)
{
  const TrueWorld* world = inputs.world ? &*inputs.world : nullptr;
  const FigureContext context{folder, world, inputs.worldUnknownBecause};
  ReportSummary summary;
  for (const auto draw : {drawMapFigure, drawTrajectoriesFigure, drawInnovationsFigure,
                          drawPoseErrorFigure, drawDetectionsFigure})
  {
    summary.figures.push_back(draw(context));
    if (summary.figures.back().figure)
      summary.filesWritten.push_back(context.outputPath(summary.figures.back().file));
  }
  const std::string scenePath = context.outputPath("scene.3Dscene");
  summary.sceneObjects = writeScene(scenePath, folder, world);
  summary.filesWritten.push_back(scenePath);

  const Document document = buildDocument(folder, inputs, summary.figures, summary.sceneObjects);
  for (const auto& [file, text] : {std::pair{"report.html", renderHtml(document)},
                                   std::pair{"report.md", renderMarkdown(document)}})
  {
    writeTextFileAtomically(context.outputPath(file), text);
    summary.filesWritten.push_back(context.outputPath(file));
  }
  return summary;
}

}  // namespace sonarslam::report

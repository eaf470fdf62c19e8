// batch.md and batch.html: the summary of a batch as one report::Document rendered twice.

#include "batch_document.h"

#include <sonarslam/core/atomic_file.h>
#include <sonarslam/report/report_document.h>

#include <filesystem>
#include <set>

namespace fs = std::filesystem;

namespace sonarslam::batch
{
namespace
{
using report::Document;
using report::FigureBlock;
using report::Note;
using report::Paragraph;
using report::Section;
using report::Table;

std::string settingsText(const Aggregate& aggregate, const std::string& id)
{
  std::string text;
  if (aggregate.settings.count(id))
    for (const auto& s : aggregate.settings.at(id))
      text += (text.empty() ? "" : ", ") + s.section + "." + s.key + " = " + s.value;
  return text.empty() ? "-" : text;
}

std::string cell(const std::optional<double>& value, const std::string& column)
{
  const std::string text = formatMetric(value, column);
  return text.empty() ? "-" : text;
}

Section summarySection(const Aggregate& aggregate)
{
  std::size_t ok = 0, failed = 0, skipped = 0;
  double seconds = 0;
  std::set<std::string> logs;
  for (const auto& row : aggregate.rows)
  {
    ok += row.status == "ok";
    failed += row.status == "failed";
    skipped += row.status == "skipped";
    seconds += row.seconds;
    logs.insert(row.log);
  }
  Section section{"Summary", {}};
  section.blocks.push_back(Paragraph{
      std::to_string(aggregate.rows.size()) + " jobs (" + std::to_string(logs.size()) +
      " logs x " + std::to_string(aggregate.configurationIds.size()) + " configurations): " +
      std::to_string(ok) + " ok, " + std::to_string(failed) + " failed, " +
      std::to_string(skipped) + " skipped (complete from an earlier run). Job time in all: " +
      formatMetric(seconds, "ekf_optimum_ratio") + " s. Job list " + aggregate.jobListIdentity +
      "."});
  Table table{"Metrics over the jobs that have them (ATE in metres, final errors in mm and "
              "degrees; ratio = EKF ATE / smoother ATE)",
              {"metric", "jobs", "median", "mean", "min", "max"},
              {}};
  for (const auto& s : summarise(aggregate.rows))
    table.rows.push_back({s.column, std::to_string(s.count), cell(s.median, s.column),
                          cell(s.mean, s.column), cell(s.min, s.column), cell(s.max, s.column)});
  section.blocks.push_back(table);
  return section;
}

Section rankingSection(const Aggregate& aggregate, const std::vector<BatchFigure>& figures)
{
  Section section{"Configurations ranked by the median of " + aggregate.rankBy + " over the logs",
                  {}};
  Table table{"Best first; worst = the least favourable log", {"rank", "config_id", "settings",
              "logs", "failed", "median", "mean", "worst"}, {}};
  int rank = 0;
  for (const auto& r : rankConfigurations(aggregate))
    table.rows.push_back({std::to_string(++rank), r.configId, settingsText(aggregate, r.configId),
                          std::to_string(r.logs), std::to_string(r.failed),
                          cell(r.median, aggregate.rankBy), cell(r.mean, aggregate.rankBy),
                          cell(r.worst, aggregate.rankBy)});
  section.blocks.push_back(table);
  for (const auto& f : figures)
    if (f.file == "batch_configurations.png")
    {
      if (f.omittedBecause.empty())
        section.blocks.push_back(FigureBlock{f.file, f.title, f.caption});
      else
        section.blocks.push_back(Note{f.title + ": not drawn: " + f.omittedBecause});
    }
  return section;
}

Section figureSection(const std::vector<BatchFigure>& figures)
{
  Section section{"Figures", {}};
  for (const auto& f : figures)
  {
    if (f.file == "batch_configurations.png") continue;
    if (f.omittedBecause.empty())
      section.blocks.push_back(FigureBlock{f.file, f.title, f.caption});
    else
      section.blocks.push_back(Note{f.title + ": not drawn: " + f.omittedBecause});
  }
  return section;
}

Section failuresSection(const Aggregate& aggregate)
{
  Section section{"Failed jobs", {}};
  Table table{"Each failed job and its error", {"log", "config_id", "error"}, {}};
  for (const auto& row : aggregate.rows)
    if (row.status == "failed") table.rows.push_back({row.log, row.configId, row.error});
  if (table.rows.empty())
    section.blocks.push_back(Paragraph{"None."});
  else
    section.blocks.push_back(table);
  return section;
}

Section jobsSection(const Aggregate& aggregate)
{
  Section section{"Jobs", {}};
  const std::vector<std::string> columns = {"ate_rmse_m.odometry", "ate_rmse_m.ekf",
                                            "ate_rmse_m.smoother", "ekf_optimum_ratio",
                                            "landmarks.points",    "landmarks.lines"};
  Table table{"One row per job (batch.csv has every column)",
              {"log", "config_id", "status", "steps", "seconds"},
              {}};
  for (const auto& c : columns) table.header.push_back(c);
  for (const auto& row : aggregate.rows)
  {
    std::vector<std::string> cells = {row.log, row.configId, row.status, std::to_string(row.steps),
                                      formatMetric(row.seconds, "ekf_optimum_ratio")};
    for (const auto& c : columns) cells.push_back(cell(row.metrics.at(c), c));
    table.rows.push_back(cells);
  }
  section.blocks.push_back(table);
  return section;
}
}  // namespace

void writeBatchDocument(const Aggregate& aggregate, const std::string& outDir)
{
  const auto figures = drawBatchFigures(aggregate, outDir);
  Document document{"sonarslam batch", {}};
  document.sections.push_back(summarySection(aggregate));
  document.sections.push_back(rankingSection(aggregate, figures));
  document.sections.push_back(figureSection(figures));
  document.sections.push_back(failuresSection(aggregate));
  document.sections.push_back(jobsSection(aggregate));
  writeTextFileAtomically((fs::path(outDir) / "batch.md").string(), report::renderMarkdown(document));
  writeTextFileAtomically((fs::path(outDir) / "batch.html").string(), report::renderHtml(document));
}

}  // namespace sonarslam::batch

#include "plot/legend.h"
#include "plot/axes.h"
#include "plot/style.h"

namespace sonarslam::report::plot
{
namespace
{
constexpr int kSampleWidth = 30, kGap = 8, kEntrySpacing = 28;

int entryWidth(const LegendEntry& entry)
{
  int baseline = 0;
  return kSampleWidth + kGap + cv::getTextSize(entry.label, kFont, kTickScale, 1, &baseline).width;
}

void drawEntry(cv::Mat& image, const LegendEntry& entry, int u, int v)
{
  switch (entry.marker)
  {
    case Marker::Line:
      cv::line(image, {u, v}, {u + kSampleWidth, v}, entry.colour, 2, cv::LINE_AA);
      break;
    case Marker::Dot:
      cv::circle(image, {u + kSampleWidth / 2, v}, 4, entry.colour, cv::FILLED, cv::LINE_AA);
      break;
    case Marker::Square:
      cv::rectangle(image, {u + kSampleWidth / 2 - 5, v - 5}, {u + kSampleWidth / 2 + 5, v + 5},
                    entry.colour, 2);
      break;
  }
  drawText(image, entry.label, u + kSampleWidth + kGap, v + 5, kTickScale, kBlack);
}

/// Splits the entries into rows no wider than `width` pixels.
std::vector<std::vector<const LegendEntry*>> rowsOf(const std::vector<LegendEntry>& entries,
                                                    int width)
{
  std::vector<std::vector<const LegendEntry*>> rows(1);
  int used = 0;
  for (const auto& entry : entries)
  {
    const int needed = entryWidth(entry) + (rows.back().empty() ? 0 : kEntrySpacing);
    if (!rows.back().empty() && used + needed > width)
    {
      rows.emplace_back();
      used = 0;
    }
    used += entryWidth(entry) + (rows.back().empty() ? 0 : kEntrySpacing);
    rows.back().push_back(&entry);
  }
  return rows;
}
}  // namespace

void drawLegend(cv::Mat& image, const std::vector<LegendEntry>& entries)
{
  if (entries.empty()) return;
  const auto rows = rowsOf(entries, image.cols - kMarginLeft - kMarginRight);
  const int rowHeight = kLegendBandHeight / 2;
  const int bandTop = image.rows - kLegendBandHeight + (rows.size() == 1 ? rowHeight / 2 : 0);
  for (std::size_t r = 0; r < rows.size() && r < 2; ++r)
  {
    int width = 0;
    for (const auto* entry : rows[r]) width += entryWidth(*entry) + (width ? kEntrySpacing : 0);
    int u = (image.cols - width) / 2;
    const int v = bandTop + static_cast<int>(r) * rowHeight + rowHeight / 2;
    for (const auto* entry : rows[r])
    {
      drawEntry(image, *entry, u, v);
      u += entryWidth(*entry) + kEntrySpacing;
    }
  }
}

}  // namespace sonarslam::report::plot

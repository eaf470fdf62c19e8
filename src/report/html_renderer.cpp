// The report as one HTML page: inline CSS, no scripts, figures as <img> of the PNGs beside it.

#include <sonarslam/report/report_document.h>

#include <sstream>

namespace sonarslam::report
{
namespace
{
std::string escaped(const std::string& text)
{
  std::string out;
  for (const char c : text) switch (c)
    {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  return out;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; max-width: 1250px; margin: 2em auto; color: #222; line-height: 1.4; }
h1 { border-bottom: 2px solid #444; }
h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; }
caption { caption-side: top; text-align: left; font-style: italic; padding-bottom: 0.3em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.7em; }
th { background: #eee; }
td { text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ccc; }
figcaption { font-size: 0.95em; color: #333; }
.note { background: #fff6dd; border-left: 4px solid #e0a800; padding: 0.4em 0.8em; }
pre { background: #f4f4f4; padding: 0.8em; overflow-x: auto; }
)";

struct BlockWriter
{
  std::ostringstream& out;

  void operator()(const Paragraph& p) { out << "<p>" << escaped(p.text) << "</p>\n"; }
  void operator()(const Note& n) { out << "<p class=\"note\">" << escaped(n.text) << "</p>\n"; }
  void operator()(const Preformatted& p) { out << "<pre>" << escaped(p.text) << "</pre>\n"; }
  void operator()(const FigureBlock& f)
  {
    out << "<figure><img src=\"" << escaped(f.file) << "\" alt=\"" << escaped(f.title)
        << "\"><figcaption><b>" << escaped(f.title) << ".</b> " << escaped(f.caption)
        << "</figcaption></figure>\n";
  }
  void operator()(const Table& t)
  {
    out << "<table>\n<caption>" << escaped(t.caption) << "</caption>\n<tr>";
    for (const auto& cell : t.header) out << "<th>" << escaped(cell) << "</th>";
    out << "</tr>\n";
    for (const auto& row : t.rows)
    {
      out << "<tr>";
      for (const auto& cell : row)
        out << (isNumericCell(cell) ? "<td class=\"num\">" : "<td>") << escaped(cell) << "</td>";
      out << "</tr>\n";
    }
    out << "</table>\n";
  }
};
}  // namespace

std::string renderHtml(const Document& document)
{
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << escaped(document.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n"
      << "<h1>" << escaped(document.title) << "</h1>\n";
  BlockWriter writer{out};
  for (const auto& section : document.sections)
  {
    out << "<h2>" << escaped(section.heading) << "</h2>\n";
    for (const auto& block : section.blocks) std::visit(writer, block);
  }
  out << "</body>\n</html>\n";
  return out.str();
}

}  // namespace sonarslam::report

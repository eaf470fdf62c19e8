// The report in Markdown (GitHub flavour): the same blocks as the HTML page.

#include <sonarslam/report/report_document.h>

#include <sstream>

namespace sonarslam::report
{
namespace
{
/// A table cell: '|' would end the cell and a newline the row.
std::string cell(const std::string& text)
{
  std::string out;
  for (const char c : text)
  {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

/// A column whose cells are all numbers (and not empty) is right-aligned.
bool numericColumn(const Table& table, std::size_t column)
{
  if (table.rows.empty()) return false;
  for (const auto& row : table.rows)
    if (!isNumericCell(row[column])) return false;
  return true;
}

struct BlockWriter
{
  std::ostringstream& out;

  void operator()(const Paragraph& p) { out << p.text << "\n\n"; }
  void operator()(const Note& n) { out << "> **Note:** " << n.text << "\n\n"; }
  void operator()(const Preformatted& p) { out << "```\n" << p.text << "\n```\n\n"; }
  void operator()(const FigureBlock& f)
  {
    out << "![" << f.title << "](" << f.file << ")\n\n*" << f.title << ".* " << f.caption << "\n\n";
  }
  void operator()(const Table& t)
  {
    out << "*" << t.caption << "*\n\n|";
    for (const auto& c : t.header) out << " " << cell(c) << " |";
    out << "\n|";
    for (std::size_t i = 0; i < t.header.size(); ++i)
      out << (numericColumn(t, i) ? " ---: |" : " --- |");
    out << "\n";
    for (const auto& row : t.rows)
    {
      out << "|";
      for (const auto& c : row) out << " " << cell(c) << " |";
      out << "\n";
    }
    out << "\n";
  }
};
}  // namespace

std::string renderMarkdown(const Document& document)
{
  std::ostringstream out;
  out << "# " << document.title << "\n\n";
  BlockWriter writer{out};
  for (const auto& section : document.sections)
  {
    out << "## " << section.heading << "\n\n";
    for (const auto& block : section.blocks) std::visit(writer, block);
  }
  return out.str();
}

}  // namespace sonarslam::report

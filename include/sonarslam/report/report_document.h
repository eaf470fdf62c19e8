#pragma once
/// The report as a document: sections of paragraphs, tables, figures and notes. Built once and
/// rendered twice (HTML and Markdown), so both files always say the same thing.

#include <string>
#include <variant>
#include <vector>

namespace sonarslam::report
{
/// A paragraph of plain text.
struct Paragraph
{
  std::string text;
};

/// A table with a caption; every row has as many cells as the header.
struct Table
{
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// A PNG figure beside the report, with a caption saying what it shows.
struct FigureBlock
{
  std::string file;  ///< Name of the PNG in the result folder.
  std::string title;
  std::string caption;
};

/// Something the report had to leave out, and why (a missing input file, say).
struct Note
{
  std::string text;
};

/// Text shown verbatim in a monospace block (the configuration of the run).
struct Preformatted
{
  std::string text;
};

using Block = std::variant<Paragraph, Table, FigureBlock, Note, Preformatted>;

/// A titled section of the report.
struct Section
{
  std::string heading;
  std::vector<Block> blocks;
};

/// The whole report.
struct Document
{
  std::string title;
  std::vector<Section> sections;
};

/// True for a cell that reads as a number ("12", "-0.5", "3e+05", "91.7 %") or "-" (no value):
/// such columns are right-aligned so that digits line up.
bool isNumericCell(const std::string& cell);

/// A complete HTML page with inline CSS and no scripts; figures are <img> of the PNG files.
std::string renderHtml(const Document& document);
/// The same content in Markdown (GitHub flavour tables); figures are image links.
std::string renderMarkdown(const Document& document);

}  // namespace sonarslam::report

// The report: reads results files only (DIR/rate.json from `mdnpg rate`, DIR/check.json from
// `mdnpg check --json`, and generic figure / table / heat-map files DIR/experiments/*.json in the
// format of reports/FORMAT.md) and writes a self-contained DIR2/report.html (figures inlined as
// base64 SVG data, no external reference), DIR2/report.md and DIR2/figures/<name>.{svg,png,pdf,dat,gp}.
// Every string taken from a file goes through escape_html / escape_markdown / escape_gnuplot.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "mdnpg/reports/plot.hpp"

namespace mdnpg::reports {

/// A results file that does not have the documented format: names the file, the field (JSON
/// pointer), the value and the violated constraint. The CLI maps it to exit code 2.
class ReportInputError : public std::invalid_argument {
 public:
  ReportInputError(std::string file, std::string field, std::string value, std::string constraint);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& constraint() const { return constraint_; }

 private:
  std::string file_, field_, value_, constraint_;
};

struct Table {
  std::string id, title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  ///< cells as text
};

/// One block of the report, in order: a section heading, a paragraph, a figure, a heat map or a table.
struct Block {
  enum class Kind { Heading, Paragraph, Figure, Heatmap, Table };
  Kind kind = Kind::Paragraph;
  std::string text;      ///< heading / paragraph / figure caption (plain text; escaped on output)
  Figure figure;
  Heatmap heatmap;
  Table table;
};

struct ReportData {
  std::string in_dir;
  std::vector<std::string> inputs;  ///< the files read (relative to in_dir)
  std::vector<Block> blocks;
};

/// Reads and validates every input (throws ReportInputError; nothing is written). Throws
/// ReportInputError for a missing folder or a folder without any results file.
ReportData load_report(const std::string& in_dir);

/// The generic figure / table / heat-map files (FORMAT.md) directly in `dir` (e.g. a demo's
/// output folder), under one heading; files without a "kind" (raw data) are skipped. Throws
/// ReportInputError like load_report.
ReportData load_generic_results(const std::string& dir, const std::string& heading_text);

struct ReportOutput {
  std::vector<std::string> files;     ///< written, relative to out_dir
  std::vector<std::string> warnings;  ///< e.g. a figure gnuplot could not render
  int figures = 0, rendered = 0;
};

/// Renders the figures into out_dir/figures and writes report.html and report.md.
ReportOutput write_report(const ReportData& data, const std::string& out_dir);

/// Standard base64 (RFC 4648, with padding).
std::string base64(const std::string& bytes);

}  // namespace mdnpg::reports

// The report's sections (internal to mdnpg::reports): each turns one kind of results file into
// blocks (report.hpp). load.cpp calls them in the report's order; the writers (writers.hpp) turn
// the blocks into HTML and Markdown.
//   summary      section_summary.cpp      the findings at a glance (rate slopes, failing and vacuous claims)
//   checks       section_checks.cpp       check.json: the statements table and their witnesses
//   rate         section_rate.cpp         rate.json (rate_document.hpp): rate and speedup plots, Fisher heat maps, fits
//   experiments  section_experiments.cpp  experiments/*.json: generic figures, tables, heat maps
#pragma once

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mdnpg/reports/rate_document.hpp"
#include "mdnpg/reports/report.hpp"

namespace mdnpg::reports::detail {

Block heading(const std::string& text);
Block paragraph(const std::string& text);
/// A number as the report shows it: `digits` significant digits ("%.*g"), "n/a" when not finite.
std::string fmt(double x, int digits = 4);
/// A table cell of a results file: strings as they are, numbers with 6 significant digits, null empty.
std::string cell_text(const nlohmann::json& v);
/// A figure's caption: its title, then the document's notes (what is drawn, how, from what).
std::string caption(const std::string& title, const std::string& notes);
/// The claimed exponent as text: a fraction p/q with q <= 12 when it is one (-2/3), else 4 digits.
std::string exponent_text(double exponent);

/// One rate section of the report: rate.json of `mdnpg rate` (the practical schedule) or
/// rate-theorem/rate.json (the theorem schedule). `prefix` keeps its figure and table names apart.
struct RateSection {
  std::string heading;
  std::string prefix;  ///< "" or e.g. "theorem_": figures <prefix>rate_<topology>, <prefix>speedup_<topology>, ...
};
void rate_blocks(const RateDocument& d, const RateSection& section, std::vector<Block>& blocks);

/// check.json (validated here: throws ReportInputError naming `file`).
void check_blocks(const nlohmann::json& j, const std::string& file, std::vector<Block>& blocks);
/// The in-report anchor of statement k (0-based) of check.json: generated from the index, never
/// from the file, so it needs no escaping. The checks table and the summary both link to it.
std::string witness_anchor(std::size_t k);

/// The report's first section, from the documents already read (null: absent) and check.json
/// already validated by check_blocks.
std::vector<Block> overview_blocks(const RateDocument* rate, const RateDocument* rate_theorem,
                                   const RateDocument* rate_same_model, const nlohmann::json* check);

/// One generic document (figure, table or heat map) at JSON pointer `path` of `file`; `names`
/// holds the figure stems used so far (duplicates get a suffix).
void experiment_block(const nlohmann::json& j, const std::string& file, const std::string& path,
                      std::set<std::string>& names, std::vector<Block>& blocks);

}  // namespace mdnpg::reports::detail

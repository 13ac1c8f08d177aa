// Reading the results files of a report (report.hpp load_report, load_generic_results): which
// files, in which order, into which sections (sections.hpp); everything is validated here, before
// anything is written.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>

#include "json_reader.hpp"
#include "mdnpg/reports/rate_document.hpp"
#include "mdnpg/reports/report.hpp"
#include "sections.hpp"

namespace mdnpg::reports {
namespace fs = std::filesystem;
using detail::json;

namespace {
/// The file names of an index document ({"kind": "index", "files": [...]}, FORMAT.md).
std::vector<std::string> index_entries(const json& doc, const std::string& name) {
  const detail::Reader r{name};
  const auto& list = r.at(doc, "", "files");
  if (!list.is_array()) r.fail("/files", list, "an array of file names");
  std::vector<std::string> order;
  for (std::size_t q = 0; q < list.size(); ++q) {
    const std::string f = list[q].is_string() ? list[q].get<std::string>() : "";
    if (f.empty() ||
        f.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") != std::string::npos ||
        f.size() < 6 || f.compare(f.size() - 5, 5, ".json") != 0)
      r.fail("/files/" + std::to_string(q), list[q], "a file name [A-Za-z0-9_.-]+.json in the same folder");
    order.push_back(f);
  }
  return order;
}

bool is_index(const json& j) { return j.is_object() && j.contains("kind") && j.at("kind") == "index"; }

void load_generic_folder(const fs::path& base, const std::string& sub, const std::string& heading_text,
                         bool skip_untyped, ReportData& d) {
  const fs::path folder = sub.empty() ? base : base / sub;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  // An index document orders the files it names first, in its order (names not present are
  // skipped: a partial run); the rest follow by name.
  std::vector<json> docs(files.size());
  std::vector<std::string> file_names(files.size());
  std::vector<std::string> order;
  for (std::size_t k = 0; k < files.size(); ++k) {
    file_names[k] = sub.empty() ? files[k].filename().string() : sub + "/" + files[k].filename().string();
    docs[k] = detail::parse_file(files[k], file_names[k]);
    if (!is_index(docs[k])) continue;
    for (auto& f : index_entries(docs[k], file_names[k])) order.push_back(std::move(f));
  }
  std::vector<std::size_t> sequence;
  for (const auto& f : order)
    for (std::size_t k = 0; k < files.size(); ++k)
      if (files[k].filename().string() == f && std::find(sequence.begin(), sequence.end(), k) == sequence.end())
        sequence.push_back(k);
  for (std::size_t k = 0; k < files.size(); ++k)
    if (std::find(sequence.begin(), sequence.end(), k) == sequence.end()) sequence.push_back(k);
  bool headed = false;
  std::set<std::string> names;
  for (const std::size_t k : sequence) {
    const std::string& name = file_names[k];
    const json& j = docs[k];
    if (is_index(j)) {
      d.inputs.push_back(name);
      continue;
    }
    // Folders of other producers (the demos) also hold raw data files without a "kind": skipped there.
    if (skip_untyped && !(j.is_array() || (j.is_object() && j.contains("kind")))) continue;
    if (!headed && !heading_text.empty()) d.blocks.push_back(detail::heading(heading_text));
    headed = true;
    if (j.is_array()) {
      for (std::size_t q = 0; q < j.size(); ++q)
        detail::experiment_block(j[q], name, "/" + std::to_string(q), names, d.blocks);
    } else {
      detail::experiment_block(j, name, "", names, d.blocks);
    }
    d.inputs.push_back(name);
  }
}

/// Validates the figures now, so that nothing is written for an invalid input.
void validate_blocks(const std::string& in_dir, const ReportData& d) {
  for (const auto& b : d.blocks) {
    try {
      if (b.kind == Block::Kind::Figure) validate(b.figure);
      if (b.kind == Block::Kind::Heatmap) validate(b.heatmap);
    } catch (const std::invalid_argument& e) {
      throw ReportInputError(in_dir, "figure", b.figure.name + b.heatmap.name, e.what());
    }
  }
}

/// DIR/<name> as a rate document and its section, when the file exists.
std::optional<RateDocument> load_rate(const fs::path& dir, const std::string& name, const detail::RateSection& section,
                                      ReportData& d) {
  if (!fs::exists(dir / name)) return std::nullopt;
  RateDocument doc = rate_document_from_json(detail::parse_file(dir / name, name), name);
  detail::rate_blocks(doc, section, d.blocks);
  d.inputs.push_back(name);
  return doc;
}
}  // namespace

ReportData load_report(const std::string& in_dir) {
  ReportData d;
  d.in_dir = in_dir;
  if (!fs::is_directory(in_dir)) throw ReportInputError(in_dir, "--in", in_dir, "an existing folder");
  const fs::path dir(in_dir);
  const auto rate = load_rate(dir, "rate.json", {"Rate study", ""}, d);
  const auto rate_theorem =
      load_rate(dir, "rate-theorem/rate.json",
                {"Rate study with the Theorem's own constants (mdnpg rate --schedule theorem)", "theorem_"}, d);
  const auto rate_same = load_rate(
      dir, "rate-same-model/rate.json",
      {"Rate study on identical tasks (mdnpg rate --same-model): the slope in n is the speedup alone", "same_model_"},
      d);
  json check;
  if (fs::exists(dir / "check.json")) {
    check = detail::parse_file(dir / "check.json", "check.json");
    detail::check_blocks(check, "check.json", d.blocks);
    d.inputs.push_back("check.json");
  }
  if (rate || rate_theorem || !check.is_null()) {
    auto ov = detail::overview_blocks(rate ? &*rate : nullptr, rate_theorem ? &*rate_theorem : nullptr,
                                      rate_same ? &*rate_same : nullptr, check.is_null() ? nullptr : &check);
    d.blocks.insert(d.blocks.begin(), ov.begin(), ov.end());
  }
  if (fs::is_directory(dir / "experiments")) load_generic_folder(dir, "experiments", "Experiments", false, d);
  if (d.inputs.empty())
    throw ReportInputError(in_dir, "--in", in_dir,
                           "a folder with rate.json, rate-theorem/rate.json, check.json or experiments/*.json");
  validate_blocks(in_dir, d);
  return d;
}

ReportData load_generic_results(const std::string& dir, const std::string& heading_text) {
  ReportData d;
  d.in_dir = dir;
  if (!fs::is_directory(dir)) throw ReportInputError(dir, "folder", dir, "an existing folder");
  load_generic_folder(fs::path(dir), "", heading_text, true, d);
  if (d.inputs.empty())
    throw ReportInputError(dir, "folder", dir, "a folder with figure, table or heatmap files (*.json)");
  validate_blocks(dir, d);
  return d;
}

}  // namespace mdnpg::reports

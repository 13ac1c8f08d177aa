// The rate study's sweep (rate_sweep.hpp): the cells on a work queue (parallel_map), each cell's
// file written as it finishes and read back on a rerun (the cache), then the fits and the Fisher
// snapshot.
#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/json_input.hpp"
#include "mdnpg/verify/files.hpp"
#include "mdnpg/verify/parallel_map.hpp"
#include "mdnpg/verify/rate_io.hpp"

namespace mdnpg::verify {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {
json cell_key(const RateCell& c) {
  return {{"algorithm", to_string(c.algorithm)},
          {"topology", c.topology},
          {"agents", c.agents},
          {"iterations", c.iterations},
          {"seed_index", c.seed_index}};
}

/// A finished cell read back, or nullopt when absent, unreadable or of another study.
std::optional<CellResult> read_cell(const std::string& path, const json& fingerprint, const RateCell& cell,
                                    bool* invalid) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  try {
    const json j = parse_json_limited(std::string(std::istreambuf_iterator<char>(f), {}), path);
    if (!j.contains("code") || j.at("code") != cell_code_version() || j.at("study") != fingerprint ||
        j.at("cell") != cell_key(cell)) {
      *invalid = true;
      return std::nullopt;
    }
    auto r = cell_from_json(j.at("result"));
    if (cell_key(r.cell) != cell_key(cell)) {
      *invalid = true;
      return std::nullopt;
    }
    return r;
  } catch (const std::exception&) {
    *invalid = true;
    return std::nullopt;
  }
}

/// Costliest cells first (cost ~ T n^2: the exact global gradient at every copy), so that the
/// last cells to finish are short; the order does not change any result.
std::vector<std::size_t> costliest_first(const std::vector<RateCell>& cells) {
  std::vector<std::size_t> order(cells.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto cost = [&](const RateCell& c) { return static_cast<double>(c.iterations) * (c.agents * c.agents + 1); };
    return cost(cells[a]) > cost(cells[b]);
  });
  return order;
}

/// The cell of the Fisher snapshot: the first algorithm's smallest n, then largest T, seed 0.
RateCell fisher_cell(const std::vector<RateCell>& cells) {
  RateCell fc = cells.front();
  for (const auto& c : cells)
    if (c.algorithm == fc.algorithm && c.seed_index == 0 &&
        (c.agents < fc.agents || (c.agents == fc.agents && c.iterations > fc.iterations)))
      fc = c;
  return fc;
}
}  // namespace

RateStudyResult run_rate_study(const RateStudyOptions& o, const std::string& out_dir, const RateProgress& progress) {
  validate(o);
  const auto cells = enumerate_cells(o);
  const fs::path dir = fs::path(out_dir) / "cells";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw InvalidInput(out_dir, "output folder", "", out_dir, "a folder that can be created (" + ec.message() + ")");
  const json fp = study_fingerprint(o);
  const auto order = costliest_first(cells);
  RateStudyResult out;
  std::vector<CellResult> results(cells.size());
  std::vector<char> from_disk(cells.size(), 0), invalid(cells.size(), 0);
  int done = 0;
  const int total = static_cast<int>(cells.size());
  parallel_map(
      order.size(), o.threads,
      [&](std::size_t k) {
        const std::size_t i = order[k];
        const auto& cell = cells[i];
        const std::string path = (dir / (cell.id() + ".json")).string();
        bool bad = false;
        auto r = read_cell(path, fp, cell, &bad);
        from_disk[i] = r.has_value();
        invalid[i] = bad;
        if (!r) {
          r = run_cell(o, cell);
          const json j = {
              {"code", cell_code_version()}, {"study", fp}, {"cell", cell_key(cell)}, {"result", to_json(*r)}};
          write_file_atomically(path, j.dump(1) + "\n");
        }
        results[i] = *r;
      },
      [&](std::size_t k) {  // under the queue's lock
        ++done;
        if (from_disk[order[k]]) ++out.cells_from_disk;
        if (invalid[order[k]]) ++out.cells_recomputed_invalid;
        if (progress) progress(done, total, out.cells_from_disk);
      });
  out.cells = std::move(results);
  out.fits = fit_rates(o, out.cells);
  out.fisher = fisher_at_end(o, fisher_cell(cells));
  return out;
}

}  // namespace mdnpg::verify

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
#include <thread>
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

/// The file of a finished cell (DIR/cells/<id>.json), as read_cell reads it back.
json cell_file(const json& fingerprint, const RateCell& cell, const CellResult& r) {
  return {{"code", cell_code_version()}, {"study", fingerprint}, {"cell", cell_key(cell)}, {"result", to_json(r)}};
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

namespace {
/// The sweep over the processes of `procs` (size > 1): rounds of K x threads cells in
/// costliest-first order, position p of a round to rank p mod K; after each round rank 0
/// gathers the finished cell files, writes them and reads their results back (so an interrupted
/// sweep resumes from the last round, and every result goes through the bytes a serial run
/// writes and a resumed one reads). Only rank 0 returns the cells; the others return none.
void distributed_sweep(const RateStudyOptions& o, const std::vector<RateCell>& cells,
                       const std::vector<std::size_t>& order, const fs::path& dir, const json& fp,
                       const core::ProcessGroup& procs, const RateProgress& progress, RateStudyResult& out) {
  const auto K = static_cast<std::size_t>(procs.size()), me = static_cast<std::size_t>(procs.rank());
  // The rounds must be the same in every process: with --threads 0 ("all cores") every process
  // takes rank 0's core count, whatever its own machine has.
  const std::size_t local_threads =
      o.threads > 0 ? static_cast<std::size_t>(o.threads) : std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::stoul(procs.all_gather(std::to_string(local_threads)).front());
  const std::size_t per_round = K * threads;
  out.cells.assign(me == 0 ? cells.size() : 0, CellResult{});
  int done = 0;
  for (std::size_t start = 0; start < order.size(); start += per_round) {
    std::vector<std::size_t> mine;
    for (std::size_t p = start + me; p < std::min(order.size(), start + per_round); p += K) mine.push_back(order[p]);
    std::vector<json> finished(mine.size());
    // A cell that throws ends every process (the command's error handling, verify/cli/main.cpp).
    parallel_map(mine.size(), o.threads, [&](std::size_t k) {
      const std::size_t i = mine[k];
      const std::string path = (dir / (cells[i].id() + ".json")).string();
      bool bad = false;
      auto r = read_cell(path, fp, cells[i], &bad);
      const bool from_disk = r.has_value();
      if (!r) r = run_cell(o, cells[i]);
      const json file = cell_file(fp, cells[i], *r);
      finished[k] = {{"index", i}, {"from_disk", from_disk}, {"invalid", bad}, {"file", file.dump(1) + "\n"}};
    });
    const auto gathered = procs.gather(json(finished).dump());
    for (const auto& text : gathered)  // rank 0 only: every process's finished cells
      for (const auto& item : json::parse(text)) {
        const auto i = item.at("index").get<std::size_t>();
        const auto file = item.at("file").get<std::string>();
        const auto path = (dir / (cells[i].id() + ".json")).string();
        // A cell read back from a disk rank 0 shares is already there; one read back elsewhere is written.
        if (!item.at("from_disk").get<bool>() || !fs::exists(path)) write_file_atomically(path, file);
        out.cells[i] = cell_from_json(json::parse(file).at("result"));
        if (item.at("from_disk").get<bool>()) ++out.cells_from_disk;
        if (item.at("invalid").get<bool>()) ++out.cells_recomputed_invalid;
        if (progress) progress(++done, static_cast<int>(cells.size()), out.cells_from_disk);
      }
  }
}
}  // namespace

RateStudyResult run_rate_study(const RateStudyOptions& o, const std::string& out_dir, const RateProgress& progress,
                               const core::ProcessGroup& procs) {
  validate(o);
  const auto cells = enumerate_cells(o);
  const fs::path dir = fs::path(out_dir) / "cells";
  std::error_code ec;
  if (procs.rank() == 0) fs::create_directories(dir, ec);  // only rank 0 writes
  if (ec)
    throw InvalidInput(out_dir, "output folder", "", out_dir, "a folder that can be created (" + ec.message() + ")");
  const json fp = study_fingerprint(o);
  const auto order = costliest_first(cells);
  RateStudyResult out;
  if (procs.size() > 1) {
    distributed_sweep(o, cells, order, dir, fp, procs, progress, out);
    if (procs.rank() != 0) return out;  // rank 0 fits and writes
    out.fits = fit_rates(o, out.cells);
    out.fisher = fisher_at_end(o, fisher_cell(cells));
    out.controls = run_rate_controls(o);
    if (carries_variance_study(o)) out.variance = run_variance_study(o);
    return out;
  }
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
          const json j = cell_file(fp, cell, *r);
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
  out.controls = run_rate_controls(o);
  if (carries_variance_study(o)) out.variance = run_variance_study(o);
  return out;
}

}  // namespace mdnpg::verify

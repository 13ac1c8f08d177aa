// The rate study's sweep (rate.hpp): every cell on a work queue (parallel_map.hpp), each cell's
// file DIR/cells/<id>.json written as it finishes and read back on a rerun, then the fits and the
// Fisher snapshot.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mdnpg/core/processes.hpp"
#include "mdnpg/verify/rate_controls.hpp"
#include "mdnpg/verify/rate_fit.hpp"

namespace mdnpg::verify {

struct RateStudyResult {
  std::vector<CellResult> cells;  ///< enumerate_cells order
  std::vector<RateFit> fits;
  /// F_0 at the end of the first algorithm's cell with the smallest n, the largest T, seed 0
  /// (shown as a heat map by the report).
  FisherSnapshot fisher;
  /// The controls with known rates (rate_controls.hpp), on the study's T grid and seeds.
  std::vector<RateControlResult> controls;
  /// The variance-dominated instance (rate_controls.hpp), on the study's T grid and seeds, when
  /// carries_variance_study (empty fits otherwise).
  VarianceStudyResult variance;
  int cells_from_disk = 0;           ///< read back instead of computed
  int cells_recomputed_invalid = 0;  ///< a cell file was present but unreadable or of another study
};

/// Whether a study runs the variance-dominated instance: the practical schedule's multi-task
/// study (the instance has its own schedule and identical tasks, so the theorem-schedule and
/// --same-model studies would recompute the same numbers).
inline bool carries_variance_study(const RateStudyOptions& o) {
  return o.schedule == RateScheduleKind::Practical && !o.same_model;
}

/// Called (serialised) after every finished cell: done, total, read from disk so far.
using RateProgress = std::function<void(int done, int total, int from_disk)>;

/// Runs the sweep, writing DIR/cells/<id>.json atomically as each cell finishes; cells already
/// in DIR/cells (same study fingerprint and cell) are read back instead of recomputed, so an
/// interrupted study resumes, and the final results are bit-identical to an uninterrupted run.
///
/// Over the processes of `procs` (mpirun -n K, core/processes.hpp) the cells are spread over
/// the ranks and rank 0 writes every file; the results are byte-identical to one process's.
/// Only rank 0's result holds the cells and fits (the others': none).
RateStudyResult run_rate_study(const RateStudyOptions& o, const std::string& out_dir, const RateProgress& progress = {},
                               const core::ProcessGroup& procs = core::one_process());

}  // namespace mdnpg::verify

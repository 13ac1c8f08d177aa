// Run traces: a compact binary, columnar-per-iteration format with CSV export. A trace is
// written as the run goes (one checksummed block per iteration, flushed), so an interrupted
// run leaves a trace that is complete up to a marked iteration; a trace whose blocks do not
// verify is rejected, never silently truncated.
//
// Layout (little-endian as written by this machine; the header records the byte order):
//   "MDNPGTR1" | u32 header length | header JSON {config, columns, level, d, n}
//   per iteration: "ITER" | u64 payload bytes | payload (f64 columns; at level full the d x n
//                  matrices theta^t, v^t, y^{t+1}, d^t, column-major, then per agent omega_i^t and
//                  tau_i^t as 3H + 1 doubles (states, actions, rewards; NaN if none; at t = 0 the B
//                  trajectories of the initial minibatch); at level exact also grad_local,
//                  grad_global (d x n), grad V(thetabar^t) (d), agent (n x 7), V(thetabar^{t+1}),
//                  E[tracking^{t+2}|F_t]) | u64 FNV-1a
//   at the end:    "STAT" | u32 length | the run's status JSON (run_status.hpp) | u64 FNV-1a,
//                  then "DONE" | u64 number of iteration blocks (a trace of an older version may
//                  end with DONE alone: its status reads as completed)
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/core/run_status.hpp"

namespace mdnpg::core {

/// Summary: the scalars of IterationRecord; Full: also theta^t, v^t, y^{t+1}, d^t; Exact: also the
/// exact quantities of IterationState::ExactDetail (run with RunControl::exact_detail).
enum class TraceLevel { Summary, Full, Exact };

/// The summary columns of an IterationRecord, in file order.
const std::vector<std::string>& trace_columns();
std::vector<double> trace_values(const IterationRecord& r);

class TraceWriter {
 public:
  /// Opens (truncates) `path`; throws InvalidInput naming the path if it cannot.
  /// H: the horizon of the agents' trajectories (recorded at level full; 0 = none recorded).
  /// B: the initial minibatch, all of whose trajectories the t = 0 block records at level full.
  TraceWriter(const std::string& path, const nlohmann::json& config, TraceLevel level, int d, int n, int H = 0,
              int B = 1);
  /// Appends iteration t; at level Full the four d x n state matrices are required.
  void append(const IterationRecord& r, const IterationState* state = nullptr);
  /// Writes the run's status and the end marker. A trace without them reads as interrupted.
  void finish(const RunStatus& status = {});

 private:
  std::ofstream f_;
  std::string path_;
  TraceLevel level_;
  int d_, n_, H_, B_;
  std::uint64_t blocks_ = 0;
};

struct Trace {
  nlohmann::json config;
  TraceLevel level = TraceLevel::Summary;
  int d = 0, n = 0, H = 0, B = 1;
  std::vector<std::vector<double>> rows;  ///< one per iteration, trace_columns() order
  std::vector<IterationState> states;     ///< level Full only
  bool complete = false;                  ///< the end marker was found and matches
  int last_iteration = -1;                ///< the marked iteration the trace is complete up to
  RunStatus status;                       ///< how the run ended (complete traces only)
};

/// Reads a trace. Throws InvalidInput (naming the file, the block and the byte offset) for a bad
/// magic, a malformed header or a block whose checksum fails; a file cut inside the last block
/// (an interrupted run) reads as complete = false up to the last verified block.
Trace read_trace(const std::string& path);
/// The same from the file's bytes (path names the origin in messages).
Trace parse_trace(const std::string& bytes, const std::string& path);

/// CSV of the summary columns, with the configuration as a comment line.
std::string trace_to_csv(const Trace& t);
/// JSON of everything the trace holds: configuration, completeness, the summary rows and, at
/// levels full and exact, every iteration's state (matrices as arrays of agent columns).
std::string trace_to_json(const Trace& t);

}  // namespace mdnpg::core

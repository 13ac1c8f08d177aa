// The mdnpg command line: one file per subcommand (verify/cli/cmd_<name>.cpp), each exposing
// `Command make_<name>_command()`. Every subcommand parses its own options with CLI11 (so each
// has --help), validates them, computes, and only then writes: nothing is written on error.
// Exit codes (pinned, README.md): 0 success, 2 invalid input or usage (the message on
// stderr names the file, field, index, value and constraint), 1 internal error.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace mdnpg::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitInvalid = 2;
/// 3: a check found a violation (mdnpg audit: the trace disagrees with Algorithm 1). 4: mdnpg run stopped because a
/// quantity became non-finite (the results are written, with their "status"; core/run_status.hpp).
inline constexpr int kExitViolation = 3;
inline constexpr int kExitDiverged = 4;

struct Command {
  std::string name;
  std::string summary;
  /// args excludes the program and subcommand names. Throws InvalidInput / CLI::Error for bad
  /// input (mapped to 2 by main), anything else for internal errors (1).
  std::function<int(const std::vector<std::string>& args, std::ostream& out, std::ostream& err)> run;
  /// Runs across the K processes of `mpirun -n K` (run, rate, experiments; mpi_backend.hpp):
  /// rank 0 prints and writes, the others compute their share. The rest refuse K > 1.
  bool distributes = false;
};

Command make_exact_command();
Command make_graph_command();
Command make_run_command();
Command make_trace_command();
Command make_check_command();
Command make_rate_command();
Command make_report_command();
Command make_demo_command();
Command make_experiments_command();
Command make_verify_command();
Command make_audit_command();

/// Writes `text` to `path` atomically (temporary file in the same folder, then rename), so a
/// failed run never leaves a partial file. Throws InvalidInput naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace mdnpg::cli

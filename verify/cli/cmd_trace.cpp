// mdnpg trace: reads a binary trace written by `mdnpg run --trace` and exports it as CSV,
// saying whether the run completed or up to which iteration an interrupted run is complete.
#include <CLI/CLI.hpp>
#include <ostream>

#include "command.hpp"
#include "parse.hpp"
#include "mdnpg/core/trace.hpp"

namespace mdnpg::cli {

Command make_trace_command() {
  Command c;
  c.name = "trace";
  c.summary = "export a run trace (mdnpg run --trace) as CSV; reports interrupted and rejects corrupted traces";
  c.run = [](const std::vector<std::string>& args, std::ostream& out, std::ostream& err) -> int {
    std::string file, csv, json_out;
    CLI::App app{"mdnpg trace FILE [--csv OUT] [--json OUT]: summary of a trace, or its CSV / JSON export"};
    app.add_option("file", file, "trace file")->required();
    app.add_option("--csv", csv, "write the per-iteration columns as CSV (default: print a summary)");
    app.add_option("--json", json_out,
                   "write everything the trace holds (rows, and states at levels full/exact) as JSON");
    if (!parse_or_help(app, args, out)) return kExitOk;
    const auto t = core::read_trace(file);
    if (!t.complete)
      err << "mdnpg trace: warning: the run was interrupted; the trace is complete up to iteration " << t.last_iteration
          << "\n";
    if (t.status.diverged) err << "mdnpg trace: the run " << t.status.text() << "\n";
    if (!json_out.empty()) write_file_atomically(json_out, core::trace_to_json(t));
    if (!csv.empty()) write_file_atomically(csv, core::trace_to_csv(t));
    if (!csv.empty() || !json_out.empty()) return kExitOk;
    out << "trace: " << t.rows.size() << " iterations (" << (t.complete ? "complete" : "INCOMPLETE") << "), level "
        << (t.level == core::TraceLevel::Exact  ? "exact"
            : t.level == core::TraceLevel::Full ? "full"
                                                : "summary")
        << ", d = " << t.d << ", n = " << t.n << "\n"
        << "config: " << t.config.dump() << "\n"
        << "status: " << t.status.text() << "\n";
    return kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli

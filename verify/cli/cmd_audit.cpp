// mdnpg audit TRACE.json: checks an implementation of Algorithm 1 written by someone else from the
// trace it writes (format mdnpg-audit-1, verify/audit.hpp). Exit 0: consistent; 3: a violation
// (the first one printed); 2: invalid input.
#include <CLI/CLI.hpp>
#include <ostream>

#include "command.hpp"
#include "mdnpg/tabular/text.hpp"
#include "mdnpg/verify/audit.hpp"
#include "parse.hpp"

namespace mdnpg::cli {

Command make_audit_command() {
  Command c;
  c.name = "audit";
  c.summary = "check another implementation of Algorithm 1 from its trace (format mdnpg-audit-1)";
  c.run = [](const std::vector<std::string>& args, std::ostream& out, std::ostream& err) -> int {
    std::string file, json_out;
    CLI::App app{
        "mdnpg audit TRACE.json [--json REPORT]: recomputes every v, y, d and theta of the trace from the agents'\n"
        "models and the recorded trajectories (format mdnpg-audit-1, README.md). Exit 0: consistent; 3: a\n"
        "violation (the first printed: check, t, agent, coordinate, recorded, recomputed, tolerance); 2: invalid "
        "input."};
    app.add_option("trace", file, "the trace (mdnpg-audit-1 JSON)")->required();
    app.add_option("--json", json_out, "write the report as JSON (format mdnpg-audit-report-1)");
    if (!parse_or_help(app, args, out)) return kExitOk;
    const auto rep = verify::audit_trace(file);
    if (!json_out.empty()) write_file_atomically(json_out, verify::audit_report_json(rep).dump(1) + "\n");
    out << "audit of " << file << ": " << rep.agents << " agents, d = " << rep.params << ", " << rep.iterations
        << " iterations\n";
    for (const auto& s : rep.checks)
      out << "  " << s.check << std::string(s.check.size() < 11 ? 11 - s.check.size() : 1, ' ') << s.compared
          << " compared, " << s.violated
          << " violated, max |recorded - recomputed| / tolerance = " << format_general(s.max_ratio, 3) << "\n";
    out << "  sampling test (information): z = " << format_general(rep.sampling_z, 4)
        << " (Pearson X^2 of the actions per state, p = " << format_general(rep.sampling_p, 3) << ") over "
        << rep.sampled_steps << " steps (about N(0, 1) when the actions were drawn from pi_theta_i^t)\n";
    if (rep.consistent()) {
      out << "consistent: every recomputed coordinate is within its tolerance\n";
      return kExitOk;
    }
    out << "VIOLATION (" << rep.violation_count << " in all), the first: " << rep.violations.front().text() << "\n";
    err << "mdnpg audit: " << rep.violations.front().text() << "\n";
    return kExitViolation;
  };
  return c;
}

}  // namespace mdnpg::cli

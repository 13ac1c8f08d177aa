// mdnpg check: the paper's statements checked on real runs with exact quantities (issue 5,
// first part: the statements implemented so far are listed by --list). One line per statement
// (label, verdict, worst ratio); exit 0 when every check ran (a statement that fails is a
// finding, reported), 2 for invalid input, 1 when a check could not be computed.
#include <CLI/CLI.hpp>
#include <functional>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "parse.hpp"
#include "mdnpg/core/graph.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {
namespace {
using json = nlohmann::json;
using namespace mdnpg::proofs_checks;

struct Statement {
  std::string label;
  std::function<std::vector<CheckResult>(const RunInstance&, const PaperConstants&)> run;
};

const std::vector<Statement>& statements() {
  static const std::vector<Statement> s{
      {"key eq", [](const RunInstance& r, const PaperConstants&) { return check_key_eq(r); }},
      {"average tracking", [](const RunInstance& r, const PaperConstants&) { return check_average_tracking(r); }},
      {"eq d", [](const RunInstance& r, const PaperConstants& c) { return check_eq_d(r, c); }},
      {"eqErrorX", [](const RunInstance& r, const PaperConstants& c) { return check_error_x(r, c); }},
      {"eqErrorX2", [](const RunInstance& r, const PaperConstants& c) { return check_error_x2(r, c); }},
      {"eig of H", [](const RunInstance& r, const PaperConstants& c) { return check_eig_of_h(r, c); }},
  };
  return s;
}

/// The built-in instances of a suite: multi-task Garnets on the paper's three topologies (n = 5,
/// the released code's W), and the collaborative cooperative-navigation grid on a path.
std::vector<RunInstance> suite_instances(const std::string& suite, std::uint64_t seed) {
  const int T = suite == "quick" ? 8 : suite == "full" ? 60 : 25;
  std::vector<RunInstance> out;
  core::MdnpgOptions o;
  o.iterations = T;
  o.step_size = 0.05;
  o.preconditioner.damping = 0.1;  // the released code's damping; mu_F = 0.1
  o.seed = seed;
  for (const std::string topo : {"paper-ring", "paper-dense", "paper-bipartite"}) {
    graph::TopologySpec spec;
    spec.name = topo;
    spec.num_agents = 5;
    const auto t = graph::make_topology(spec);
    const Eigen::MatrixXd W(graph::mixing_matrix(t.graph, graph::parse_weight_scheme(*t.fixed_scheme)));
    core::AgentModels m;
    for (int i = 0; i < 5; ++i)
      m.mdps.push_back(tabular::garnet({.num_states = 6, .num_actions = 3, .branching = 3, .gamma = 0.9, .horizon = 8,
                                        .seed = derive_seed(seed, 100 + static_cast<std::uint64_t>(i))}));
    m.parametrization = tabular::SoftmaxParametrization::tabular(6, 3);
    out.push_back(make_run_instance(m, W, o, std::vector<double>(18, 0.0),
                                    "5 garnets(S=6,A=3,b=3,H=8) on " + t.description + ", eta=0.05, beta=0.2, eps=0.1, seed=" +
                                        std::to_string(seed)));
  }
  if (suite != "quick") {
    tabular::CoopNavOptions c;
    c.rows = 2;
    c.cols = 2;
    c.num_agents = 2;
    c.horizon = 6;
    c.seed = seed;
    const auto cm = tabular::cooperative_navigation(c);
    core::AgentModels m;
    for (int i = 0; i < 2; ++i) m.mdps.push_back(cm.agent(i));
    m.parametrization = cm.parametrization();
    Eigen::MatrixXd W(2, 2);
    W << 0.5, 0.5, 0.5, 0.5;
    out.push_back(make_run_instance(m, W, o, std::vector<double>(static_cast<std::size_t>(m.parametrization->num_params()), 0.0),
                                    "coop-nav(2x2, n=2, H=6) product policy, complete graph, eta=0.05, eps=0.1, seed=" +
                                        std::to_string(seed)));
  }
  return out;
}
}  // namespace

Command make_check_command() {
  Command c;
  c.name = "check";
  c.summary = "check the paper's statements on real runs with exact quantities (slack, worst ratio, witness)";
  c.run = [](const std::vector<std::string>& args, std::ostream& out, std::ostream&) -> int {
    std::string suite = "default", only, json_file, csv_file;
    std::uint64_t seed = 0;
    bool list = false;
    CLI::App app{"mdnpg check: the paper's statements on real MDNPG runs (exact quantities, no sampling in the checks)"};
    app.add_option("--suite", suite, "quick, default or full (run lengths)")->check(CLI::IsMember({"quick", "default", "full"}));
    app.add_option("--only", only, "check only this LaTeX label (see --list)");
    app.add_option("--json", json_file, "write every statement's summary and worst witness as JSON");
    app.add_option("--csv", csv_file, "write one row per statement as CSV");
    app.add_option("--seed", seed, "root seed of the runs");
    app.add_flag("--list", list, "list the statements checked so far");
    if (!parse_or_help(app, args, out)) return kExitOk;
    if (list) {
      for (const auto& s : statements()) out << s.label << "\n";
      return kExitOk;
    }
    bool found = only.empty();
    for (const auto& s : statements()) found |= s.label == only;
    if (!found) throw InvalidInput("options", "--only", "", printable(only), "a label listed by mdnpg check --list");
    const auto instances = suite_instances(suite, seed);
    json j = {{"suite", suite}, {"seed", seed}, {"statements", json::array()}};
    std::ostringstream text, csv;
    csv << "label,kind,verdict,evaluated,violations,worst_ratio,worst_lhs,worst_rhs,tolerance,witness\n";
    int failing = 0;
    text << std::left;
    for (const auto& s : statements()) {
      if (!only.empty() && s.label != only) continue;
      std::vector<CheckResult> all;
      for (const auto& inst : instances) {
        const auto r = s.run(inst, paper_constants(inst));
        all.insert(all.end(), r.begin(), r.end());
      }
      const auto sum = summarize(all);
      failing += sum.verdict == Verdict::Fails;
      text << std::setw(18) << s.label << std::setw(16) << to_string(sum.verdict) << " worst ratio " << std::setw(12)
           << sum.worst_ratio << " (" << sum.evaluated << " evaluations, " << sum.violations << " violations)\n";
      j["statements"].push_back({{"label", s.label}, {"equation", sum.equation}, {"kind", to_string(sum.kind)},
                                 {"verdict", to_string(sum.verdict)}, {"evaluated", sum.evaluated},
                                 {"violations", sum.violations}, {"worst_ratio", sum.worst_ratio},
                                 {"worst", {{"lhs", sum.worst.lhs}, {"rhs", sum.worst.rhs}, {"slack", sum.worst.slack},
                                            {"tolerance", sum.worst.tolerance}, {"witness", sum.worst.witness}}}});
      csv << '"' << s.label << "\"," << to_string(sum.kind) << ',' << to_string(sum.verdict) << ',' << sum.evaluated << ','
          << sum.violations << ',' << std::setprecision(17) << sum.worst_ratio << ',' << sum.worst.lhs << ',' << sum.worst.rhs
          << ',' << sum.worst.tolerance << ",\"" << sum.worst.witness << "\"\n";
    }
    text << "summary: " << (only.empty() ? statements().size() : 1) << " statements on " << instances.size()
         << " runs; " << failing << " fail (a failing statement is a finding of the paper, not a toolkit error)\n";
    if (!json_file.empty()) write_file_atomically(json_file, j.dump(1) + "\n");
    if (!csv_file.empty()) write_file_atomically(csv_file, csv.str());
    out << text.str();
    return kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli

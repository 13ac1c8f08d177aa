// mdnpg check: the paper's statements checked on real runs with exact quantities. One line per
// statement (label, verdict, worst ratio; the 95% CI for Monte Carlo statements) and a summary.
// Exit 0 when every check ran (a statement of the paper that fails is a finding, reported),
// 2 for invalid input, 1 when a check could not be computed (named on stderr; the others still run).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "parse.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/verify/files.hpp"
#include "run_parts.hpp"
#include "spec.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {
using json = nlohmann::json;
namespace {
using namespace mdnpg::proofs_checks;

std::string csv_field(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

/// Every constant of Theorem `main result` / Corollary `corollary` for one run, in one form.
json constants_json(const TheoremConstants& k, const RunInstance& r) {
  const double eta = r.options.step_size, beta = r.options.momentum;
  return {{"form", k.form},
          {"rho", k.rho},
          {"mu_F", k.mu_F},
          {"G", k.G},
          {"M", k.M},
          {"L", k.L},
          {"L_g", k.L_g},
          {"C_g", k.C_g},
          {"W_omega", number(k.W_omega)},
          {"C_omega", number(std::sqrt(k.C_omega2))},
          {"Phi", number(std::sqrt(k.Phi2))},
          {"kappa_F", k.kappa_F},
          {"nubar2", k.nubar2},
          {"delta_upper", k.delta},
          {"n", k.n},
          {"eta", eta},
          {"beta", beta},
          {"eta_max", k.eta_max},
          {"eta_max_ascent", k.eta_max_ascent},
          {"eta_max_tracking", number(k.eta_max_tracking)},
          {"beta_interval_at_eta", {number(k.beta_min(eta)), k.beta_max()}},
          {"corollary_T_min", number(k.corollary_T_min)},
          {"eta_inside", eta < k.eta_max},
          {"beta_inside", k.beta_min(eta) <= beta && beta < k.beta_max()}};
}

void print_constants(std::ostream& os, const json& c) {
  os << "  " << std::setw(11) << c["form"].get<std::string>() << ":";
  for (const char* key : {"L", "L_g", "C_g", "W_omega", "C_omega", "Phi", "kappa_F", "nubar2", "delta_upper", "eta_max",
                          "corollary_T_min"}) {
    os << " " << key << "=";
    if (c[key].is_null())
      os << "inf";
    else
      os << c[key].get<double>();
  }
  os << "; run eta=" << c["eta"].get<double>() << (c["eta_inside"].get<bool>() ? " inside" : " outside")
     << ", beta=" << c["beta"].get<double>() << (c["beta_inside"].get<bool>() ? " inside" : " outside") << "\n";
}
/// One statement's entry of the --json output.
json statement_json(const Statement& s, const CheckSummary& sum, const BoundSensitivity& sens,
                    const IterateSensitivity* iter, const std::string& verdict, const std::string& rerun) {
  return {{"label", s.label},
          {"role", to_string(role_of(s))},
          {"reference", s.reference},
          {"equation", sum.equation},
          {"kind", to_string(s.kind)},
          {"verdict", verdict},
          {"evaluated", sum.evaluated},
          {"violations", sum.violations},
          {"worst_ratio", number(sum.worst_ratio)},
          {"worst",
           {{"lhs", number(sum.worst.lhs)},
            {"rhs", number(sum.worst.rhs)},
            {"slack", number(sum.worst.slack)},
            {"tolerance", number(sum.worst.tolerance)},
            {"ci_low", number(sum.worst.ci_low)},
            {"ci_high", number(sum.worst.ci_high)},
            {"samples", sum.worst.samples},
            {"witness", sum.worst.witness}}},
          {"rerun", rerun},
          {"support", to_string(sum.support)},
          {"evidence",
           {{"independent", sum.evaluations(Evidence::Independent)},
            {"consistency", sum.evaluations(Evidence::Consistency)},
            {"structural", sum.evaluations(Evidence::Structural)},
            {"condition", sum.evaluations(Evidence::Condition)}}},
          {"evidence_notes", sum.evidence_notes},
          {"sensitivity",
           {{"bound_scale", number(sens.scale)},
            {"bound_scale_is_infinite", std::isinf(sens.scale)},
            {"bracket", {number(sens.bracket_low), number(sens.bracket_high)}},
            {"evaluations", sens.evaluations},
            {"skipped", sens.skipped},
            {"iterate_corruption", iter == nullptr
                                       ? json(nullptr)
                                       : json{{"delta", number(iter->delta)},
                                              {"insensitive", std::isinf(iter->delta)},
                                              {"bracket", {number(iter->bracket_low), number(iter->bracket_high)}},
                                              {"a_corrupted_input_could_not_be_checked", iter->threw}}}}}};
}

/// The evidence classes in the order the summary prints them, with what each means.
constexpr std::pair<const char*, const char*> kEvidenceMeanings[] = {
    {"independent", "independent evidence (two routes sharing no code below the statement): the only support"},
    {"condition", "condition evidence (arithmetic on parameters)"},
    {"structural", "structural only (cannot fail at these constants; not counted as support)"},
    {"consistency", "consistency only (one route on both sides; not counted as support)"}};

using VerdictCounts = std::map<std::string, std::map<std::string, int>>;  // class -> verdict -> count

/// The summary's lines after "summary: N statements ...": verdicts per role, then per evidence class.
std::string summary_lines(VerdictCounts& by_role, VerdictCounts& by_support, int errors) {
  std::ostringstream text;
  const std::pair<const char*, const char*> roles[] = {
      {"claim", "claims of the paper (a failure is a finding about the paper)"},
      {"condition", "conditions of results on the suite's parameters (a failure: the run is outside the result)"},
      {"informative", "bounds evaluated outside their conditions (not claimed by the paper)"}};
  for (const auto& [role, meaning] : roles) {
    if (!by_role.count(role)) continue;
    text << "\n  " << meaning << ":";
    for (const auto& [v, k] : by_role[role]) text << " " << k << " " << v << ";";
  }
  text << "\n  the evidence each verdict rests on:";
  for (const auto& [cls, meaning] : kEvidenceMeanings) {
    if (!by_support.count(cls)) continue;
    text << "\n    " << meaning << ":";
    for (const auto& [v, k] : by_support[cls]) text << " " << k << " " << v << ";";
  }
  text << "\n  " << errors << " could not be computed\n";
  return text.str();
}

/// The JSON summary: the counts per role (the keys of before) and per evidence class, and the
/// statements that hold (holds, tight, vacuous) on independent evidence.
json summary_json(int count, int errors, const VerdictCounts& by_role, const VerdictCounts& by_support) {
  int supported = 0;
  if (by_support.count("independent"))
    for (const char* v : {"holds", "tight", "vacuous"})
      if (by_support.at("independent").count(v)) supported += by_support.at("independent").at(v);
  return {{"statements", count},
          {"errors", errors},
          {"by_role", by_role},
          {"by_support", by_support},
          {"supported_independently", supported}};
}

/// One statement's line of the text output: verdict, worst ratio (and CI), its sensitivity.
std::string statement_line(const Statement& s, const CheckSummary& sum, const BoundSensitivity& sens,
                           const IterateSensitivity* iter, const std::string& verdict) {
  std::ostringstream text;
  text << std::left << std::setw(40) << s.label << ' ' << std::setw(15) << verdict << " worst ratio " << std::setw(12)
       << sum.worst_ratio;
  if (sum.kind == CheckKind::MonteCarloInequality)
    text << " CI(rhs-lhs) [" << sum.worst.ci_low << ", " << sum.worst.ci_high << "], R=" << sum.worst.samples;
  if (std::isfinite(sens.scale) && sens.scale > 0)
    text << " flips at bound x " << std::setprecision(3) << sens.scale << std::setprecision(6);
  else if (sens.scale == 0)
    text << " no bound scale flips it";
  if (iter != nullptr) {
    if (std::isinf(iter->delta))
      text << "; insensitive to the iterates";
    else
      text << "; flips at iterate corruption " << std::setprecision(3) << iter->delta << std::setprecision(6);
  }
  text << " (" << sum.evaluated << " evaluations, " << sum.violations << " violations)\n";
  return text.str();
}

/// One statement's CSV row (the columns of the header in make_check_command).
std::string csv_row(const Statement& s, const CheckSummary& sum, const BoundSensitivity& sens,
                    const std::string& verdict) {
  std::ostringstream csv;
  csv << csv_field(s.label) << ',' << csv_field(to_string(role_of(s))) << ',' << csv_field(to_string(s.kind)) << ','
      << csv_field(verdict) << ',' << sum.evaluated << ',' << sum.violations << ',' << std::setprecision(17)
      << sum.worst_ratio << ',' << sum.worst.lhs << ',' << sum.worst.rhs << ',' << sum.worst.slack << ','
      << sum.worst.tolerance << ',' << sum.worst.ci_low << ',' << sum.worst.ci_high << ',' << sum.worst.samples << ','
      << csv_field(s.reference) << ',' << csv_field(sum.worst.witness) << ',' << csv_field(to_string(sum.support))
      << ',' << sum.evaluations(Evidence::Independent) << ',' << sum.evaluations(Evidence::Consistency) << ','
      << sum.evaluations(Evidence::Structural) << ',' << sum.evaluations(Evidence::Condition) << ',' << sens.scale
      << "\n";
  return csv.str();
}

/// The input flags given, as shell words, for the rerun commands (" --models 'my list.json' --matrix W.json").
std::string input_flags(const CLI::App& app) {
  std::string s;
  auto flags = spec_input_flags();  // the input files (spec.hpp), and the flags that shape them
  flags.insert(flags.end(), {"--weights", "--horizon", "--allow-negative"});
  for (const auto* o : app.get_options())
    for (const auto& flag : flags)
      if (o->check_name(flag) && o->count() > 0)
        for (const auto& r : o->results())
          s += std::string(" ") + flag + (o->get_expected_min() == 0 ? "" : " " + shell_word(r));
  return s;
}
}  // namespace

Command make_check_command() {
  Command c;
  c.name = "check";
  c.summary = "check the paper's statements on real runs with exact quantities (slack, worst ratio, witness)";
  c.run = [](const std::vector<std::string>& given_args, std::ostream& out, std::ostream& err) -> int {
    const auto args = expand_spec("check", given_args);  // --spec FILE (spec.hpp)
    std::string suite = "default", only, json_file, csv_file;
    std::uint64_t seed = 0;
    bool list = false, constants = false, sensitivity = false;
    CLI::App app{
        "mdnpg check: the paper's statements on real MDNPG runs (exact quantities, no sampling in the checks)"};
    app.add_option("--suite", suite, "quick, default or full (run lengths and ensemble sizes)")
        ->check(CLI::IsMember({"quick", "default", "full"}));
    app.add_option("--only", only, "check only this LaTeX label (see --list)");
    app.add_option("--json", json_file, "write every statement's summary and worst witness as JSON");
    app.add_option("--csv", csv_file, "write one row per statement as CSV");
    add_seed_option(app, seed, "root seed of the runs");
    app.add_flag("--list", list, "list the statements (label, kind, where in the paper)");
    app.add_flag("--sensitivity", sensitivity,
                 "also find, per statement, the smallest relative corruption of the runs' iterates that flips its "
                 "verdict (bisection: about 27 reruns of each statement)");
    app.add_flag("--constants", constants,
                 "also print every constant of the Theorem and Corollary per run (global and path-local form)");
    verify::ModelSources sources;
    verify::GraphSource graph_source;
    int horizon = 0;
    add_user_input_options(app, sources, graph_source);
    app.add_option("--horizon", horizon, "horizon of --cassandra models (overrides the others' horizon)");
    app.add_option("--weights", graph_source.weights, "weight scheme of an --edges graph (default uniform)");
    std::string spec_file;
    app.add_option("--spec", spec_file, "rerun a spec or a results file with its \"spec\" (inputs checked by SHA-256)");
    if (!parse_or_help(app, args, out)) return kExitOk;
    if (list) {
      for (const auto& s : statements())
        out << s.label << "\t" << to_string(s.kind) << "\t" << to_string(role_of(s)) << "\t" << s.reference << "\n";
      return kExitOk;
    }
    if (!only.empty() && find_statement(only) == nullptr)
      throw InvalidInput("options", "--only", "", printable(only), "a label listed by mdnpg check --list");
    // The user's instance (verify/user_inputs.hpp) or the built-in suite.
    const std::string inputs = input_flags(app);
    SuiteContext ctx;
    if (sources.given() || graph_source.given()) {
      const auto u = load_user_instance(sources, graph_source, horizon);
      ctx =
          make_user_suite(suite, seed, u.models.models, Eigen::MatrixXd(u.W), u.models.description + " on " + u.graph);
    } else {
      ctx = make_suite(suite, seed);
    }
    json j = {{"suite", suite}, {"seed", seed}, {"statements", json::array()}};
    if (sources.given()) j["instance"] = ctx.runs.front().description;
    std::ostringstream text, csv;
    csv << "label,role,kind,verdict,evaluated,violations,worst_ratio,worst_lhs,worst_rhs,slack,tolerance,ci_low,ci_"
           "high,samples,"
           "reference,witness,support,independent,consistency,structural,condition,bound_scale\n";
    int count = 0, errors = 0;
    VerdictCounts by_role, by_support;  // role / evidence class -> verdict -> count
    text << std::left;
    for (const auto& s : statements()) {
      if (!only.empty() && s.label != only) continue;
      ++count;
      CheckSummary sum;
      BoundSensitivity sens;
      IterateSensitivity iter;
      try {
        const auto results = s.run(ctx);
        sum = summarize(results);
        sens = bound_sensitivity(results);
        if (sensitivity) iter = iterate_sensitivity(s, ctx);
      } catch (const std::exception& e) {
        ++errors;
        err << "mdnpg check: statement '" << s.label << "' could not be computed: " << e.what() << "\n";
        text << std::setw(40) << s.label << " error (see stderr)\n";
        j["statements"].push_back({{"label", s.label}, {"verdict", "error"}, {"error", e.what()}});
        continue;
      }
      if (sum.evaluated == 0) sum.label = s.label;
      const std::string verdict = sum.evaluated == 0 ? "not applicable" : to_string(sum.verdict);
      ++by_role[to_string(role_of(s))][verdict];
      ++by_support[to_string(sum.support)][verdict];
      text << statement_line(s, sum, sens, sensitivity ? &iter : nullptr, verdict);
      j["statements"].push_back(statement_json(
          s, sum, sens, sensitivity ? &iter : nullptr, verdict,
          "mdnpg check --suite " + suite + " --seed " + std::to_string(seed) + inputs + " --only '" + s.label + "'"));
      csv << csv_row(s, sum, sens, verdict);
    }
    j["constants"] = json::array();
    for (const auto& r : ctx.runs) {
      const auto pc = paper_constants(r);
      json per_run = {{"run", r.description}, {"forms", json::array()}};
      if (constants) text << "constants of " << printable(r.description) << "\n";
      for (bool global : {true, false}) {
        const auto jc = constants_json(theorem_constants(pc, r, delta_upper_bound(r), global), r);
        if (constants) print_constants(text, jc);
        per_run["forms"].push_back(jc);
      }
      j["constants"].push_back(per_run);
    }
    text << "summary: " << count << " statements on " << ctx.runs.size() << " runs and " << ctx.ensembles.size()
         << " ensembles.";
    text << summary_lines(by_role, by_support, errors);
    j["summary"] = summary_json(count, errors, by_role, by_support);
    std::vector<std::pair<std::string, std::string>> files;
    j["spec"] = make_spec("check", args);  // mdnpg check --spec this-file reruns it
    if (!json_file.empty()) files.emplace_back(json_file, j.dump(1) + "\n");
    if (!csv_file.empty()) files.emplace_back(csv_file, csv.str());
    verify::write_files_atomically(files);  // both or neither
    out << text.str();
    return errors > 0 ? kExitInternal : kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli

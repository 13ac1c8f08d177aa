// mdnpg run: its flags, and the algorithms with their options generated from the method
// registry (mdnpg/core/methods.hpp), so that --help lists every registered method.
#include <algorithm>
#include <sstream>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/text.hpp"
#include "parse.hpp"
#include "run_parts.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {
namespace {

bool is_common(const std::string& name) {
  const auto& c = core::common_option_names();
  return std::find(c.begin(), c.end(), name) != c.end();
}

std::string joined(const std::vector<std::string>& names, const std::string& prefix = "") {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + prefix + n;
  return s;
}

std::string value_text(const core::OptionValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "on" : "off";
  if (const auto* i = std::get_if<int>(&v)) return std::to_string(*i);
  if (const auto* x = std::get_if<double>(&v)) return format_general(*x);
  return std::get<std::string>(v);
}

/// "<help>; <constraint> (default <value>; <methods>)" for a flag.
std::string flag_help(const core::OptionSpec& s, const std::string& methods) {
  std::string h = s.help;
  if (s.name == "momentum") h += "; mdnpg run takes 0.6 on the single-agent gridworld (fig. singleagent1)";
  if (!s.constraint.empty()) h += "; " + s.constraint;
  return h + " (default " + value_text(s.default_value) + (methods.empty() ? "" : "; " + methods) + ")";
}

/// The methods that use option `name`, as "name1, name2" ("" for a common option used by all).
std::string users(const std::string& name) {
  std::vector<std::string> u;
  for (const auto& m : core::methods())
    if (std::find(m.options.begin(), m.options.end(), name) != m.options.end()) u.push_back(m.name);
  return joined(u);
}

/// The --help footer: every registered method, its description, the common options it uses and
/// its own options.
std::string algorithms_help() {
  std::ostringstream os;
  os << "Algorithms (--algorithm NAME), from the method registry (lib/BASELINES.md):\n";
  for (const auto& m : core::methods()) {
    os << "  " << m.name << std::string(m.name.size() < 17 ? 17 - m.name.size() : 1, ' ') << m.description << "\n";
    os << std::string(19, ' ') << "common: " << joined(m.common, "--");
    if (m.defaults.step_size != core::CommonOptions{}.step_size)
      os << " (--step-size default " << format_general(m.defaults.step_size) << ")";
    os << "\n" << std::string(19, ' ') << "options: " << (m.options.empty() ? "none" : joined(m.options, "--")) << "\n";
  }
  return os.str();
}

}  // namespace

void add_run_options(CLI::App& app, RunOptions& o) {
  app.add_option("--env", o.env,
                 "gridworld-multitask (default, 5 agents), garnet-multitask, coop-nav, coop-nav-factored (local "
                 "observations, exact by the factored calculus, 5 agents), gridworld, gridworld-unit");
  app.add_option("--rewards", o.rewards, "gridworld rewards: paper (raw) or unit (scaled into [-1, 1])")
      ->check(CLI::IsMember({"paper", "unit"}));
  app.add_option("--algorithm", o.algorithm,
                 "one of " + joined(core::method_names()) + " (default mdnpg; see Algorithms below)");
  app.add_option("--topology", o.topology, "communication graph (mdnpg graph --help lists them); default ring");
  app.add_option("--weights", o.weights, "weight scheme (default uniform, the paper's ring W = (I + A)/3)");
  app.add_option("--agents", o.agents,
                 "number of agents n (default: 5 for the multi-task models and coop-nav-factored, 3 for coop-nav, 1 "
                 "for gridworld)");
  app.add_option("--coop-rows", o.coop_rows, "coop-nav grid rows (default 3)");
  app.add_option("--coop-cols", o.coop_cols, "coop-nav grid columns (default 3)");
  app.add_option("--horizon", o.horizon, "override the models' horizon (required with --cassandra)");
  add_user_input_options(app, o.sources, o.graph_source);
  // The common options (every method's run takes them; --help's Algorithms says which it uses).
  const auto help = [](const std::string& name) { return flag_help(core::option_spec(name), ""); };
  app.add_option("--iterations", o.common.iterations, help("iterations"));
  app.add_option("--step-size", o.common.step_size, help("step-size"));
  app.add_option("--batch", o.common.batch_size, help("batch"));
  app.add_option("--baseline", o.common.baseline, help("baseline"));
  app.add_option("--threads", o.common.threads, help("threads"));
  add_seed_option(app, o.common.seed, core::option_spec("seed").help);
  // Each method option once, typed by its default (methods share an option by its name).
  for (const auto& s : core::option_specs()) {
    if (is_common(s.name)) continue;
    auto& v = o.method[s.name] = s.default_value;
    const std::string flag = "--" + s.name, h = flag_help(s, users(s.name));
    if (auto* b = std::get_if<bool>(&v)) app.add_flag(flag, *b, h);
    if (auto* i = std::get_if<int>(&v)) app.add_option(flag, *i, h);
    if (auto* x = std::get_if<double>(&v)) app.add_option(flag, *x, h);
    if (auto* t = std::get_if<std::string>(&v)) {
      auto* opt = app.add_option(flag, *t, h);
      if (!s.choices.empty()) opt->check(CLI::IsMember(s.choices));
    }
  }
  app.add_option("--exact-every", o.exact_every,
                 "exact records at a cadence: V and grad V at the mean and the copies and the estimator errors "
                 "at t = 0, K, 2K, ... and T only (null elsewhere); 0: none. The run itself is the same for "
                 "every K (default 1)");
  app.add_option("--csv", o.csv, "write the per-iteration records as CSV");
  app.add_option("--json", o.json_file, "write configuration and records as JSON");
  app.add_option("--trace", o.trace, "write a binary trace as the run goes (mdnpg trace FILE exports it)");
  app.add_option(
         "--trace-level", o.trace_level,
         "summary (scalars), full (also theta^t, v^t, y^{t+1}, d^t) or exact (also the exact gradients, Fisher "
         "spectra, Var(g_i), Var(omega), conditional moments of v and E[tracking|F_t]; costly; the MDNPG loop only)")
      ->check(CLI::IsMember({"summary", "full", "exact"}));
  app.footer(algorithms_help());
}

const core::MethodEntry& run_method_entry(const RunOptions& o) {
  for (const auto& m : core::methods())
    if (m.name == o.algorithm) return m;
  throw InvalidInput("options", "--algorithm", "", printable(o.algorithm), "one of " + joined(core::method_names()));
}

core::ConfiguredMethod configure_run(const CLI::App& app, const RunOptions& o, const core::MethodEntry& entry) {
  core::CommonOptions c = o.common;
  const auto& d = entry.defaults;
  if (!app.count("--step-size")) c.step_size = d.step_size;  // ppo: PpoOptions' 0.01 (lib/BASELINES.md)
  if (!app.count("--iterations")) c.iterations = d.iterations;
  if (!app.count("--batch")) c.batch_size = d.batch_size;
  if (!app.count("--baseline")) c.baseline = d.baseline;
  if (!app.count("--seed")) c.seed = d.seed;
  if (!app.count("--threads")) c.threads = d.threads;
  return core::configure_method(entry.name, c, core::select_options(entry, o.method));
}

}  // namespace mdnpg::cli

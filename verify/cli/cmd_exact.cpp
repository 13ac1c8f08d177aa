// mdnpg exact: the exact quantities of one MDP under a tabular softmax policy (pinned output in
// README.md). Everything comes from tabular/ (no sampling).
#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "command.hpp"
#include "parse.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/model_io.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {
using json = nlohmann::json;
namespace {
using namespace mdnpg::tabular;
std::size_t uz(long long x) { return static_cast<std::size_t>(x); }

struct ExactOptions {
  std::string mdp_file, cassandra_file;
  std::string env = "gridworld";  // the paper's single-agent GridWorld (§`singleagent`)
  std::string theta_file, theta_other_file;
  double baseline = 0.0;  // b_i of eq. `eq: grad2`; the paper leaves it free, 0 = no baseline
  int horizon = 0;        // 0 = the model's own
  double gamma = -1.0;    // < 0 = the model's own
  std::uint64_t seed = 0;
  int garnet_states = 10, garnet_actions = 3, garnet_branching = 3;
  std::string precision = "double";
  bool json_out = false;
  bool skip_variance = false;
  std::string write_model;
};

/// Which options the user gave (an option's default is never mistaken for a given value).
struct Given {
  bool env = false, horizon = false, gamma = false, garnet = false;
};

TabularMdp load_model(const ExactOptions& o, const Given& given_options) {
  const Given& g = given_options;
  const int given = !o.mdp_file.empty() + !o.cassandra_file.empty() + g.env;
  if (given > 1)
    throw InvalidInput("options", "--mdp/--cassandra/--env", "", "more than one", "at most one model source");
  if (g.garnet && (o.env != "garnet" || !o.mdp_file.empty() || !o.cassandra_file.empty()))
    throw InvalidInput("options", "--states/--actions/--branching", "", "given", "only with --env garnet");
  if (g.horizon && o.horizon < 1)
    throw InvalidInput("options", "--horizon", "", std::to_string(o.horizon), "horizon >= 1");
  if (g.gamma && !(o.gamma >= 0.0 && o.gamma <= 1.0))
    throw InvalidInput("options", "--gamma", "", format_value(o.gamma), "0 <= gamma <= 1");
  TabularMdp m;
  if (!o.mdp_file.empty()) {
    m = read_mdp_json(o.mdp_file);
  } else if (!o.cassandra_file.empty()) {
    if (!g.horizon)
      throw InvalidInput("options", "--horizon", "", "missing",
                         "--horizon H >= 1 is required with --cassandra (the format has no horizon)");
    m = read_cassandra(o.cassandra_file, o.horizon);
  } else if (o.env == "gridworld" || o.env == "gridworld-unit") {
    m = gridworld(gridworld_paper_map(), o.env == "gridworld" ? RewardScale::Paper : RewardScale::Unit);
  } else if (o.env.rfind("gridworld-map", 0) == 0 && o.env.size() == 14 && o.env[13] >= '0' && o.env[13] <= '4') {
    m = gridworld(gridworld_multitask_map(o.env[13] - '0'));
  } else if (o.env == "garnet") {
    GarnetOptions go;
    go.num_states = o.garnet_states;
    go.num_actions = o.garnet_actions;
    go.branching = o.garnet_branching;
    go.seed = o.seed;
    m = garnet(go);
  } else if (o.env == "mountaincar") {
    m = mountain_car({});
  } else if (o.env == "coop-nav") {
    CoopNavOptions c;
    c.seed = o.seed;
    m = cooperative_navigation(c).team();
  } else {
    throw InvalidInput(
        "options", "--env", "", printable(o.env),
        "one of gridworld, gridworld-unit, gridworld-map0..gridworld-map4, garnet, mountaincar, coop-nav");
  }
  if (g.horizon && o.cassandra_file.empty()) m = m.with_horizon(o.horizon);
  if (g.gamma) m = m.with_gamma(o.gamma);  // validated: 0 <= gamma <= 1
  return m;
}

template <class T>
std::vector<T> to_t(const std::vector<double>& x) {
  return std::vector<T>(x.begin(), x.end());
}

json matrix_json(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  json j = json::array();
  for (std::size_t r = 0; r < rows; ++r)
    j.push_back(std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(r * cols),
                                    v.begin() + static_cast<std::ptrdiff_t>((r + 1) * cols)));
  return j;
}

struct Result {
  double value = 0;
  std::vector<double> gradient, fisher_dense, occupancy, start_values;
  std::vector<std::vector<double>> d;
  double fisher_lmin = 0, fisher_lmax = 0;
  bool has_variance = false;
  double variance = 0, second_moment = 0;
  bool has_other = false;
  double iw2 = 0, kl = 0;
};

template <class T>
Result compute(const TabularMdp& m, const std::vector<double>& theta, const std::vector<double>* other,
               const ExactOptions& o) {
  const int S = m.num_states(), A = m.num_actions();
  const auto pol = tabular_softmax<T>(S, A, to_t<T>(theta));
  Result r;
  const auto an = analyze(m, pol, {true, true, true});
  r.value = to_double(an.value);
  for (const auto& g : an.gradient) r.gradient.push_back(to_double(g));
  for (int h = 0; h < m.horizon(); ++h) {
    std::vector<double> row;
    for (const auto& x : an.state_distributions[uz(h)]) row.push_back(to_double(x));
    r.d.push_back(std::move(row));
  }
  for (const auto& x : an.average_occupancy) r.occupancy.push_back(to_double(x));
  for (const auto& x : an.fisher.to_dense()) r.fisher_dense.push_back(to_double(x));
  // Spectrum of F from its per-state blocks (F is block diagonal for tabular softmax).
  r.fisher_lmin = INFINITY;
  r.fisher_lmax = -INFINITY;
  for (const auto& b : an.fisher.blocks) {
    const auto k = static_cast<Eigen::Index>(b.index.size());
    Eigen::MatrixXd B(k, k);
    for (Eigen::Index i = 0; i < k; ++i)
      for (Eigen::Index j = 0; j < k; ++j) B(i, j) = to_double(b.matrix[uz(i * k + j)]);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B, Eigen::EigenvaluesOnly);
    r.fisher_lmin = std::min(r.fisher_lmin, es.eigenvalues().minCoeff());
    r.fisher_lmax = std::max(r.fisher_lmax, es.eigenvalues().maxCoeff());
  }
  const auto vt = value_tables(m, pol);
  for (int s = 0; s < S; ++s) r.start_values.push_back(to_double(vt.U[uz(s)]));
  if (!o.skip_variance) {
    const auto mom = reinforce_moments(m, pol, o.baseline);
    r.has_variance = true;
    r.variance = to_double(mom.variance);
    r.second_moment = to_double(mom.second_moment);
  }
  if (other) {
    const auto po = tabular_softmax<T>(S, A, to_t<T>(*other));
    r.has_other = true;
    r.iw2 = to_double(importance_weight_moment(m, pol, po, 2.0));
    r.kl = to_double(trajectory_kl(m, pol, po));
  }
  return r;
}

void print_text(std::ostream& out, const TabularMdp& m, const Result& r, const ExactOptions& o, bool grid) {
  const int S = m.num_states(), A = m.num_actions();
  const auto rr = m.reward_range();
  out << std::setprecision(6);
  out << "model      " << printable(m.name()) << ": S = " << S << ", A = " << A << ", gamma = " << m.gamma()
      << ", H = " << m.horizon() << "\n";
  out << "rewards    in [" << rr.min << ", " << rr.max << "]"
      << (rr.within_paper_range()
              ? " (inside the paper's [-1, 1])"
              : "  <- outside the paper's assumed [-1, 1]: its constants (L, C_g, ...) do not cover this model")
      << (m.reward_depends_on_next_state() ? "; r depends on s'" : "") << "\n";
  out << "policy     tabular softmax, theta "
      << (o.theta_file.empty() ? "= 0 (uniform policy)" : "from " + printable(o.theta_file)) << "   [precision "
      << o.precision << "]\n\n";
  out << "V_H(theta)                = " << r.value << "    (eq. rleq2, backward DP)\n";
  double g2 = 0;
  for (double g : r.gradient) g2 += g * g;
  out << "||grad V_H||              = " << std::sqrt(g2) << "    (finite-horizon policy-gradient theorem)\n";
  out << "Fisher F (def fim)        : block diagonal over states, eigenvalues in [" << r.fisher_lmin << ", "
      << r.fisher_lmax << "]\n";
  out << "                            (singular: each block has the null vector 1, so NPG needs F^+ or F + eps I)\n";
  if (r.has_variance)
    out << "REINFORCE (eq. grad2)     : E||g - grad V||^2 = " << r.variance << ", E||g||^2 = " << r.second_moment
        << ", baseline b = " << o.baseline << "\n";
  if (r.has_other)
    out << "importance weight         : E[omega^2] = " << r.iw2 << ", Var(omega) = " << r.iw2 - 1
        << ", KL(p_theta || p_other) = " << r.kl << "\n";
  // The states a trajectory spends its time in.
  std::vector<int> order(uz(S));
  for (int s = 0; s < S; ++s) order[uz(s)] = s;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return r.occupancy[uz(a)] > r.occupancy[uz(b)]; });
  out << "\nmost visited states, c_s = (1/H) sum_h d_h(s):";
  for (int k = 0; k < std::min(S, 5); ++k) out << "  s" << order[uz(k)] << ": " << r.occupancy[uz(order[uz(k)])];
  out << "\n";
  if (grid) {
    const int C = 10, R = S / C;
    out << "\nGridWorld (row 0 at the top): U_0(s), the value of starting in each cell; G goal, O obstacle\n";
    const auto map = gridworld_paper_map();
    for (int row = 0; row < R; ++row) {
      out << "  ";
      for (int c = 0; c < C; ++c) {
        const char cell = map.cells[uz(row)][uz(c)];
        std::ostringstream os;
        if (cell == 'T')
          os << std::fixed << std::setprecision(1) << std::setw(6) << r.start_values[uz(row * C + c)];
        else
          os << std::setw(6) << cell;
        out << os.str() << " ";
      }
      out << "\n";
    }
    out << "\ngradient direction at each free cell (the action whose logit V_H most wants to raise):\n";
    const char* arrows = "^v<>";
    for (int row = 0; row < R; ++row) {
      out << "  ";
      for (int c = 0; c < C; ++c) {
        const int s = row * C + c;
        const char cell = map.cells[uz(row)][uz(c)];
        if (cell != 'T') {
          out << cell << ' ';
          continue;
        }
        int best = 0;
        for (int a = 1; a < A; ++a)
          if (r.gradient[uz(s * A + a)] > r.gradient[uz(s * A + best)]) best = a;
        out << arrows[best] << ' ';
      }
      out << "\n";
    }
  }
  out << "\n(--json for the full arrays: gradient S x A, fisher d x d, state_distributions H x S)\n";
}
}  // namespace

Command make_exact_command() {
  Command c;
  c.name = "exact";
  c.summary = "exact value, gradient, Fisher matrix, state distributions and estimator moments of an MDP";
  c.run = [](const std::vector<std::string>& args, std::ostream& out, std::ostream&) -> int {
    ExactOptions o;
    CLI::App app{
        "mdnpg exact: the exact quantities of one MDP under a tabular softmax policy (no sampling).\n"
        "Without a model option, the paper's 10x10 GridWorld at theta = 0."};
    app.add_option("--mdp", o.mdp_file, "model file in the pinned JSON format (README.md)");
    app.add_option("--cassandra", o.cassandra_file, "model file in Cassandra's MDP format (needs --horizon)");
    app.add_option("--env", o.env,
                   "built-in model: gridworld (default; the paper's rewards, up to +-10), gridworld-unit (rewards "
                   "scaled into [-1,1]), gridworld-map0..gridworld-map4, garnet, mountaincar, coop-nav");
    app.add_option("--theta", o.theta_file, "tabular softmax parameters {\"theta\": S x A} (default 0: uniform)");
    app.add_option("--theta-other", o.theta_other_file,
                   "second parameter file: E[omega^2] for omega = p(tau|theta_other)/p(tau|theta), and the KL");
    app.add_option("--baseline", o.baseline, "constant baseline b of eq. grad2 (default 0)");
    app.add_option("--horizon", o.horizon, "override the model's horizon H (required with --cassandra)");
    app.add_option("--gamma", o.gamma, "override the model's discount gamma in [0, 1]");
    add_seed_option(app, o.seed, "seed of the random built-in models (garnet, coop-nav landmarks)");
    app.add_option("--states", o.garnet_states, "garnet: number of states");
    app.add_option("--actions", o.garnet_actions, "garnet: number of actions");
    app.add_option("--branching", o.garnet_branching, "garnet: next states per (s, a)");
    app.add_option("--precision", o.precision, "scalar type: double, long-double or quad (113-bit)")
        ->check(CLI::IsMember({"double", "long-double", "quad"}));
    app.add_flag("--json", o.json_out, "print one JSON object (the pinned keys) instead of text");
    app.add_flag("--skip-variance", o.skip_variance, "do not compute the REINFORCE variance (O(S d) memory)");
    app.add_option("--write-model", o.write_model, "also write the model as JSON to this file");
    if (!parse_or_help(app, args, out)) return kExitOk;
    // Validate and compute everything before writing anything.
    const Given given{app.count("--env") > 0, app.count("--horizon") > 0, app.count("--gamma") > 0,
                      app.count("--states") + app.count("--actions") + app.count("--branching") > 0};
    const TabularMdp m = load_model(o, given);
    const int S = m.num_states(), A = m.num_actions();
    const auto theta =
        o.theta_file.empty() ? std::vector<double>(uz(S) * uz(A), 0.0) : read_theta_json(o.theta_file, S, A);
    std::vector<double> other;
    if (!o.theta_other_file.empty()) other = read_theta_json(o.theta_other_file, S, A);
    if (!std::isfinite(o.baseline)) throw InvalidInput("options", "--baseline", "", format_value(o.baseline), "finite");
    const std::vector<double>* op = o.theta_other_file.empty() ? nullptr : &other;
    Result r;
    if (o.precision == "double")
      r = compute<double>(m, theta, op, o);
    else if (o.precision == "long-double")
      r = compute<long double>(m, theta, op, o);
    else
      r = compute<Quad>(m, theta, op, o);
    // Every reported number must be finite: a quantity that overflows double (e.g. E[omega^2]
    // for logits of several hundred) is an error, never a silent JSON null.
    const auto finite = [](const char* key, double x) {
      if (!std::isfinite(x))
        throw InvalidInput("exact", key, "", format_value(x),
                           "a finite double (the exact quantity overflows double range for this model and theta)");
    };
    finite("value", r.value);
    for (double x : r.gradient) finite("gradient", x);
    for (double x : r.fisher_dense) finite("fisher", x);
    if (r.has_variance) finite("reinforce_variance", r.variance), finite("reinforce_second_moment", r.second_moment);
    if (r.has_other) finite("importance_weight_second_moment", r.iw2), finite("trajectory_kl", r.kl);
    std::string model_text;
    if (!o.write_model.empty()) model_text = write_mdp_json(m);
    std::ostringstream text;
    if (o.json_out) {
      json j;
      j["model"] = {{"name", m.name()},
                    {"num_states", S},
                    {"num_actions", A},
                    {"gamma", m.gamma()},
                    {"horizon", m.horizon()},
                    {"reward_min", m.reward_range().min},
                    {"reward_max", m.reward_range().max},
                    {"reward_within_paper_range", m.reward_range().within_paper_range()}};
      j["precision"] = o.precision;
      j["value"] = r.value;
      j["gradient"] = matrix_json(r.gradient, uz(S), uz(A));
      j["fisher"] = matrix_json(r.fisher_dense, uz(S) * uz(A), uz(S) * uz(A));
      j["fisher_eigenvalue_min"] = r.fisher_lmin;
      j["fisher_eigenvalue_max"] = r.fisher_lmax;
      j["state_distributions"] = r.d;
      j["baseline"] = o.baseline;
      if (r.has_variance) {
        j["reinforce_variance"] = r.variance;
        j["reinforce_second_moment"] = r.second_moment;
      }
      if (r.has_other) {
        j["importance_weight_second_moment"] = r.iw2;
        j["trajectory_kl"] = r.kl;
      }
      text << j.dump() << "\n";
    } else {
      print_text(text, m, r, o,
                 o.mdp_file.empty() && o.cassandra_file.empty() && o.env.rfind("gridworld", 0) == 0 &&
                     o.env.find("map") == std::string::npos);
    }
    if (!o.write_model.empty()) write_file_atomically(o.write_model, model_text);
    out << text.str();
    return kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli

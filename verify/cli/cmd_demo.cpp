// mdnpg demo TOPIC: narrated walk-throughs of the paper's ideas for teaching (reports/TEACHING.md).
// Each topic computes everything it prints in the run (exact oracle from tabular/, the algorithms
// of lib/, the Theorem's constants of proofs_checks/), prints key numbers as parseable lines
// "value: NAME = NUMBER" (the CLI test recomputes them independently), and writes its figure
// data (verify/figure_data.hpp formats) into --out (default demo-TOPIC/). Deterministic in --seed.
// Nothing is written before every number of the topic has been computed.
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "parse.hpp"
#include "text_util.hpp"
#include "mdnpg/core/baselines.hpp"
#include "mdnpg/core/estimators.hpp"
#include "mdnpg/core/graph.hpp"
#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/core/sampling.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/verify/figure_data.hpp"

namespace mdnpg::cli {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

struct DemoOptions {
  std::uint64_t seed = 0;
  std::string out;
  int agents = 0;  // 0: the topic's default
  std::string topology = "ring";
  bool agents_given = false, topology_given = false;
};

/// What a topic writes: the narration on `out`, its figure files collected in memory and written
/// only once the topic has finished.
class Ctx {
 public:
  Ctx(const DemoOptions& o, std::ostream& out) : o_(o), out_(out) {}
  const DemoOptions& options() const { return o_; }
  void say(const std::string& text) { out_ << text << "\n"; }
  /// A key number, parseable: "value: NAME = NUMBER" with 17 significant digits.
  void value(const std::string& name, double v) {
    std::ostringstream s;
    s << std::setprecision(17) << v;
    out_ << "value: " << name << " = " << s.str() << "\n";
  }
  /// An integer key number (seeds: exact, not through a double).
  void integer(const std::string& name, std::uint64_t v) { out_ << "value: " << name << " = " << v << "\n"; }
  void figure(const verify::Figure& f) {
    files_.emplace_back(f.id + ".json", verify::figure_json(f));
    figures_.push_back(verify::plot_figure(f));
  }
  void matrix(const verify::MatrixFigure& m) {
    files_.emplace_back(m.id + ".json", verify::matrix_json(m));
    heatmaps_.push_back(verify::plot_heatmap(m));
  }
  const std::vector<reports::Figure>& figures() const { return figures_; }
  const std::vector<reports::Heatmap>& heatmaps() const { return heatmaps_; }
  /// A data file that is not a figure (e.g. raw states for recomputation).
  void data(const std::string& name, const std::string& text) { files_.emplace_back(name, text); }
  const std::vector<std::pair<std::string, std::string>>& files() const { return files_; }

 private:
  const DemoOptions& o_;
  std::ostream& out_;
  std::vector<reports::Figure> figures_;
  std::vector<reports::Heatmap> heatmaps_;
  std::vector<std::pair<std::string, std::string>> files_;
};

std::string num(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

/// The number of agents of a topic: --agents if given (within [lo, hi]), else the default.
int agents_or(const Ctx& c, int def, int lo, int hi) {
  const auto& o = c.options();
  if (!o.agents_given) return def;
  if (o.agents < lo || o.agents > hi)
    throw InvalidInput("options", "--agents", "", std::to_string(o.agents),
                       "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] for this topic");
  return o.agents;
}

Eigen::MatrixXd mixing(const std::string& topology, int n, std::uint64_t seed, const std::string& weights) {
  graph::TopologySpec spec;
  spec.name = topology;
  spec.num_agents = n;
  spec.seed = seed;
  const auto topo = graph::make_topology(spec);
  const auto scheme = graph::parse_weight_scheme(topo.fixed_scheme ? *topo.fixed_scheme : weights);
  return graph::to_dense(graph::mixing_matrix(topo.graph, scheme));
}

/// rho = ||W - J/n||_2 (eq. `def rho`) by a dense SVD.
double rho_of(const Eigen::MatrixXd& W) {
  const auto n = W.rows();
  const Eigen::MatrixXd D = W - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(D).singularValues()(0);
}

/// ||X - 1 (x) xbar||_F for X with one agent per row.
double consensus_norm(const Eigen::MatrixXd& X) {
  const Eigen::RowVectorXd mean = X.colwise().mean();
  return (X.rowwise() - mean).norm();
}

/// theta[s*A + a] as S rows of A numbers (the --theta format of `mdnpg exact`).
nlohmann::json theta_rows(const std::vector<double>& theta, int S, int A) {
  nlohmann::json rows = nlohmann::json::array();
  for (int s = 0; s < S; ++s)
    rows.push_back(std::vector<double>(theta.begin() + static_cast<std::ptrdiff_t>(s) * A, theta.begin() + static_cast<std::ptrdiff_t>(s + 1) * A));
  return rows;
}

std::vector<double> iota_vector(int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = i;
  return x;
}

double norm2(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return s;
}

core::AgentModels garnet_models(int n, int S, int A, int H, std::uint64_t seed) {
  core::AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(tabular::garnet({.num_states = S, .num_actions = A, .branching = 2, .gamma = 0.9, .horizon = H,
                                      .seed = derive_seed(seed, 1000 + static_cast<std::uint64_t>(i))}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(S, A);
  return m;
}

// ---------------------------------------------------------------------------------------------
// 1. consensus
// ---------------------------------------------------------------------------------------------
void demo_consensus(Ctx& c) {
  const int n = agents_or(c, 6, 4, 200);  // n >= 4: on 3 agents the ring is the complete graph
  const int d = 4, T = 30;
  Rng rng(derive_seed(c.options().seed, 1));
  Eigen::MatrixXd X0(n, d);  // agent i's copy theta_i^0 in row i
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) X0(i, k) = rng.uniform(-1.0, 1.0);
  c.say("Gossip averaging theta^{t+1} = W theta^t (the consensus step of Algorithm `alg: moentum pg`), n = " +
        std::to_string(n) + " agents, d = " + std::to_string(d) + ", random theta^0 from --seed.");
  c.say("W doubly stochastic (Assumption `assumption 6`) keeps the average thetabar^t fixed and contracts the");
  c.say("disagreement: ||theta^t - 1 thetabar|| <= rho^t ||theta^0 - 1 thetabar||, rho = ||W - J/n|| (eq. `def rho`).");
  std::vector<std::pair<std::string, Eigen::MatrixXd>> cases;
  for (const char* g : {"ring", "complete", "bipartite"}) cases.emplace_back(g, mixing(g, n, c.options().seed, "metropolis"));
  cases.emplace_back("identity", Eigen::MatrixXd::Identity(n, n));
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);  // cyclic shift: doubly stochastic, never mixes
  for (int i = 0; i < n; ++i) P(i, (i + 1) % n) = 1.0;
  cases.emplace_back("permutation", P);
  verify::Figure f{.id = "consensus", .title = "Consensus error of gossip averaging and the rho^t bound", .x_label = "t",
                   .y_label = "||theta^t - 1 thetabar^t||", .log_y = true, .series = {},
                   .notes = "W: Metropolis weights on ring/complete/bipartite; identity and a cyclic permutation are degenerate (rho = 1)."};
  for (const auto& [name, W] : cases) {
    const double rho = rho_of(W);
    Eigen::MatrixXd X = X0;
    const double e0 = consensus_norm(X0);
    verify::Series err{.name = name + ": error", .x = {}, .mean = {}, .lo = {}, .hi = {}};
    verify::Series bnd{.name = name + ": rho^t bound", .x = {}, .mean = {}, .lo = {}, .hi = {}};
    for (int t = 0; t <= T; ++t) {
      err.x.push_back(t);
      err.mean.push_back(consensus_norm(X));
      bnd.x.push_back(t);
      bnd.mean.push_back(std::pow(rho, t) * e0);
      X = W * X;
    }
    const double mean_drift = (X.colwise().mean() - X0.colwise().mean()).cwiseAbs().maxCoeff();
    // Rounding of T products W X: each adds at most n u max|X| per entry (max|X^t| <= max|X^0|
    // for a nonnegative doubly stochastic W), so the computed error may exceed rho^T e0 by
    // (T + 1) n u sqrt(n d) max|X^0| (what the demo's test allows).
    const double rounding = (T + 1) * n * std::numeric_limits<double>::epsilon() * std::sqrt(static_cast<double>(n) * d) *
                            X0.cwiseAbs().maxCoeff();
    c.say("  " + name + ": rho = " + num(rho) + ", error " + num(e0) + " -> " + num(err.mean.back()) + " after T = " +
          std::to_string(T) + " steps (bound " + num(bnd.mean.back()) + " + rounding " + num(rounding, 2) + "); the average moved by " +
          num(mean_drift, 2) + ".");
    c.value("rho[" + name + "]", rho);
    c.value("max_abs_theta0[" + name + "]", X0.cwiseAbs().maxCoeff());
    c.value("error_0[" + name + "]", e0);
    c.value("error_T[" + name + "]", err.mean.back());
    c.value("bound_T[" + name + "]", bnd.mean.back());
    f.series.push_back(std::move(err));
    f.series.push_back(std::move(bnd));
  }
  c.value("agents", n);
  c.value("dim", d);
  c.value("steps", T);
  c.say("What to look at: the error follows rho^t (the complete graph with W = J/n mixes in one step, rho = 0);");
  c.say("W = I and the permutation are doubly stochastic yet rho = 1: agents never agree, and every bound of the");
  c.say("Theorem (`main result`), which carries powers of 1/(1 - rho^2), is void. The smaller rho, the faster MDNPG's");
  c.say("copies theta_i track thetabar (Lemma `errorX`).");
  c.figure(f);
}

// ---------------------------------------------------------------------------------------------
// 2. tracking
// ---------------------------------------------------------------------------------------------
void demo_tracking(Ctx& c) {
  const int n = agents_or(c, 4, 2, 20);
  const int T = 15;
  auto models = garnet_models(n, 4, 3, 6, c.options().seed);
  const Eigen::MatrixXd W = mixing(c.options().topology, n, c.options().seed, "metropolis");
  core::MdnpgOptions mo;
  mo.iterations = T;
  mo.step_size = 0.05;
  mo.momentum = 0.2;
  mo.seed = c.options().seed;
  const core::InProcessCommunicator comm(W);
  verify::Series resid{.name = "max |ybar^{t+1} - vbar^t|", .x = {}, .mean = {}, .lo = {}, .hi = {}};
  verify::Series spread{.name = "max_i ||y_i^{t+1} - ybar^{t+1}||", .x = {}, .mean = {}, .lo = {}, .hi = {}};
  verify::Series vspread{.name = "max_i ||v_i^t - vbar^t||", .x = {}, .mean = {}, .lo = {}, .hi = {}};
  double scale = 0, max_resid = 0, max_record_resid = 0;
  nlohmann::json states = nlohmann::json::array();
  core::RunControl ctl;
  ctl.on_iteration = [&](const core::IterationRecord& r, const core::IterationState& st) {
    // Columns are agents (d x n). The identity ybar^{t+1} = vbar^t of eq. `eq: gt` (1^T W = 1^T).
    const Eigen::VectorXd ybar = st.y.rowwise().mean(), vbar = st.v.rowwise().mean();
    const double res = (ybar - vbar).cwiseAbs().maxCoeff();
    double sp = 0, vs = 0;
    for (int i = 0; i < st.y.cols(); ++i) {
      sp = std::max(sp, (st.y.col(i) - ybar).norm());
      vs = std::max(vs, (st.v.col(i) - vbar).norm());
    }
    scale = std::max({scale, st.y.cwiseAbs().maxCoeff(), st.v.cwiseAbs().maxCoeff()});
    max_resid = std::max(max_resid, res);
    max_record_resid = std::max(max_record_resid, r.tracker_identity_residual);
    resid.x.push_back(r.t);
    resid.mean.push_back(res);
    spread.x.push_back(r.t);
    spread.mean.push_back(sp);
    vspread.x.push_back(r.t);
    vspread.mean.push_back(vs);
    nlohmann::json vj = nlohmann::json::array(), yj = nlohmann::json::array();
    for (int i = 0; i < st.v.cols(); ++i) {
      vj.push_back(std::vector<double>(st.v.col(i).data(), st.v.col(i).data() + st.v.rows()));
      yj.push_back(std::vector<double>(st.y.col(i).data(), st.y.col(i).data() + st.y.rows()));
    }
    states.push_back({{"t", r.t}, {"v", vj}, {"y", yj}});
  };
  core::run_mdnpg(models, comm, std::vector<double>(static_cast<std::size_t>(models.parametrization->num_params()), 0.0), mo, ctl);
  // Tolerance: y^{t+1} is t + 1 gossip products of sums of estimators; each product of a row of W
  // (at most n terms) with a vector adds at most n u max|entry| per entry, and the updates add
  // 3 u max|entry|; summed over the T + 1 steps: (T + 1)(n + 3) u scale, doubled for the means.
  const double tol = 2.0 * (T + 1) * (n + 3) * (kEps / 2) * scale;
  c.say("Gradient tracking (eq. `eq: gt`): y^{t+1} = W (y^t + v^t - v^{t-1}), y^1 = W v^0. Since 1^T W = 1^T, the");
  c.say("average tracker equals the average estimator at every step, ybar^{t+1} = vbar^t, though each agent's y_i");
  c.say("differs: it mixes its neighbours' estimators. MDNPG on " + std::to_string(n) + " Garnet tasks (one per agent), " +
        printable(c.options().topology) + " graph, T = " + std::to_string(T) + ".");
  c.say("  max over t of max |ybar^{t+1} - vbar^t| = " + num(max_resid, 3) + " (rounding; tolerance " + num(tol, 3) + ")");
  c.say("  largest tracker spread max_i ||y_i - ybar|| = " + num(*std::max_element(spread.mean.begin(), spread.mean.end())) +
        ", estimator spread max_i ||v_i - vbar|| = " + num(*std::max_element(vspread.mean.begin(), vspread.mean.end())));
  c.say("What to look at: the residual stays at rounding level while the spread does not vanish: each y_i is a local");
  c.say("view of the team gradient, and Lemma `lemma tracking` bounds the spread by the consensus rate rho.");
  c.value("max_tracker_residual", max_resid);
  c.value("max_tracker_residual_record", max_record_resid);
  c.value("tracker_residual_tolerance", tol);
  c.value("max_tracker_spread", *std::max_element(spread.mean.begin(), spread.mean.end()));
  c.figure({.id = "tracking", .title = "Gradient tracking: average identity and tracker spread", .x_label = "t",
            .y_label = "norm", .log_y = true, .series = {resid, spread, vspread},
            .notes = "tracking_states.json holds v^t and y^{t+1} per agent (one list of d numbers per agent)."});
  // The raw states, so that a reader (and the CLI test) can recompute the identity.
  c.data("tracking_states.json", states.dump() + "\n");
}

// ---------------------------------------------------------------------------------------------
// 3. variance-reduction
// ---------------------------------------------------------------------------------------------
void demo_variance_reduction(Ctx& c) {
  const int S = 4, A = 3, H = 6, T = 20, K = 400;
  const double eta_path = 1.5;
  const std::uint64_t garnet_seed = derive_seed(c.options().seed, 3);
  const auto mdp = tabular::garnet({.num_states = S, .num_actions = A, .branching = 2, .gamma = 0.9, .horizon = H,
                                    .seed = garnet_seed});
  const auto param = tabular::SoftmaxParametrization::tabular(S, A);
  // A fixed path theta^0 = 0, theta^{t+1} = theta^t + eta grad V(theta^t) (exact ascent), so that
  // the estimators at every t can be compared with the exact gradient over K independent runs.
  std::vector<tabular::SoftmaxPolicy<double>> path;
  std::vector<std::vector<double>> grad;
  std::vector<double> th(static_cast<std::size_t>(S * A), 0.0);
  for (int t = 0; t <= T; ++t) {
    path.emplace_back(param, th);
    grad.push_back(tabular::policy_gradient(mdp, path.back()));
    for (std::size_t k = 0; k < th.size(); ++k) th[k] += eta_path * grad.back()[k];
  }
  const std::vector<double> betas = {1.0, 0.5, 0.2, 0.05};
  const std::size_t V = betas.size() + 1;  // the last variant: beta = 0.2 without the importance weight
  const double beta_now = 0.2;
  std::vector<std::vector<double>> mse(V, std::vector<double>(T + 1, 0.0)), mse_sq(V, std::vector<double>(T + 1, 0.0));
  std::vector<std::vector<std::vector<double>>> mean(V, std::vector<std::vector<double>>(T + 1, std::vector<double>(S * A, 0.0)));
  for (int k = 0; k < K; ++k) {
    Rng rng(derive_seed(c.options().seed, 100 + static_cast<std::uint64_t>(k)));
    std::vector<std::vector<double>> v(V);
    for (int t = 0; t <= T; ++t) {
      const auto table = tabular::policy_table(path[t]);
      const auto tau = core::sample_trajectory(mdp, table, rng);
      const auto g = core::reinforce_gradient(tau, path[t], mdp.gamma(), 0.0);
      for (std::size_t j = 0; j < V; ++j) {
        if (t == 0) {
          v[j] = g;  // v^0 = g(tau^0 | theta^0) (B = 1)
        } else if (j < betas.size()) {
          v[j] = core::momentum_estimate(tau, v[j], path[t - 1], path[t], mdp.gamma(), 0.0, betas[j]);
        } else {  // the same recursion with omega replaced by 1
          const auto g_old = core::reinforce_gradient(tau, path[t - 1], mdp.gamma(), 0.0);
          for (std::size_t q = 0; q < g.size(); ++q)
            v[j][q] = beta_now * g[q] + (1 - beta_now) * (v[j][q] + g[q] - g_old[q]);
        }
        const double e = norm2(v[j], grad[t]);
        mse[j][t] += e / K;
        mse_sq[j][t] += e * e / K;
        for (std::size_t q = 0; q < g.size(); ++q) mean[j][t][q] += v[j][q] / K;
      }
    }
  }
  verify::Figure ferr{.id = "variance_reduction_error", .title = "Estimator error E||v^t - grad V(theta^t)||^2 (Monte Carlo over runs)",
                      .x_label = "t", .y_label = "mean squared error", .log_y = true, .series = {},
                      .notes = "beta = 1 is plain REINFORCE (eq. `eq: grad2`); 'exact Var' is its exact variance (tabular::reinforce_moments)."};
  const auto names = [&](std::size_t j) {
    return j < betas.size() ? (betas[j] == 1.0 ? std::string("REINFORCE (beta = 1)") : "momentum beta = " + num(betas[j]))
                            : "beta = " + num(beta_now) + " without importance weight";
  };
  for (std::size_t j = 0; j < V; ++j) ferr.series.push_back({.name = names(j), .x = iota_vector(T + 1), .mean = mse[j], .lo = {}, .hi = {}});
  verify::Series exact_var{.name = "exact Var of REINFORCE", .x = iota_vector(T + 1), .mean = {}, .lo = {}, .hi = {}};
  for (int t = 0; t <= T; ++t) exact_var.mean.push_back(tabular::reinforce_moments(mdp, path[t], 0.0).variance);
  ferr.series.push_back(exact_var);
  // Bias: ||mean of v^t - grad V(theta^t)|| against its Monte Carlo standard error sqrt(MSE/K)
  // (an unbiased estimator has E||mean - E v||^2 = tr Cov(v)/K <= MSE/K).
  verify::Figure fb{.id = "variance_reduction_bias", .title = "Bias of the momentum estimator with and without the importance weight",
                    .x_label = "t", .y_label = "||mean_runs v^t - grad V(theta^t)|| / sqrt(MSE/K)", .log_y = false, .series = {},
                    .notes = "K = " + std::to_string(K) + " runs; values near 1 are Monte Carlo noise, larger values are bias."};
  double ratio_with = 0, ratio_without = 0;
  for (std::size_t j : {std::size_t{2}, V - 1}) {
    verify::Series s{.name = names(j), .x = iota_vector(T + 1), .mean = {}, .lo = {}, .hi = {}};
    for (int t = 0; t <= T; ++t) s.mean.push_back(std::sqrt(norm2(mean[j][t], grad[t]) / (mse[j][t] / K)));
    (j == 2 ? ratio_with : ratio_without) = *std::max_element(s.mean.begin(), s.mean.end());
    fb.series.push_back(s);
  }
  const double se_T = std::sqrt(std::max(0.0, mse_sq[0][T] - mse[0][T] * mse[0][T]) / K);
  c.say("The momentum estimator of eq. `eq: momentum`: v^t = beta g(tau^t|theta^t) + (1 - beta)(v^{t-1} + g(tau^t|theta^t)");
  c.say("- omega g(tau^t|theta^{t-1})), one trajectory tau^t ~ p(.|theta^t) per step, omega = p(tau|theta^{t-1})/p(tau|theta^t)");
  c.say("(eq. `eq important sampling`). Garnet S = " + std::to_string(S) + ", A = " + std::to_string(A) + ", H = " +
        std::to_string(H) + ", along a fixed ascent path (eta = " + num(eta_path) + ", T = " + std::to_string(T) + "), " +
        std::to_string(K) + " independent runs.");
  for (std::size_t j = 0; j + 1 < V; ++j) {
    double avg = 0;
    for (int t = T / 2; t <= T; ++t) avg += mse[j][t] / (T - T / 2 + 1);
    c.say("  " + names(j) + ": mean squared error over t >= T/2 = " + num(avg));
    c.value("mse_late[beta=" + num(betas[j]) + "]", avg);
  }
  c.say("  REINFORCE at t = T: Monte Carlo " + num(mse[0][T]) + " +- " + num(se_T, 2) + " vs exact Var " + num(exact_var.mean.back()));
  c.say("  bias / standard error, max over t: with omega " + num(ratio_with) + ", without omega " + num(ratio_without));
  std::size_t best = 0;
  double best_mse = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j + 1 < V; ++j) {
    double avg = 0;
    for (int t = T / 2; t <= T; ++t) avg += mse[j][t] / (T - T / 2 + 1);
    if (avg < best_mse) best_mse = avg, best = j;
  }
  c.say("What to look at: a smaller beta averages more past trajectories; here the error is smallest at beta = " + num(betas[best]) +
        (best + 2 < V ? std::string(" and rises again below it: the corrections omega g(tau|theta^{t-1}) carry Var(omega),") : std::string(",")));
  c.say("which grows with the step between theta^{t-1} and theta^t (Lemma `variance of importance weight`), and a small");
  c.say("beta keeps them longer. The correction g(tau|theta^t) -");
  c.say("omega g(tau|theta^{t-1}) is unbiased for grad V(theta^t) - grad V(theta^{t-1}) only with omega: tau is drawn");
  c.say("under theta^t, not theta^{t-1}. Dropping omega leaves a bias that no number of runs averages away.");
  c.value("reinforce_mse_T", mse[0][T]);
  c.value("reinforce_mse_T_standard_error", se_T);
  c.value("reinforce_exact_variance_T", exact_var.mean.back());
  c.value("bias_ratio_with_weight", ratio_with);
  c.value("bias_ratio_without_weight", ratio_without);
  c.value("runs", K);
  c.integer("garnet_seed", garnet_seed);
  c.figure(ferr);
  // The path theta^0..theta^T in the --theta format of `mdnpg exact` ({"theta": S x A}), so that
  // the exact variance can be recomputed from the garnet seed.
  nlohmann::json pj = nlohmann::json::array();
  for (const auto& p : path) pj.push_back({{"theta", theta_rows(p.theta(), S, A)}});
  c.data("variance_reduction_path.json", pj.dump() + "\n");
  c.figure(fb);
}

// ---------------------------------------------------------------------------------------------
// 4. natural-gradient
// ---------------------------------------------------------------------------------------------
void demo_natural_gradient(Ctx& c) {
  const int S = 5, A = 4, H = 8, T = 60;
  // eta: F^+ grad V is of the size of H times an advantage, so eta = 0.05 moves a logit by a
  // fraction of the reward range per step; much larger steps let NPG pinv overshoot into
  // logits whose probabilities underflow.
  const double eta = 0.05, logit = 5.0;
  core::AgentModels models;
  const std::uint64_t garnet_seed = derive_seed(c.options().seed, 4);
  models.mdps.push_back(tabular::garnet({.num_states = S, .num_actions = A, .branching = 2, .gamma = 0.9, .horizon = H,
                                         .seed = garnet_seed}));
  models.parametrization = tabular::SoftmaxParametrization::tabular(S, A);
  const auto& mdp = models.mdps[0];
  // The plateau: in every state the action worst under the uniform policy (smallest Q_0) gets
  // logit 5, so pi puts ~ e^5/(e^5 + A - 1) on it and the gradient through the others is tiny.
  const auto uniform = tabular::tabular_softmax<double>(S, A, std::vector<double>(S * A, 0.0));
  const auto vt = tabular::value_tables(mdp, uniform);
  std::vector<double> theta0(S * A, 0.0);
  for (int s = 0; s < S; ++s) {
    int worst = 0;
    for (int a = 1; a < A; ++a)
      if (vt.Q[static_cast<std::size_t>(s * A + a)] < vt.Q[static_cast<std::size_t>(s * A + worst)]) worst = a;
    theta0[static_cast<std::size_t>(s * A + worst)] = logit;
  }
  verify::Figure fv{.id = "natural_gradient_value", .title = "PG vs NPG from a softmax plateau (exact gradients, n = 1)",
                    .x_label = "iteration t", .y_label = "V(theta^t)", .log_y = false, .series = {},
                    .notes = "same eta for all; damped NPG uses (F + 0.1 I)^-1, pinv uses F^+."};
  struct Method {
    std::string name;
    core::CentralizedMethod m;
    core::PreconditionerKind k;
  };
  const std::vector<Method> methods = {{"PG", core::CentralizedMethod::PolicyGradient, core::PreconditionerKind::Identity},
                                       {"NPG damped", core::CentralizedMethod::NaturalPolicyGradient, core::PreconditionerKind::FisherDamped},
                                       {"NPG pinv", core::CentralizedMethod::NaturalPolicyGradient, core::PreconditionerKind::FisherPseudoInverse}};
  std::vector<double> finals;
  for (const auto& m : methods) {
    core::CentralizedExactOptions co;
    co.method = m.m;
    co.step_size = eta;
    co.iterations = T;
    if (m.m == core::CentralizedMethod::NaturalPolicyGradient) co.preconditioner.kind = m.k;
    const auto res = core::run_centralized_exact(models, theta0, co);
    verify::Series s{.name = m.name, .x = {}, .mean = {}, .lo = {}, .hi = {}};
    for (const auto& r : res.records) {
      s.x.push_back(r.t);
      s.mean.push_back(r.value_at_mean);
    }
    finals.push_back(s.mean.back());
    fv.series.push_back(std::move(s));
  }
  const tabular::SoftmaxPolicy<double> pol0(models.parametrization, theta0);
  const auto an = tabular::analyze(mdp, pol0);
  const auto F = an.fisher.to_dense();
  const int d = S * A;
  const Eigen::MatrixXd Fm = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(F.data(), d, d);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Fm).eigenvalues();
  // Eigenvalues of the zero directions (the softmax shift 1 per state) are rounding-level:
  // |lambda| <= d u ||F||; the smallest eigenvalue above it is the plateau's curvature.
  const double zero_tol = d * kEps * ev.cwiseAbs().maxCoeff();
  double lmin = std::numeric_limits<double>::infinity();
  int zeros = 0;
  for (int k = 0; k < d; ++k) {
    if (ev(k) > zero_tol) lmin = std::min(lmin, ev(k));
    else ++zeros;
  }
  double g2 = 0;
  for (double x : an.gradient) g2 += x * x;
  c.say("Natural policy gradient (eq. `eq: npgupdate`): theta <- theta + eta F(theta)^+ grad V, F the Fisher matrix of");
  c.say("eq. `def fim`. Garnet S = " + std::to_string(S) + ", A = " + std::to_string(A) + ", H = " + std::to_string(H) +
        ", started on a plateau: logit " + num(logit) + " on each state's worst action; eta = " + num(eta) + ", T = " + std::to_string(T) + ".");
  c.say("  V(theta^0) = " + num(fv.series[0].mean.front()) + ", ||grad V(theta^0)||^2 = " + num(g2, 3));
  for (std::size_t k = 0; k < methods.size(); ++k) c.say("  " + methods[k].name + ": V(theta^T) = " + num(finals[k]));
  c.say("  Fisher at theta^0: " + std::to_string(an.fisher.blocks.size()) + " per-state blocks c_s (diag pi_s - pi_s pi_s^T) of size " +
        std::to_string(A) + "; eigenvalues: " + std::to_string(zeros) + " zero (one softmax shift per state), smallest nonzero " +
        num(lmin, 3) + ", largest " + num(ev.maxCoeff(), 3));
  c.say("What to look at: the plain gradient is scaled by the policy's own probabilities, tiny on the plateau; F^+");
  c.say("divides them out, so NPG leaves the plateau at once. F is singular (the shifts), so NPG needs F^+ or F + eps I:");
  c.say("the damped step is bounded by 1/eps where F is small, which is exactly where the plateau lives.");
  c.value("value_0", fv.series[0].mean.front());
  c.value("value_T[PG]", finals[0]);
  c.value("value_T[NPG damped]", finals[1]);
  c.value("value_T[NPG pinv]", finals[2]);
  c.value("grad_norm2_0", g2);
  c.value("fisher_zero_eigenvalues", zeros);
  c.value("fisher_lambda_min_nonzero", lmin);
  c.value("fisher_lambda_max", ev.maxCoeff());
  c.integer("garnet_seed", garnet_seed);
  c.figure(fv);
  c.data("natural_gradient_theta0.json", nlohmann::json({{"theta", theta_rows(theta0, S, A)}}).dump() + "\n");
  c.matrix({.id = "natural_gradient_fisher", .title = "Fisher matrix F(theta^0) (index s*A + a)", .rows = d, .cols = d, .values = F,
            .notes = "block diagonal over states (tabular softmax), A = " + std::to_string(A) + "."});
}

// ---------------------------------------------------------------------------------------------
// 5. fisher-blocks
// ---------------------------------------------------------------------------------------------
void demo_fisher_blocks(Ctx& c) {
  const int n = agents_or(c, 2, 2, 2);
  tabular::CoopNavOptions co;
  co.rows = 2;
  co.cols = 2;
  co.num_agents = n;
  co.seed = c.options().seed;
  const auto cm = tabular::cooperative_navigation(co);
  const auto param = cm.parametrization();
  const int d = param->num_params(), S = cm.num_states(), Aj = cm.num_joint_actions();
  Rng rng(derive_seed(c.options().seed, 5));
  std::vector<double> theta(static_cast<std::size_t>(d));
  for (auto& x : theta) x = rng.uniform(-1.0, 1.0);
  const tabular::SoftmaxPolicy<double> pol(param, theta);
  const auto an = tabular::analyze(cm.team(), pol);
  const auto F = an.fisher.to_dense();
  const auto& blocks = param->agent_blocks();
  auto owner = [&](int k) {
    for (std::size_t j = 0; j < blocks.size(); ++j)
      if (k >= blocks[j].offset && k < blocks[j].offset + blocks[j].size) return static_cast<int>(j);
    return -1;
  };
  double off = 0, on = 0;
  for (int i = 0; i < d; ++i)
    for (int k = 0; k < d; ++k) {
      const double x = std::abs(F[static_cast<std::size_t>(i) * d + k]);
      (owner(i) == owner(k) ? on : off) = std::max(owner(i) == owner(k) ? on : off, x);
    }
  // Tolerance: an entry is c_s sum_a pi(a|s) psi_i psi_j over the Aj joint actions, |psi| <= 1, so
  // its rounding error is at most (Aj + 2) u c_s <= (Aj + 2) u max_s c_s; the exact value is 0.
  const double cmax = *std::max_element(an.average_occupancy.begin(), an.average_occupancy.end());
  const double tol = (Aj + 2) * (kEps / 2) * cmax;
  // Contrast: a joint softmax over the Aj joint actions (tabular(S, Aj)), random theta.
  const auto jparam = tabular::SoftmaxParametrization::tabular(S, Aj);
  std::vector<double> jtheta(static_cast<std::size_t>(S * Aj));
  for (auto& x : jtheta) x = rng.uniform(-1.0, 1.0);
  const tabular::SoftmaxPolicy<double> jpol(jparam, jtheta);
  const auto jan = tabular::analyze(cm.team(), jpol);
  const auto& jb = jan.fisher.blocks.front();
  const int m = static_cast<int>(jb.index.size());
  long long jnz = 0;
  double jmax_off = 0;
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < m; ++k)
      if (i != k) {
        const double x = std::abs(jb.matrix[static_cast<std::size_t>(i) * m + k]);
        jmax_off = std::max(jmax_off, x);
        if (x > tol) ++jnz;
      }
  c.say("Collaborative MARL with the product policy pi(a|s) = prod_j pi_j(a_j|s) (eq. `eq: pi1`): cooperative navigation,");
  c.say(std::to_string(n) + " agents on a 2x2 grid, " + std::to_string(S) + " joint states, " + std::to_string(Aj) +
        " joint actions, theta = [theta_1; theta_2] with d = " + std::to_string(d) + ", random theta from --seed.");
  c.say("Lemma `lemma: FIM` (eq. `eq: lemmafim`): F is block diagonal over agents, because given s the agents' actions are");
  c.say("independent and each score has mean zero, so E[psi_1 psi_2^T | s] = 0.");
  c.say("  largest |F_ij| inside an agent's block " + num(on, 3) + ", largest across agents " + num(off, 3) + " (rounding bound " + num(tol, 3) + ")");
  c.say("  joint softmax (one logit per joint action) on the same model: a " + std::to_string(m) + "x" + std::to_string(m) +
        " block per state, " + std::to_string(jnz) + " nonzero off-diagonal entries in state 0's, largest " + num(jmax_off, 3));
  c.say("What to look at: with the product policy each agent can precondition with its own block (its own Fisher),");
  c.say("which is what makes NPG decentralizable; a joint softmax couples every joint action and has no agent split.");
  c.value("max_in_block", on);
  c.value("max_off_block", off);
  c.value("off_block_tolerance", tol);
  c.value("joint_state0_nonzero_offdiagonal", static_cast<double>(jnz));
  c.value("joint_state0_max_offdiagonal", jmax_off);
  c.value("params", d);
  c.value("agent_block_size", blocks.front().size);
  c.matrix({.id = "fisher_blocks_product", .title = "Fisher matrix of the product policy (agent blocks)", .rows = d, .cols = d,
            .values = F, .notes = "agent j owns parameters [j*" + std::to_string(blocks.front().size) + ", (j+1)*" +
                                  std::to_string(blocks.front().size) + ")."});
  c.matrix({.id = "fisher_blocks_joint_state0", .title = "Joint-softmax Fisher, state 0 block", .rows = m, .cols = m,
            .values = std::vector<double>(jb.matrix.begin(), jb.matrix.end()), .notes = "one parameter per joint action"});
}

// ---------------------------------------------------------------------------------------------
// 6. rate
// ---------------------------------------------------------------------------------------------
void demo_rate(Ctx& c) {
  const int n = agents_or(c, 3, 2, 10);
  const std::vector<int> Ts = {8, 16, 32, 64};
  const int seeds = 3;
  auto models = garnet_models(n, 4, 3, 6, c.options().seed);
  const Eigen::MatrixXd W = mixing(c.options().topology, n, c.options().seed, "metropolis");
  const core::InProcessCommunicator comm(W);
  verify::Series s{.name = "MDNPG", .x = {}, .mean = {}, .lo = {}, .hi = {}};
  for (int T : Ts) {
    double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (int k = 0; k < seeds; ++k) {
      core::MdnpgOptions mo;
      mo.iterations = T;
      mo.step_size = 0.05;
      mo.momentum = 0.2;
      mo.seed = derive_seed(c.options().seed, 600 + static_cast<std::uint64_t>(k));
      const auto res = core::run_mdnpg(models, comm, std::vector<double>(static_cast<std::size_t>(models.parametrization->num_params()), 0.0), mo);
      double avg = 0;
      for (const auto& r : res.records) avg += r.grad_norm2_avg / static_cast<double>(res.records.size());
      sum += avg / seeds;
      lo = std::min(lo, avg);
      hi = std::max(hi, avg);
    }
    s.x.push_back(static_cast<double>(n) * T);
    s.mean.push_back(sum);
    s.lo.push_back(lo);
    s.hi.push_back(hi);
  }
  // Least-squares slope of log(mean) against log(nT).
  double mx = 0, my = 0;
  const double m = static_cast<double>(s.x.size());
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    mx += std::log(s.x[k]) / m;
    my += std::log(s.mean[k]) / m;
  }
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    sxy += (std::log(s.x[k]) - mx) * (std::log(s.mean[k]) - my);
    sxx += (std::log(s.x[k]) - mx) * (std::log(s.x[k]) - mx);
  }
  const double slope = sxy / sxx;
  c.say("A miniature rate study: MDNPG on " + std::to_string(n) + " Garnet tasks, " + printable(c.options().topology) +
        " graph, eta = 0.05, beta = 0.2, for T in {8, 16, 32, 64}, " + std::to_string(seeds) + " seeds each.");
  c.say("The Theorem (`main result`) bounds the average (1/(T+1)) sum_t E||grad V(theta_i^t)||^2; with the Corollary's");
  c.say("parameter choices (`corollary`) it decays like (nT)^(-2/3). Here the exact average per run:");
  for (std::size_t k = 0; k < s.x.size(); ++k)
    c.say("  nT = " + num(s.x[k]) + ": mean " + num(s.mean[k]) + " (seeds from " + num(s.lo[k]) + " to " + num(s.hi[k]) + ")");
  c.say("  fitted log-log slope against nT: " + num(slope, 3) + " (the Corollary's rate is -2/3 with its own eta, beta, B)");
  c.say("What to look at: the slope is a property of this small run with fixed eta and beta, not a proof of the rate;");
  c.say("few seeds and short T make it noisy. Compare the bands: the spread across seeds is the sampling noise.");
  c.value("slope", slope);
  for (std::size_t k = 0; k < s.x.size(); ++k) c.value("mean_grad_norm2[nT=" + num(s.x[k], 10) + "]", s.mean[k]);
  c.figure({.id = "rate", .title = "Average exact ||grad V||^2 against nT", .x_label = "nT", .y_label = "(1/(T+1)) sum_t ||grad V(theta_i^t)||^2",
            .log_x = true, .log_y = true, .series = {s}, .notes = "band: min and max over seeds; mean over seeds."});
}

// ---------------------------------------------------------------------------------------------
// 7. theory-vs-practice
// ---------------------------------------------------------------------------------------------
void demo_theory_vs_practice(Ctx& c) {
  const int n = agents_or(c, 4, 2, 6);  // 4: the ring is not the complete graph
  const int T = 10;
  auto models = garnet_models(n, 3, 2, 4, c.options().seed);
  const Eigen::MatrixXd W = mixing(c.options().topology, n, c.options().seed, "metropolis");
  core::MdnpgOptions mo;
  mo.iterations = T;
  mo.step_size = 0.05;
  mo.momentum = 0.2;
  mo.seed = c.options().seed;
  const std::vector<double> theta0(static_cast<std::size_t>(models.parametrization->num_params()), 0.0);
  const auto run = proofs_checks::make_run_instance(models, W, mo, theta0, "demo theory-vs-practice");
  const auto pc = proofs_checks::paper_constants(run);
  const double delta = proofs_checks::delta_upper_bound(run);
  const auto glob = proofs_checks::theorem_constants(pc, run, delta, true);
  const auto path = proofs_checks::theorem_constants(pc, run, delta, false);
  double observed = 0;
  verify::Series gs{.name = "(1/n) sum_i ||grad V(theta_i^t)||^2", .x = {}, .mean = {}, .lo = {}, .hi = {}};
  for (const auto& r : run.records) {
    observed += r.grad_norm2_avg / static_cast<double>(run.records.size());
    gs.x.push_back(r.t);
    gs.mean.push_back(r.grad_norm2_avg);
  }
  const double b_glob = glob.bound(mo.step_size, mo.momentum, mo.batch_size, T);
  const double b_path = path.bound(mo.step_size, mo.momentum, mo.batch_size, T);
  c.say("The Theorem (`main result`) for a small instance: MDNPG on " + std::to_string(n) + " Garnet tasks (S = 3, A = 2, H = 4), " +
        printable(c.options().topology) + " graph, eta = " + num(mo.step_size) + ", beta = " + num(mo.momentum) + ", T = " + std::to_string(T) + ".");
  c.say("Constants (proofs_checks::theorem_constants), global form (the paper's sup values) / path-local form (values on this run):");
  c.say("  rho = " + num(glob.rho) + ", mu_F = " + num(glob.mu_F) + ", kappa_F = " + num(glob.kappa_F) + ", L = " + num(glob.L) +
        ", Phi^2 = " + num(glob.Phi2) + " / " + num(path.Phi2));
  c.say("  eta_max = " + num(glob.eta_max, 3) + " / " + num(path.eta_max, 3) + " against the practical eta = " + num(mo.step_size) +
        " (ratio eta/eta_max, path-local: " + num(mo.step_size / path.eta_max, 3) + ")");
  c.say("  Corollary T_min = " + num(glob.corollary_T_min, 3) + " iterations before the Corollary applies");
  // The 8-term expression evaluated at this run's eta, beta: a bound only inside the Theorem's
  // conditions, which no eta meets in the global form when eta_max = 0 (said on the line).
  c.say("  bound on (1/(T+1)) sum_t E||grad V||^2: " + num(b_glob, 3) +
        (glob.eta_max > 0 ? "" : " (the expression only: no eta meets the global conditions, so it bounds nothing)") + " / " +
        num(b_path, 3) + "; this run shows " + num(observed, 3) + " (path-local bound / observed = " + num(b_path / observed, 3) + ")");
  c.say("What to look at: in the global form sup Var(omega) is unbounded for softmax policies, so Phi^2 = " + num(glob.Phi2) +
        " and eta_max = " + num(glob.eta_max, 3) + (glob.eta_max > 0 ? "" : ": no step size meets the global conditions") + ".");
  c.say("With the run's own values the admissible eta is " + num(mo.step_size / path.eta_max, 3) + " times smaller than the eta used,");
  c.say("and the bound exceeds what the run shows " + num(b_path / observed, 3) + " times: the Theorem gives the rate's shape,");
  c.say("not usable constants.");
  c.value("rho", glob.rho);
  c.value("L", glob.L);
  c.value("kappa_F", glob.kappa_F);
  c.value("Phi2_global", glob.Phi2);
  c.value("Phi2_path", path.Phi2);
  c.value("eta_max_global", glob.eta_max);
  c.value("eta_max_path", path.eta_max);
  c.value("eta", mo.step_size);
  c.value("corollary_T_min", glob.corollary_T_min);
  c.value("bound_global", b_glob);
  c.value("bound_path", b_path);
  c.value("observed", observed);
  c.value("looseness_path", b_path / observed);
  c.figure({.id = "theory_vs_practice", .title = "Exact ||grad V||^2 along the run (its mean is the Theorem's left side)",
            .x_label = "t", .y_label = "(1/n) sum_i ||grad V(theta_i^t)||^2", .log_y = true, .series = {gs},
            .notes = "path-local bound " + num(b_path, 6) + ", observed mean " + num(observed, 6)});
}

struct Topic {
  std::string name, summary;
  std::function<void(Ctx&)> run;
  bool uses_agents = false, uses_topology = false;
};

const std::vector<Topic>& topics() {
  static const std::vector<Topic> t = {
      {"consensus", "gossip averaging on ring/complete/bipartite and degenerate W against the rho^t bound", demo_consensus, true, false},
      {"tracking", "gradient tracking: ybar^{t+1} = vbar^t exactly while the trackers differ", demo_tracking, true, true},
      {"variance-reduction", "momentum estimator vs REINFORCE for several beta; the importance weight removes a bias", demo_variance_reduction, false, false},
      {"natural-gradient", "PG vs NPG from a softmax plateau; the Fisher matrix and its per-state blocks", demo_natural_gradient, false, false},
      {"fisher-blocks", "product policy: the agent-block-diagonal Fisher of Lemma `lemma: FIM`, joint softmax as contrast", demo_fisher_blocks, true, false},
      {"rate", "a miniature rate study: log-log slope of the average exact ||grad V||^2 against nT", demo_rate, true, true},
      {"theory-vs-practice", "the Theorem's constants for a small model beside what a run shows", demo_theory_vs_practice, true, true},
  };
  return t;
}

std::string topic_list() {
  std::string s;
  for (const auto& t : topics()) s += "  " + t.name + std::string(20 - std::min<std::size_t>(19, t.name.size()), ' ') + t.summary + "\n";
  return s;
}

}  // namespace

Command make_demo_command() {
  Command c;
  c.name = "demo";
  c.summary = "narrated teaching walk-throughs of the paper (mdnpg demo lists the topics)";
  c.run = [](const std::vector<std::string>& args, std::ostream& out, std::ostream& err) -> int {
    if (args.empty()) {
      out << "mdnpg demo TOPIC [--seed S] [--out DIR] [--agents N] [--topology NAME]\n\ntopics:\n" << topic_list();
      return kExitOk;
    }
    DemoOptions o;
    std::string topic;
    CLI::App app{"mdnpg demo: a narrated walk-through of one idea of the paper, its figure data written to --out.\n\ntopics:\n" + topic_list()};
    app.add_option("topic", topic, "the topic (mdnpg demo lists them)")->required();
    add_seed_option(app, o.seed, "root seed (default 0); the output is a function of it");
    app.add_option("--out", o.out, "folder for the figure data (default demo-TOPIC)");
    app.add_option("--agents", o.agents, "number of agents (topics consensus, tracking, fisher-blocks, rate, theory-vs-practice)");
    app.add_option("--topology", o.topology, "communication graph (topics tracking, rate, theory-vs-practice; default ring)");
    if (!parse_or_help(app, args, out)) return kExitOk;
    o.agents_given = app.count("--agents") > 0;
    o.topology_given = app.count("--topology") > 0;
    const Topic* t = nullptr;
    for (const auto& x : topics())
      if (x.name == topic) t = &x;
    if (!t) {
      err << "mdnpg demo: unknown topic '" << printable(topic) << "'; topics:\n" << topic_list();
      return kExitInvalid;
    }
    if (o.agents_given && !t->uses_agents)
      throw InvalidInput("options", "--agents", "", std::to_string(o.agents), "not used by demo " + t->name);
    if (o.topology_given && !t->uses_topology)
      throw InvalidInput("options", "--topology", "", printable(o.topology), "not used by demo " + t->name);
    if (o.out.empty()) o.out = "demo-" + t->name;
    std::ostringstream text;  // printed only when the topic succeeded
    Ctx ctx(o, text);
    ctx.say("== mdnpg demo " + t->name + " (seed " + std::to_string(o.seed) + ") ==");
    t->run(ctx);
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) throw InvalidInput(printable(o.out), "--out", "", printable(o.out), "a folder that can be created (" + ec.message() + ")");
    std::string written;
    for (const auto& [name, body] : ctx.files()) {
      const std::string path = (std::filesystem::path(o.out) / name).string();
      write_file_atomically(path, body);
      written += " " + name;
    }
    // The figures, rendered with gnuplot beside their data (.dat, .gp, .svg, .png, .pdf).
    std::string rendered, warnings;
    auto note = [&](const reports::RenderResult& r) {
      if (r.rendered) rendered += " " + r.name + ".{svg,png,pdf}";
      else warnings += "warning: figure " + r.name + " not rendered: " + r.message + "\n";
    };
    for (const auto& f : ctx.figures()) note(reports::render(f, o.out));
    for (const auto& h : ctx.heatmaps()) note(reports::render(h, o.out));
    out << text.str() << "figure data written to " << printable(o.out) << "/:" << printable(written) << "\n";
    if (!rendered.empty()) out << "figures rendered in " << printable(o.out) << "/:" << printable(rendered) << "\n";
    err << warnings;
    return kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli

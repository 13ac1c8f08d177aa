// The rate study's design (rate_study.hpp): default and quick studies, validation, the cells,
// a cell's models and W, and the run of one cell with its measured quantity and Fisher snapshot.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <Eigen/Dense>

#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/verify/rate_detail.hpp"

namespace mdnpg::verify {

RateStudyOptions default_rate_study() {
  RateStudyOptions o;
  o.algorithms = {RateAlgorithm::Mdnpg, RateAlgorithm::Mdpgt, RateAlgorithm::DecentralizedPg};
  o.agents = {1, 2, 4, 8};
  o.iterations = {10, 32, 100, 316, 1000, 3162, 10000};  // three decades, half-decade steps
  o.topologies = {"ring", "complete"};  // rho = 1/3 (n = 4), 0.80 (n = 8) on the ring; rho = 0 on the complete graph
  o.seeds = 4;
  return o;
}

RateStudyOptions quick_rate_study() {
  RateStudyOptions o;
  o.algorithms = {RateAlgorithm::Mdnpg, RateAlgorithm::Mdpgt, RateAlgorithm::DecentralizedPg};
  o.agents = {1, 2, 4};
  o.iterations = {8, 32, 128};
  o.topologies = {"ring", "complete"};
  o.seeds = 3;
  return o;
}

namespace detail {

graph::SparseMatrix cell_mixing_matrix(const RateStudyOptions& o, const std::string& topology, int n) {
  if (o.user) return o.user->W;
  graph::TopologySpec spec;
  spec.name = n == 1 ? "complete" : (n == 2 && topology == "ring") ? "complete" : topology;
  spec.num_agents = n;
  spec.seed = o.root_seed;
  const auto topo = graph::make_topology(spec);
  const auto scheme = graph::parse_weight_scheme(topo.fixed_scheme ? *topo.fixed_scheme : o.weights, "--weights");
  return graph::mixing_matrix(topo.graph, scheme);
}

core::AgentModels cell_models(const RateStudyOptions& o, int n) {
  if (o.user) return o.user->models;
  core::AgentModels models;
  for (int i = 0; i < n; ++i)
    models.mdps.push_back(
        tabular::garnet({.num_states = o.num_states,
                         .num_actions = o.num_actions,
                         .branching = o.branching,
                         .gamma = o.gamma,
                         .horizon = o.horizon,
                         .seed = derive_seed(o.root_seed, o.same_model ? 0 : static_cast<std::uint64_t>(i))}));
  models.parametrization = tabular::SoftmaxParametrization::tabular(o.num_states, o.num_actions);
  return models;
}

}  // namespace detail

namespace {
std::string join_ints(const std::vector<int>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? "," : "") + std::to_string(v[k]);
  return s;
}

std::string safe_text(const std::string& s) {
  std::string o;
  for (unsigned char ch : s) o += (ch >= 0x20 && ch < 0x7f) ? static_cast<char>(ch) : '?';
  return o;
}

void positive_finite(double x, const char* option) {
  if (!(std::isfinite(x) && x > 0)) throw InvalidInput("options", option, "", format_value(x), "finite and > 0");
}

/// --topologies: known names, and every (topology, n) of the grid can be built.
void validate_topologies(const RateStudyOptions& o) {
  if (o.user) {  // one instance: its n and its W
    const int n = static_cast<int>(o.user->models.mdps.size());
    if (o.agents != std::vector<int>{n})
      throw InvalidInput("options", "--agents", "", join_ints(o.agents),
                         std::to_string(n) + ", the number of models given (or none)");
    if (o.topologies != std::vector<std::string>{"user"})
      throw InvalidInput("options", "--topologies", "", "given", "none with the user's --matrix/--edges");
    return;
  }
  if (o.topologies.empty()) throw InvalidInput("options", "--topologies", "", "", "at least one topology");
  for (const auto& t : o.topologies) {
    const auto& names = graph::topology_names();
    if (std::find(names.begin(), names.end(), t) == names.end() || t == "single")
      throw InvalidInput("options", "--topologies", "", safe_text(t), "a name of mdnpg graph --help");
    for (int n : o.agents) {
      if (n == 1) continue;
      try {
        const auto W = detail::cell_mixing_matrix(o, t, n);
        (void)W;
      } catch (const InvalidInput& e) {
        throw InvalidInput("options", "--topologies", "", safe_text(t) + " with n = " + std::to_string(n),
                           std::string("a topology that can have n agents (") + e.what() + ")");
      }
    }
  }
}
}  // namespace

void validate(const RateStudyOptions& o) {
  if (o.algorithms.empty()) throw InvalidInput("options", "--algorithms", "", "", "at least one algorithm");
  if (o.schedule == RateScheduleKind::Theorem)
    for (auto a : o.algorithms)
      if (a != RateAlgorithm::Mdnpg)
        throw InvalidInput("options", "--algorithms", "", to_string(a),
                           "mdnpg only with --schedule theorem (Theorem `main result` is about MDNPG)");
  if (o.agents.empty()) throw InvalidInput("options", "--agents", "", "", "at least one n");
  if (o.iterations.empty()) throw InvalidInput("options", "--iterations", "", "", "at least one T");
  for (int n : o.agents)
    if (n < 1 || n > 64) throw InvalidInput("options", "--agents", "", std::to_string(n), "1 <= n <= 64");
  for (int T : o.iterations)
    if (T < 1 || T > 1000000) throw InvalidInput("options", "--iterations", "", std::to_string(T), "1 <= T <= 1000000");
  if (std::set<int>(o.agents.begin(), o.agents.end()).size() != o.agents.size())
    throw InvalidInput("options", "--agents", "", join_ints(o.agents), "distinct values");
  if (std::set<int>(o.iterations.begin(), o.iterations.end()).size() != o.iterations.size())
    throw InvalidInput("options", "--iterations", "", join_ints(o.iterations), "distinct values");
  if (o.seeds < 1 || o.seeds > 1000)
    throw InvalidInput("options", "--seeds", "", std::to_string(o.seeds), "1 <= seeds <= 1000");
  if (o.threads < 0)
    throw InvalidInput("options", "--threads", "", std::to_string(o.threads), "threads >= 0 (0: all cores)");
  positive_finite(o.constants.c_eta, "--c-eta");
  positive_finite(o.constants.c_beta, "--c-beta");
  positive_finite(o.constants.c_batch, "--c-b");
  if (o.num_states < 1 || o.num_states > 200)
    throw InvalidInput("options", "--states", "", std::to_string(o.num_states), "1 <= S <= 200");
  if (o.num_actions < 2 || o.num_actions > 20)
    throw InvalidInput("options", "--actions", "", std::to_string(o.num_actions), "2 <= A <= 20");
  if (o.branching < 1 || o.branching > o.num_states)
    throw InvalidInput("options", "--branching", "", std::to_string(o.branching), "1 <= branching <= S");
  if (o.horizon < 1 || o.horizon > 1000)
    throw InvalidInput("options", "--horizon", "", std::to_string(o.horizon), "1 <= H <= 1000");
  if (!(o.gamma > 0 && o.gamma <= 1))
    throw InvalidInput("options", "--gamma", "", format_value(o.gamma), "0 < gamma <= 1");
  if (!(std::isfinite(o.damping) && o.damping > 0))
    throw InvalidInput("options", "--damping", "", format_value(o.damping), "finite and > 0");
  if (!(std::isfinite(o.entropy_weight) && o.entropy_weight >= 0))
    throw InvalidInput("options", "--entropy-weight", "", format_value(o.entropy_weight), "finite and >= 0");
  validate_topologies(o);
  graph::parse_weight_scheme(o.weights, "--weights");
}

std::string RateCell::id() const {
  return to_string(algorithm) + "_" + topology + "_n" + std::to_string(agents) + "_T" + std::to_string(iterations) +
         "_s" + std::to_string(seed_index);
}

std::vector<RateCell> enumerate_cells(const RateStudyOptions& o) {
  std::vector<RateCell> cells;
  for (auto a : o.algorithms) {
    std::vector<std::pair<std::string, int>> tn;
    for (int n : o.agents)
      if (n == 1) tn.emplace_back("single", 1);
    for (const auto& t : o.topologies)
      for (int n : o.agents)
        if (n != 1) tn.emplace_back(t, n);
    for (const auto& [t, n] : tn)
      for (int T : o.iterations)
        for (int s = 0; s < o.seeds; ++s) cells.push_back({a, t, n, T, s});
  }
  return cells;
}

namespace {
/// The exact horizon-averaged Fisher matrix of agent 0's model at theta, dense (index s*A + a),
/// and max |F_ij|.
void dense_fisher(const core::AgentModels& models, const std::vector<double>& theta,
                  std::vector<std::vector<double>>* out, double* max_abs) {
  const tabular::SoftmaxPolicy<double> policy(models.parametrization, theta);
  const auto F = tabular::fisher_information_horizon_averaged(models.mdps[0], policy).to_dense();
  const auto d = theta.size();
  out->assign(d, std::vector<double>(d));
  *max_abs = 0;
  for (std::size_t a = 0; a < d; ++a)
    for (std::size_t b = 0; b < d; ++b) {
      (*out)[a][b] = F[a * d + b];
      *max_abs = std::max(*max_abs, std::abs(F[a * d + b]));
    }
}

CellResult run_cell_impl(const RateStudyOptions& o, const RateCell& cell, FisherSnapshot* fisher) {
  const int n = cell.agents, T = cell.iterations;
  CellResult r;
  r.cell = cell;
  r.run_seed = derive_seed(derive_seed(o.root_seed, kRunStream), static_cast<std::uint64_t>(cell.seed_index));
  const core::AgentModels models = detail::cell_models(o, n);
  const auto W = detail::cell_mixing_matrix(o, cell.topology, n);
  r.schedule = o.schedule == RateScheduleKind::Theorem ? detail::theorem_schedule_for(o, cell, models, W, &r.theorem)
                                                       : corollary_schedule(o.constants, n, T);
  r.rho = graph::rho_dense(Eigen::MatrixXd(W));
  const core::InProcessCommunicator comm(W);
  const std::vector<double> theta0 = core::initial_parameters(models);
  const core::MdnpgResult res =
      detail::run_rate_algorithm(o, cell.algorithm, models, comm, theta0, r.schedule, T, r.run_seed);
  if (res.status.diverged) {
    r.diverged = res.status.text();  // no measured quantity over t = 0..T: the fits using the cell say so
    r.measured = r.final_grad_norm2 = r.final_value = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  // The paper's measured quantity: the mean over t = 0..T of (1/n) sum_i ||grad V(theta_i^t)||^2.
  double sum = 0;
  for (const auto& rec : res.records) sum += rec.grad_norm2_avg;
  r.measured = sum / static_cast<double>(res.records.size());
  r.final_grad_norm2 = res.records.back().grad_norm2_avg;
  r.final_value = res.records.back().value_at_mean;
  if (fisher != nullptr) {
    fisher->cell = cell;
    dense_fisher(models, theta0, &fisher->matrix, &fisher->max_abs);
    const Eigen::VectorXd th = res.theta_final.col(0);
    dense_fisher(models, std::vector<double>(th.data(), th.data() + th.size()), &fisher->matrix_final,
                 &fisher->max_abs_final);
  }
  return r;
}
}  // namespace

CellResult run_cell(const RateStudyOptions& o, const RateCell& cell) { return run_cell_impl(o, cell, nullptr); }

FisherSnapshot fisher_at_end(const RateStudyOptions& o, const RateCell& cell) {
  FisherSnapshot f;
  run_cell_impl(o, cell, &f);
  return f;
}

}  // namespace mdnpg::verify

// The agents' models of a run (each agent i samples its own MDP, all share one parametrisation)
// and the quantities every method and check computes on agent-stacked parameters: theta^0, the
// consensus error, the global objective V = (1/n) sum_i V_i of eq. `eq: marl1`.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "mdnpg/tabular/factored.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::core {

/// What the agents see: agent i samples mdps[i]; all share one parametrisation. Or, for a
/// factored collaborative model (tabular/factored.hpp), `factored` is set, `mdps` is empty and
/// agent i samples the factored model with its reward r_i under the local-observation product
/// parametrisation (`parametrization` = factored->parametrization()); the methods of the MDNPG
/// loop run on it, the others refuse it (validate_run_inputs).
struct AgentModels {
  std::vector<tabular::TabularMdp> mdps;
  std::shared_ptr<const tabular::SoftmaxParametrization> parametrization;
  std::shared_ptr<const tabular::FactoredModel> factored = nullptr;
  int num_agents() const { return factored ? factored->num_agents() : static_cast<int>(mdps.size()); }
  double gamma() const { return factored ? factored->gamma() : mdps.at(0).gamma(); }
  int horizon() const { return factored ? factored->horizon() : mdps.at(0).horizon(); }
  /// The models of a factored collaborative model.
  static AgentModels of(std::shared_ptr<const tabular::FactoredModel> f) {
    AgentModels m;
    m.parametrization = f->parametrization();
    m.factored = std::move(f);
    return m;
  }
};

/// theta^0 of every run of the toolkit: the zero vector of the shared parametrisation (length
/// d), the uniform policy for tabular and product softmax.
std::vector<double> initial_parameters(const AgentModels& models);

/// ||X - 1 (x) Xbar||^2 = sum_i ||x_i - xbar||^2 for agent-stacked X (d x n, one agent per
/// column): the consensus error of theta (Lemma `errorX`) and of the tracker y (Lemma
/// `lemma tracking`). Computed as (X.colwise() - X.rowwise().mean()).squaredNorm().
double consensus_error(const Eigen::MatrixXd& X);

/// The global objective of eq. `eq: marl1` at one parameter x (length d): V(x) = (1/n) sum_i V_i(x)
/// and its exact gradient grad V(x) = (1/n) sum_i grad V_i(x), V_i the value of agent i's model
/// (tabular::analyze, NOTATION.md B3 and B4).
struct GlobalObjective {
  double value = 0;          ///< V(x)
  Eigen::VectorXd gradient;  ///< grad V(x), length d
};

/// V(x) and grad V(x) (for a factored model by tabular::team_objective). The sums run over the agents in index order,
/// each term divided by n before it is added (V += V_i / n, g_k += (grad V_i)_k / n): every caller (the records of the
/// MDNPG loop and of the baselines, mdnpg run's theta_out) gets the same bits.
GlobalObjective global_objective(const AgentModels& models, const std::vector<double>& x);
GlobalObjective global_objective(const AgentModels& models, const Eigen::VectorXd& x);

}  // namespace mdnpg::core

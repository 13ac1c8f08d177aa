// Factored collaborative models (collaborative RL, paper §1.1 setting S3, with local
// observations): n agents that move independently, agent j on its own local chain
// (S_j states, A actions, P_j), under the local-observation product policy
//   pi_theta(a|s) = prod_j pi_j(a_j|s_j)   (eq. `eq: pi1` with agent j's logits read at s_j),
// and rewards that are sums of a per-agent term and pairwise terms on arrival:
//   r_i(s, a, s') = u_i(s_i, a_i, s_i') + sum_{pairs {i,j}} c_ij^(i)(s_i', s_j').
// Because the agents' chains are independent under such a policy, every quantity of the
// exact layer splits over single agents and pairs (NOTATION.md B15):
//   V_i = V_H[u_i](chain i) + sum_{j} V_H[c_ij^(i)](pair chain (i, j)),
//   grad V_i = the same sum of gradients (a pair term moves blocks i and j only),
//   F = blockdiag_j F_j, F_j the Fisher matrix of agent j's chain (the cross-agent terms
//       E[psi_j psi_k^T] = 0 for j != k at one step, since E[psi_k | s_k] = 0 and the chains are
//       independent),
// so V, grad V and the Fisher blocks of n agents cost n single-agent and n(n-1)/2 pair analyses
// (pair chains of S_i S_j states and A^2 actions) instead of one analysis of prod_j S_j states.
// The joint-space model (`joint_model`) is kept for cross-checks on small n.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/multi_agent.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::tabular {

/// A pairwise reward term on arrival between agents i < j: `reward_i[s_i' * S_j + s_j']` is added
/// to r_i and `reward_j[...]` (same layout) to r_j.
struct PairTerm {
  int i = 0, j = 1;
  std::vector<double> reward_i, reward_j;
};

class FactoredModel {
 public:
  /// `local[j]`: agent j's chain, its entry rewards the per-agent term u_j (shared gamma, H and
  /// action count A; checked). Pair terms: 0 <= i < j < n, at most one term per pair, tables of
  /// S_i S_j finite numbers. Throws InvalidInput naming the field, index and constraint.
  FactoredModel(std::vector<TabularMdp> local, std::vector<PairTerm> pairs, std::string name = "factored");

  int num_agents() const { return static_cast<int>(local_.size()); }
  int num_actions() const { return local_[0].num_actions(); }
  double gamma() const { return local_[0].gamma(); }
  int horizon() const { return local_[0].horizon(); }
  const std::string& name() const { return name_; }
  /// Agent j's chain with reward u_j.
  const TabularMdp& local(int j) const { return local_[static_cast<std::size_t>(j)]; }
  const std::vector<PairTerm>& pairs() const { return pairs_; }
  /// Pair chain k (of pairs()[k]): states s_i * S_j + s_j, actions a_i * A + a_j, reward the term
  /// of agent i (`pair_mdp(k, false)`) or of agent j (`pair_mdp(k, true)`).
  const TabularMdp& pair_mdp(int k, bool for_j) const;
  /// True when pair term k adds the same table to both agents (one pair analysis serves both).
  bool pair_symmetric(int k) const { return pair_symmetric_[static_cast<std::size_t>(k)]; }
  /// The product softmax (action sizes A, A) of pair chain k's states.
  const std::shared_ptr<const SoftmaxParametrization>& pair_parametrization(int k) const {
    return pair_params_[static_cast<std::size_t>(k)];
  }
  /// For pair chain k: the local parameter each of its product parameters replicates
  /// (pair_parameters is theta at these indices; a pair-chain gradient folds back by summing).
  const std::vector<int>& pair_replication(int k) const { return pair_maps_[static_cast<std::size_t>(k)]; }
  /// The indices k of the pair terms agent i is in (ascending).
  const std::vector<int>& pairs_of(int i) const { return pairs_of_[static_cast<std::size_t>(i)]; }
  /// The tabular softmax of agent j's chain (S_j x A).
  const std::shared_ptr<const SoftmaxParametrization>& local_parametrization(int j) const {
    return local_params_[static_cast<std::size_t>(j)];
  }
  /// offset_j = sum_{k<j} S_k: agent j's local state s_j is state offset_j + s_j of the
  /// parametrisation.
  int state_offset(int j) const { return offsets_[static_cast<std::size_t>(j)]; }
  int num_local_states_total() const { return offsets_.back(); }
  /// The local-observation product parametrisation (SoftmaxParametrization::local_product).
  const std::shared_ptr<const SoftmaxParametrization>& parametrization() const { return param_; }
  /// r_i of a joint arrival at local states `next` (one per agent) from per-agent transition
  /// entry rewards `own` (u_j of the entries the agents took): u_i + sum of agent i's pair terms.
  double reward(int i, const int* next, double own_i) const;

 private:
  std::vector<TabularMdp> local_;
  std::vector<PairTerm> pairs_;
  std::vector<TabularMdp> pair_mdp_i_, pair_mdp_j_;
  std::vector<std::shared_ptr<const SoftmaxParametrization>> pair_params_, local_params_;
  std::vector<std::vector<int>> pair_maps_;
  std::vector<bool> pair_symmetric_;
  std::vector<std::vector<int>> pairs_of_;  ///< per agent, the indices k of the pair terms it is in
  std::vector<int> offsets_;
  std::shared_ptr<const SoftmaxParametrization> param_;
  std::string name_;
};

/// Agent j's local policy pi_j: the tabular softmax of its chain on theta's block j.
template <class T>
SoftmaxPolicy<T> local_policy(const FactoredModel& model, const SoftmaxPolicy<T>& policy, int j);

/// The exact analysis of agent i's objective V_i (value, gradient on all d parameters) under the
/// local-observation product policy, from the factored decomposition (file comment). The Fisher
/// matrix (if requested) is the block diagonal of the agents' chains, and `average_occupancy` is
/// c_{offset_j + s_j} = (1/H) sum_{h<H} P(s_j^h = s_j), both over the parametrisation's states:
/// the same fields as `analyze` of a TabularMdp on the tabular softmax of those states.
/// `state_distributions` stays empty (the joint distributions are what the factoring avoids).
template <class T>
ExactAnalysis<T> analyze_agent(const FactoredModel& model, int i, const SoftmaxPolicy<T>& policy,
                               const AnalysisRequest& request = {});

/// V_i(theta) for every agent i and V = (1/n) sum_i V_i with its gradient: each pair chain and
/// each single chain analysed once. The sums run in agent order, each V_i divided by n before it
/// is added (as core::global_objective for models of independent agents).
template <class T>
struct FactoredObjective {
  std::vector<T> agent_values;  ///< V_i, i < n
  T value{};                    ///< V = (1/n) sum_i V_i
  std::vector<T> gradient;      ///< grad V, length d
};
template <class T>
FactoredObjective<T> team_objective(const FactoredModel& model, const SoftmaxPolicy<T>& policy);

/// The product-softmax theta of pair chain k (pair_parametrization(k)) that gives
/// pi_i(a_i|s_i) pi_j(a_j|s_j) at every pair state: block i [(s_i S_j + s_j) A + a_i] =
/// theta_i[s_i A + a_i], block j likewise (the replication the pair analyses use).
std::vector<double> pair_parameters(const FactoredModel& model, int k, const std::vector<double>& theta);

/// The same model in the joint space, for cross-checks: the CollaborativeModel on prod_j S_j
/// states (agent 0 most significant) and A^n joint actions with rewards r_i. Refused above
/// `max_state_actions` joint state-action pairs.
CollaborativeModel joint_model(const FactoredModel& model, long long max_state_actions = 20'000'000);
/// theta of the local-observation policy -> the product-softmax theta of the joint model that
/// gives the same policy (agent j's logits at joint state s are theta_j at s_j).
std::vector<double> joint_parameters(const FactoredModel& model, const std::vector<double>& theta);
/// The chain rule back: a gradient (or any covector) on the joint product parameters -> on
/// the local ones (the sum over the joint states that replicate each local parameter).
std::vector<double> fold_joint_gradient(const FactoredModel& model, const std::vector<double>& joint_gradient);

#define MDNPG_FACTORED_DECLARE(T, EXTERN)                                                            \
  EXTERN template SoftmaxPolicy<T> local_policy(const FactoredModel&, const SoftmaxPolicy<T>&, int); \
  EXTERN template ExactAnalysis<T> analyze_agent(const FactoredModel&, int, const SoftmaxPolicy<T>&, \
                                                 const AnalysisRequest&);                            \
  EXTERN template struct FactoredObjective<T>;                                                       \
  EXTERN template FactoredObjective<T> team_objective(const FactoredModel&, const SoftmaxPolicy<T>&);
MDNPG_FACTORED_DECLARE(double, extern)
MDNPG_FACTORED_DECLARE(long double, extern)

}  // namespace mdnpg::tabular

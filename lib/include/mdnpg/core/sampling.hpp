// Trajectory sampling tau ~ p(.|theta) (eq. `dist of tau`) from a TabularMdp under a softmax
// policy, with the project's RNG (bit-identical everywhere). The only randomness of the
// algorithms enters here.
#pragma once

#include <vector>

#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/factored.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::core {

/// tau = (s^0, a^0, r^0, ..., s^{H-1}, a^{H-1}, r^{H-1}, s^H) with r^h = r(s^h, a^h, s^{h+1}).
/// A trajectory of a factored model (m = decisions_per_step agents) stores each step's m local
/// decisions one after the other: states[h*m + j] = offset_j + s_j^h (the parametrisation's state
/// of agent j's local state), actions[h*m + j] = a_j^h, and one reward r_i^h per step. Every
/// estimator below reads decision e = h*m + j as it reads step h of an ordinary trajectory
/// (pi(a|s) = prod_j pi_j(a_j|s_j): log pi and the score are sums over the decisions of a step).
struct Trajectory {
  std::vector<int> states;      ///< (H + 1) m
  std::vector<int> actions;     ///< H m
  std::vector<double> rewards;  ///< H
  int decisions_per_step = 1;   ///< m: 1, or the agents of a factored model
  /// R(tau) = sum_h gamma^h r^h.
  double discounted_return(double gamma) const;
};

/// Index drawn from a categorical distribution by inverse CDF with one uniform (probabilities
/// need not be normalised: the uniform is scaled by their sum).
int sample_categorical(const double* p, int n, Rng& rng);

/// One trajectory of the model's horizon under pi (given as its table of probabilities).
Trajectory sample_trajectory(const tabular::TabularMdp& mdp, const tabular::PolicyTable<double>& pi, Rng& rng);
/// One trajectory of a factored model with agent i's reward r_i under the local-observation
/// product policy (its table over the parametrisation's states): s_j^0 ~ rho0_j for j = 0..n-1,
/// then at every step, for j = 0..n-1, a_j ~ pi_j(.|s_j) and s_j' ~ P_j(.|s_j, a_j); r_i from
/// FactoredModel::reward.
Trajectory sample_trajectory(const tabular::FactoredModel& model, int agent, const tabular::PolicyTable<double>& pi,
                             Rng& rng);

}  // namespace mdnpg::core

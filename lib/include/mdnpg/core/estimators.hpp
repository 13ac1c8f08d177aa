// The stochastic estimators the paper analyses (§2.1.2): REINFORCE with a constant baseline
// (eq. `eq: grad2`), the importance weight (eq. `eq important sampling`, in log space), and
// the momentum estimator (eq. `eq: momentum`, as written for PG after eq. `eq important sampling`).
// Their exact counterparts are tabular::reinforce_moments and tabular::importance_weight_moment.
#pragma once

#include <vector>

#include "mdnpg/core/sampling.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::core {

/// log pi(.|s^h), pi(.|s^h) = exp(log pi(.|s^h)) (row h of H x A tables) and the score
/// psi(s^h, a^h) on the support I(s^h) at every step h of tau under one policy, computed once per
/// (tau, policy) and shared by the score sum, the importance weight and the sampled Fisher: each
/// estimator below is the same function of these numbers whether it evaluates them itself or is
/// given them, so sharing them changes no bit (one softmax and one score per step and policy
/// instead of one per step, policy and estimator).
struct PolicyOnTrajectory {
  int num_actions = 0;
  std::vector<double> log_pi, pi;
  std::vector<double> scores;            ///< psi(s^h, a^h) on I(s^h), step after step
  std::vector<std::size_t> score_begin;  ///< step h's score is scores[score_begin[h] .. score_begin[h+1])
};
PolicyOnTrajectory evaluate_on(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy);
/// The same with log pi and pi read from the policy's table (tabular::policy_table computes them
/// state by state exactly as above): no exp at all, e.g. from the table tau was drawn with.
PolicyOnTrajectory evaluate_on(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                               const tabular::PolicyTable<double>& table);

/// g(tau | theta) = [sum_{h<H} grad log pi_theta(a^h|s^h)] (sum_h gamma^h r^h - b)   (eq. `eq: grad2`).
/// Sampled counterpart of tabular::policy_gradient; length d.
std::vector<double> reinforce_gradient(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                       double gamma, double baseline);
/// The same with `on` = evaluate_on(tau, policy) given.
std::vector<double> reinforce_gradient(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                       const PolicyOnTrajectory& on, double gamma, double baseline);

/// log omega(tau | theta_old, theta_new) = sum_h [log pi_old(a^h|s^h) - log pi_new(a^h|s^h)],
/// i.e. omega = p(tau|theta_old) / p(tau|theta_new), the paper's omega(tau | theta^{t-1}, theta^t)
/// for tau sampled under theta_new = theta^t.
double log_importance_weight(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& theta_old,
                             const tabular::SoftmaxPolicy<double>& theta_new);
/// The same from evaluate_on(tau, theta_old) and evaluate_on(tau, theta_new).
double log_importance_weight(const Trajectory& tau, const PolicyOnTrajectory& old_on, const PolicyOnTrajectory& new_on);

/// Optional clipping of omega as the paper's released code does (default off, and recorded):
/// omega -> min(omega, clip) when clip > 0.
struct ImportanceWeightOptions {
  double clip = 0.0;  ///< 0 = no clipping (Algorithm 1 as analysed)
};

/// The momentum estimator of agent i (after eq. `eq important sampling`):
///   v^t = beta g(tau^t|theta^t) + (1 - beta)(v^{t-1} + g(tau^t|theta^t) - omega g(tau^t|theta^{t-1})),
/// with tau^t ~ p(.|theta^t) and omega = omega(tau^t | theta^{t-1}, theta^t).
/// Returns v^t; `omega_out`, if given, receives the omega used (after clipping).
std::vector<double> momentum_estimate(const Trajectory& tau, const std::vector<double>& v_prev,
                                      const tabular::SoftmaxPolicy<double>& theta_prev,
                                      const tabular::SoftmaxPolicy<double>& theta, double gamma, double baseline,
                                      double beta, const ImportanceWeightOptions& iw = {}, double* omega_out = nullptr);
/// The same with prev_on = evaluate_on(tau, theta_prev) and on = evaluate_on(tau, theta) given.
std::vector<double> momentum_estimate(const Trajectory& tau, const std::vector<double>& v_prev,
                                      const tabular::SoftmaxPolicy<double>& theta_prev,
                                      const PolicyOnTrajectory& prev_on, const tabular::SoftmaxPolicy<double>& theta,
                                      const PolicyOnTrajectory& on, double gamma, double baseline, double beta,
                                      const ImportanceWeightOptions& iw = {}, double* omega_out = nullptr);

/// The one-trajectory sampled Fisher matrix of the paper's experiments,
///   F_hat(tau) = (1/H) sum_{h<H} psi(s^h,a^h) psi(s^h,a^h)^T,
/// an unbiased estimate of `def fim` (tested by enumeration). One block per visited state. For a
/// trajectory of a factored model psi(s^h, a^h) is the concatenation of the step's m local scores
/// (the cross-agent products included, as the paper's estimator has them): one block per visited
/// tuple (s_1^h, ..., s_m^h) on the union of the agents' supports; the blocks overlap
/// (BlockFisher::disjoint false).
tabular::BlockFisher<double> sampled_fisher(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy);
/// The same with on = evaluate_on(tau, policy) given.
tabular::BlockFisher<double> sampled_fisher(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                            const PolicyOnTrajectory& on);

}  // namespace mdnpg::core

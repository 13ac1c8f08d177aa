#include "mdnpg/core/estimators.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace mdnpg::core {
namespace {
std::size_t uz(int x) { return static_cast<std::size_t>(x); }

/// S(tau) = sum_h psi(s^h, a^h), accumulated on the local supports, from the scores of `on`.
std::vector<double> score_sum(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                              const PolicyOnTrajectory& on) {
  const auto& par = policy.parametrization();
  std::vector<double> S(uz(policy.num_params()), 0.0);
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    const auto I = par.support(tau.states[h]);
    const double* loc = on.scores.data() + on.score_begin[h];
    for (std::size_t i = 0; i < I.size(); ++i) S[uz(I[i])] += loc[i];
  }
  return S;
}

/// sampled_fisher of a factored trajectory: psi_h = the step's m local scores, one after the
/// other on the union of their supports (distinct agents' supports are disjoint).
tabular::BlockFisher<double> sampled_fisher_factored(const Trajectory& tau, const tabular::SoftmaxParametrization& par,
                                                     const PolicyOnTrajectory& on) {
  tabular::BlockFisher<double> F;
  F.dim = par.num_params();
  F.disjoint = false;
  const std::size_t m = uz(tau.decisions_per_step), H = tau.actions.size() / m;
  std::map<std::vector<int>, std::size_t> block_of;  // the tuple of local states -> block
  const double w = 1.0 / static_cast<double>(H);
  std::vector<double> psi;
  for (std::size_t h = 0; h < H; ++h) {
    const std::vector<int> key(tau.states.begin() + static_cast<std::ptrdiff_t>(h * m),
                               tau.states.begin() + static_cast<std::ptrdiff_t>((h + 1) * m));
    auto it = block_of.find(key);
    if (it == block_of.end()) {
      std::vector<int> index;
      for (int s : key) {
        const auto I = par.support(s);
        index.insert(index.end(), I.begin(), I.end());
      }
      const std::size_t k = index.size();
      F.blocks.push_back({key[0], std::move(index), std::vector<double>(k * k, 0.0)});
      it = block_of.emplace(key, F.blocks.size() - 1).first;
    }
    psi.assign(on.scores.begin() + static_cast<std::ptrdiff_t>(on.score_begin[h * m]),
               on.scores.begin() + static_cast<std::ptrdiff_t>(on.score_begin[(h + 1) * m]));
    auto& M = F.blocks[it->second].matrix;
    const std::size_t k = psi.size();
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < k; ++j) M[i * k + j] += w * psi[i] * psi[j];
  }
  return F;
}

/// The scores psi(s^h, a^h) of `on` from its pi.
void fill_scores(PolicyOnTrajectory& on, const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy) {
  const auto& par = policy.parametrization();
  on.score_begin.assign(tau.actions.size() + 1, 0);
  for (std::size_t h = 0; h < tau.actions.size(); ++h)
    on.score_begin[h + 1] = on.score_begin[h] + par.support(tau.states[h]).size();
  on.scores.resize(on.score_begin.back());
  for (std::size_t h = 0; h < tau.actions.size(); ++h)
    policy.local_score(tau.states[h], tau.actions[h], on.pi.data() + h * uz(on.num_actions),
                       on.scores.data() + on.score_begin[h]);
}
}  // namespace

PolicyOnTrajectory evaluate_on(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy) {
  PolicyOnTrajectory on;
  on.num_actions = policy.num_actions();
  const std::size_t A = uz(on.num_actions);
  on.log_pi.resize(tau.actions.size() * A);
  on.pi.resize(on.log_pi.size());
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    // pi = exp(log pi) elementwise: what SoftmaxPolicy::probabilities computes.
    policy.log_probabilities(tau.states[h], on.log_pi.data() + h * A);
    for (std::size_t a = 0; a < A; ++a) on.pi[h * A + a] = std::exp(on.log_pi[h * A + a]);
  }
  fill_scores(on, tau, policy);
  return on;
}

PolicyOnTrajectory evaluate_on(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                               const tabular::PolicyTable<double>& table) {
  PolicyOnTrajectory on;
  on.num_actions = table.num_actions;
  const std::size_t A = uz(on.num_actions);
  on.log_pi.resize(tau.actions.size() * A);
  on.pi.resize(on.log_pi.size());
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    std::copy_n(table.log_pi_row(tau.states[h]), A, on.log_pi.data() + h * A);
    std::copy_n(table.pi_row(tau.states[h]), A, on.pi.data() + h * A);
  }
  fill_scores(on, tau, policy);
  return on;
}

std::vector<double> reinforce_gradient(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                       double gamma, double baseline) {
  return reinforce_gradient(tau, policy, evaluate_on(tau, policy), gamma, baseline);
}

std::vector<double> reinforce_gradient(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                       const PolicyOnTrajectory& on, double gamma, double baseline) {
  auto g = score_sum(tau, policy, on);
  const double w = tau.discounted_return(gamma) - baseline;
  for (auto& x : g) x *= w;
  return g;
}

double log_importance_weight(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& theta_old,
                             const tabular::SoftmaxPolicy<double>& theta_new) {
  return log_importance_weight(tau, evaluate_on(tau, theta_old), evaluate_on(tau, theta_new));
}

double log_importance_weight(const Trajectory& tau, const PolicyOnTrajectory& old_on,
                             const PolicyOnTrajectory& new_on) {
  const std::size_t A = uz(new_on.num_actions);
  double l = 0;
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    const std::size_t k = h * A + uz(tau.actions[h]);
    l += old_on.log_pi[k] - new_on.log_pi[k];
  }
  return l;
}

std::vector<double> momentum_estimate(const Trajectory& tau, const std::vector<double>& v_prev,
                                      const tabular::SoftmaxPolicy<double>& theta_prev,
                                      const tabular::SoftmaxPolicy<double>& theta, double gamma, double baseline,
                                      double beta, const ImportanceWeightOptions& iw, double* omega_out) {
  return momentum_estimate(tau, v_prev, theta_prev, evaluate_on(tau, theta_prev), theta, evaluate_on(tau, theta), gamma,
                           baseline, beta, iw, omega_out);
}

std::vector<double> momentum_estimate(const Trajectory& tau, const std::vector<double>& v_prev,
                                      const tabular::SoftmaxPolicy<double>& theta_prev,
                                      const PolicyOnTrajectory& prev_on, const tabular::SoftmaxPolicy<double>& theta,
                                      const PolicyOnTrajectory& on, double gamma, double baseline, double beta,
                                      const ImportanceWeightOptions& iw, double* omega_out) {
  const auto g_new = reinforce_gradient(tau, theta, on, gamma, baseline);
  const auto g_old = reinforce_gradient(tau, theta_prev, prev_on, gamma, baseline);
  double omega = std::exp(log_importance_weight(tau, prev_on, on));
  if (iw.clip > 0) omega = std::min(omega, iw.clip);
  if (omega_out) *omega_out = omega;
  std::vector<double> v(g_new.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = beta * g_new[k] + (1.0 - beta) * (v_prev[k] + g_new[k] - omega * g_old[k]);
  return v;
}

tabular::BlockFisher<double> sampled_fisher(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy) {
  return sampled_fisher(tau, policy, evaluate_on(tau, policy));
}

tabular::BlockFisher<double> sampled_fisher(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                            const PolicyOnTrajectory& on) {
  const auto& par = policy.parametrization();
  if (tau.decisions_per_step > 1) return sampled_fisher_factored(tau, par, on);
  tabular::BlockFisher<double> F;
  F.dim = policy.num_params();
  F.disjoint = par.disjoint_supports();
  std::vector<int> block_of(uz(policy.num_states()), -1);
  const double w = 1.0 / static_cast<double>(tau.actions.size());
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    const int s = tau.states[h];
    const auto I = par.support(s);
    if (block_of[uz(s)] < 0) {
      block_of[uz(s)] = static_cast<int>(F.blocks.size());
      F.blocks.push_back({s, std::vector<int>(I.begin(), I.end()), std::vector<double>(I.size() * I.size(), 0.0)});
    }
    auto& M = F.blocks[uz(block_of[uz(s)])].matrix;
    const double* loc = on.scores.data() + on.score_begin[h];
    for (std::size_t i = 0; i < I.size(); ++i)
      for (std::size_t j = 0; j < I.size(); ++j) M[i * I.size() + j] += w * loc[i] * loc[j];
  }
  return F;
}

}  // namespace mdnpg::core

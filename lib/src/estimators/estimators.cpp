#include "mdnpg/core/estimators.hpp"

#include <cmath>

namespace mdnpg::core {
namespace {
std::size_t uz(int x) { return static_cast<std::size_t>(x); }

/// S(tau) = sum_h psi(s^h, a^h), accumulated on the local supports.
std::vector<double> score_sum(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy) {
  const auto& par = policy.parametrization();
  std::vector<double> S(uz(policy.num_params()), 0.0), pi(uz(policy.num_actions())), loc;
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    const int s = tau.states[h];
    policy.probabilities(s, pi.data());
    const auto I = par.support(s);
    loc.resize(I.size());
    policy.local_score(s, tau.actions[h], pi.data(), loc.data());
    for (std::size_t i = 0; i < I.size(); ++i) S[uz(I[i])] += loc[i];
  }
  return S;
}
}  // namespace

std::vector<double> reinforce_gradient(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                       double gamma, double baseline) {
  auto g = score_sum(tau, policy);
  const double w = tau.discounted_return(gamma) - baseline;
  for (auto& x : g) x *= w;
  return g;
}

double log_importance_weight(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& theta_old,
                             const tabular::SoftmaxPolicy<double>& theta_new) {
  std::vector<double> lo(uz(theta_old.num_actions())), ln(lo.size());
  double l = 0;
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    theta_old.log_probabilities(tau.states[h], lo.data());
    theta_new.log_probabilities(tau.states[h], ln.data());
    l += lo[uz(tau.actions[h])] - ln[uz(tau.actions[h])];
  }
  return l;
}

std::vector<double> momentum_estimate(const Trajectory& tau, const std::vector<double>& v_prev,
                                      const tabular::SoftmaxPolicy<double>& theta_prev,
                                      const tabular::SoftmaxPolicy<double>& theta, double gamma, double baseline,
                                      double beta, const ImportanceWeightOptions& iw, double* omega_out) {
  const auto g_new = reinforce_gradient(tau, theta, gamma, baseline);
  const auto g_old = reinforce_gradient(tau, theta_prev, gamma, baseline);
  double omega = std::exp(log_importance_weight(tau, theta_prev, theta));
  if (iw.clip > 0) omega = std::min(omega, iw.clip);
  if (omega_out) *omega_out = omega;
  std::vector<double> v(g_new.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = beta * g_new[k] + (1.0 - beta) * (v_prev[k] + g_new[k] - omega * g_old[k]);
  return v;
}

tabular::BlockFisher<double> sampled_fisher(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy) {
  const auto& par = policy.parametrization();
  tabular::BlockFisher<double> F;
  F.dim = policy.num_params();
  F.disjoint = par.disjoint_supports();
  std::vector<int> block_of(uz(policy.num_states()), -1);
  std::vector<double> pi(uz(policy.num_actions())), loc;
  const double w = 1.0 / static_cast<double>(tau.actions.size());
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    const int s = tau.states[h];
    const auto I = par.support(s);
    if (block_of[uz(s)] < 0) {
      block_of[uz(s)] = static_cast<int>(F.blocks.size());
      F.blocks.push_back({s, std::vector<int>(I.begin(), I.end()), std::vector<double>(I.size() * I.size(), 0.0)});
    }
    auto& M = F.blocks[uz(block_of[uz(s)])].matrix;
    policy.probabilities(s, pi.data());
    loc.resize(I.size());
    policy.local_score(s, tau.actions[h], pi.data(), loc.data());
    for (std::size_t i = 0; i < I.size(); ++i)
      for (std::size_t j = 0; j < I.size(); ++j) M[i * I.size() + j] += w * loc[i] * loc[j];
  }
  return F;
}

}  // namespace mdnpg::core

// Lemma 1 (label `lemma 1`, Proposition 5.2 of Xu et al.), part (ii): "Let g_i(tau; theta) be the
// gradient estimator defined in (eq: grad2). Then for all theta, theta~ in R^d,
//   ||g_i(tau; theta) - g_i(tau; theta~)|| <= L_g ||theta - theta~||  and  ||g_i(tau; theta)|| <= C_g
// for all i in [n], where L_g = HM(1 + |b|)/(1 - gamma) and C_g = H G^{1/2} (1 + |b|)/(1 - gamma)."
// (With rewards in [-R, R]: R + |b| in place of 1 + |b|.)
//
// Computed: per trajectory, over EVERY trajectory of positive environment
// probability of a tiny model (for_each_trajectory; a softmax policy gives every action positive
// probability, so the set is the same for theta and theta~), g(tau; theta) by the sampled
// estimator of lib/ (core::reinforce_gradient, the code the algorithm runs), for the pairs
// (theta_i^t, theta_i^{t+1}) (agent i's model), (theta_0^t, theta_{n-1}^t) and consecutive probe
// thetas (every model). Tolerances: g is a sum of H scores times a return, m roundings (derived
// beside each call, rounding_tolerance(m, ...)).
// What it can show: whether L_g and C_g bound the estimator on every trajectory, and the margin.
// What it cannot show: models too large to enumerate (NotApplicable, with the trajectory count).
#include <cmath>

#include "assumption_common.hpp"
#include "mdnpg/core/estimators.hpp"
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/tabular/enumeration.hpp"

namespace mdnpg::proofs_checks {

using namespace assume_detail;

TrajectoryBounds trajectory_bounds(const tabular::TabularMdp& mdp, const tabular::SoftmaxParametrization& par,
                                   const std::vector<double>& theta, const std::vector<double>& theta_tilde,
                                   double baseline, long long max_trajectories) {
  const std::shared_ptr<const tabular::SoftmaxParametrization> p(&par, [](const tabular::SoftmaxParametrization*) {});
  const tabular::SoftmaxPolicy<double> a(p, theta), b(p, theta_tilde);
  TrajectoryBounds out;
  core::Trajectory tau;
  tabular::for_each_trajectory(
      mdp, a,
      [&](const tabular::TrajectoryVisit& v) {
        tau.states.assign(v.states.begin(), v.states.end());
        tau.actions.assign(v.actions.begin(), v.actions.end());
        tau.rewards.assign(v.rewards.begin(), v.rewards.end());
        const auto ga = core::reinforce_gradient(tau, a, mdp.gamma(), baseline);
        const auto gb = core::reinforce_gradient(tau, b, mdp.gamma(), baseline);
        out.max_g_norm = std::max({out.max_g_norm, norm(ga), norm(gb)});
        out.max_g_diff = std::max(out.max_g_diff, dist(ga, gb));
        ++out.trajectories;
      },
      max_trajectories);
  return out;
}

std::vector<CheckResult> check_lemma_1_ii(const RunInstance& r, double L_g, double C_g, const ProbeOptions& p,
                                          long long max_trajectories) {
  std::vector<CheckResult> out;
  const auto& par = *r.models.parametrization;
  for (const auto& m : r.models.mdps)
    if (tabular::trajectory_count_bound(m) > max_trajectories) {
      out.push_back(
          not_applicable("lemma 1 (ii)", "per-trajectory bounds on g (enumeration)", CheckKind::PathwiseInequality,
                         r.description + ": (S A)^H S = " + std::to_string(tabular::trajectory_count_bound(m)) +
                             " trajectories > " + std::to_string(max_trajectories) + ", not enumerated"));
      return out;
    }
  auto add = [&](const tabular::TabularMdp& mdp, const std::vector<double>& x, const std::vector<double>& y,
                 const std::string& name) {
    const auto tb = trajectory_bounds(mdp, par, x, y, r.options.baseline, max_trajectories);
    const double dx = dist(x, y);
    const std::string w = r.description + "; " + name + ", model " + mdp.name() + ", " +
                          std::to_string(tb.trajectories) + " trajectories, ||theta - theta~|| = " + format_value(dx);
    // g(tau) = sum_h psi_h (G_h - b): H steps of a softmax (3A roundings), the d score entries
    // and the discounted return (2 more each), then a norm over d: m = H (3A + d + 4) + d.
    const double m = mdp.horizon() * (3.0 * mdp.num_actions() + par.num_params() + 4) + par.num_params();
    out.push_back(check_le("lemma 1 (ii)", "max_tau ||g(tau;theta) - g(tau;theta~)|| <= L_g ||theta - theta~||",
                           tb.max_g_diff, L_g * dx, rounding_tolerance(m + 1, std::max(L_g * dx, tb.max_g_diff)),
                           w + ", L_g = " + format_value(L_g)));
    out.push_back(check_le("lemma 1 (ii)", "max_tau ||g(tau;theta)|| <= C_g", tb.max_g_norm, C_g,
                           rounding_tolerance(m, C_g), w + ", C_g = " + format_value(C_g)));
  };
  const auto its = iterates(r);
  for (std::size_t t = 0; t + 1 < its.size(); ++t) {
    const auto n = its[t]->cols();
    for (Eigen::Index i = 0; i < n; ++i)
      add(r.models.mdps[static_cast<std::size_t>(i)], column(*its[t], i), column(*its[t + 1], i),
          "pair (theta_" + std::to_string(i) + "^" + std::to_string(t) + ", theta_" + std::to_string(i) + "^" +
              std::to_string(t + 1) + ")");
    if (n > 1 && (its[t]->col(0) - its[t]->col(n - 1)).norm() > 0)
      for (const auto& m : r.models.mdps)
        add(m, column(*its[t], 0), column(*its[t], n - 1),
            "pair (theta_0^" + std::to_string(t) + ", theta_" + std::to_string(n - 1) + "^" + std::to_string(t) + ")");
  }
  const auto probes = probe_thetas(par.num_params(), p);
  for (std::size_t k = 0; k + 1 < probes.size(); ++k)
    for (const auto& m : r.models.mdps)
      add(m, probes[k], probes[k + 1],
          "probe pair (#" + std::to_string(k) + ", #" + std::to_string(k + 1) + "), seed " + std::to_string(p.seed));
  return out;
}

}  // namespace mdnpg::proofs_checks

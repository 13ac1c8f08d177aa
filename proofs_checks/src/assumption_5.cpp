// Assumption 2.4 (label `assumption 5`): "The variance of omega(tau | theta~, theta), the
// importance sampling weight defined in (eq important sampling), is bounded,
//   Var(omega(tau | theta~, theta)) <= W,  for any theta, theta~ in R^d and tau ~ p_i(.|theta)."
// (W here is W_omega: the mixing matrix is also called W)
//
// Computed: Var = E_{tau ~ p(.|theta)}[omega^2] - 1 exactly by
// importance_weight_moment (ratios in log space).
//  * path: every realised pair (theta~ = theta_i^t, theta = theta_i^{t+1}), agent i's model,
//    compared with W_omega_path (PaperConstants: the max over the same pairs, the constant the
//    other checks use). Tolerance 8 H S A u (1 + Var): E[omega^2] is a sum over H steps of S A
//    terms, and subtracting 1 cancels.
//  * global: theta~ fixed (theta_1^0) and theta = theta~ + s dir, dir lowering the logit of action 0
//    in every state. E[omega^2] >= c(s)^H with c(s) = min_x pi~(0|x)^2 / pi_theta(0|x) (the
//    trajectories taking action 0 throughout; a closed form from the two policy tables, no DP),
//    which grows like e^{s H}: the verdict rests on that certified bound, evaluated at the s where
//    it passes 2 W_omega_path (found by bisection; the witness gives the s where it passes 1e100,
//    and the DP's Var beside the bound at s = 1..16). Var has no finite sup over R^d x R^d.
// What it can show: that the assumption as stated (a global W) is false for softmax policies, and
// the path-local value actually used. What it cannot show: a finite global W (there is none).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "assumption_common.hpp"
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::proofs_checks {

using namespace assume_detail;

double omega_variance(const tabular::TabularMdp& mdp, const tabular::SoftmaxParametrization& par,
                      const std::vector<double>& theta_sampling, const std::vector<double>& theta_tilde) {
  const std::shared_ptr<const tabular::SoftmaxParametrization> p(&par, [](const tabular::SoftmaxParametrization*) {});
  const tabular::SoftmaxPolicy<double> sampling(p, theta_sampling), other(p, theta_tilde);
  return tabular::importance_weight_moment(mdp, sampling, other, 2.0) - 1.0;
}

double log_omega_second_moment_lower_bound(const tabular::SoftmaxParametrization& par,
                                           const std::vector<double>& theta_sampling,
                                           const std::vector<double>& theta_tilde, int decisions) {
  const std::shared_ptr<const tabular::SoftmaxParametrization> p(&par, [](const tabular::SoftmaxParametrization*) {});
  const tabular::SoftmaxPolicy<double> sampling(p, theta_sampling), tilde(p, theta_tilde);
  std::vector<double> pt(static_cast<std::size_t>(par.num_actions())), ps(pt.size());
  double log_c = INFINITY;
  for (int x = 0; x < par.num_states(); ++x) {
    tilde.probabilities(x, pt.data());
    sampling.probabilities(x, ps.data());
    log_c = std::min(log_c, 2 * std::log(pt[0]) - std::log(ps[0]));
  }
  return decisions * log_c;
}

std::vector<CheckResult> check_assumption_5(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const auto& par = *r.models.parametrization;
  const auto its = iterates(r);
  for (std::size_t t = 0; t + 1 < its.size(); ++t)
    for (Eigen::Index i = 0; i < its[t]->cols(); ++i) {
      const auto& mdp = r.models.mdps[static_cast<std::size_t>(i)];
      const double var = omega_variance(mdp, par, column(*its[t + 1], i), column(*its[t], i));
      const double tol = omega_variance_tolerance(mdp, var);
      // W_omega_path is the maximum of this same routine over this same path: each term is below
      // its own maximum by construction (a bookkeeping check of the constant, not support).
      out.push_back(
          as_consistency(check_le("assumption 5", "path: Var(omega(tau|theta_i^t, theta_i^{t+1})) <= W_omega_path", var,
                                  c.W_omega_path, tol,
                                  r.description + "; t = " + std::to_string(t) + ", agent " + std::to_string(i) +
                                      ", W_omega_path = " + format_value(c.W_omega_path)),
                         "W_omega_path is the path maximum of the same importance_weight_moment at the same pairs"));
    }
  // Global: a sequence of pairs with unbounded variance, decided by a certified lower bound.
  const auto base = column(*its[0], 0);
  std::vector<double> dir(base.size(), 0.0);
  for (int s = 0; s < par.num_states(); ++s) {
    const auto sup = par.support(s);
    const auto phi = par.local_features(s);  // |I(s)| x A column-major: column 0 = phi(s, 0)
    for (std::size_t k = 0; k < sup.size(); ++k) dir[static_cast<std::size_t>(sup[k])] -= phi[k];
  }
  const auto& mdp0 = r.models.mdps[0];
  auto at = [&](double s) {
    auto th = base;
    for (std::size_t k = 0; k < th.size(); ++k) th[k] += s * dir[k];
    return th;
  };
  // E_{tau~p_theta}[omega^2] = sum_tau p_theta~(tau)^2 / p_theta(tau) >= the sum over the
  // trajectories taking action 0 at each of the H decisions, which is >= c^H with
  // c = min_x pi~(0|x)^2 / pi_theta(0|x) (the transitions under action 0 sum to 1). A closed form
  // from the two policies' tables, sharing nothing with the DP of importance_weight_moment.
  auto log_lower = [&](double s) {  // log of the lower bound c(s)^H of E[omega^2]
    return log_omega_second_moment_lower_bound(par, at(s), base, mdp0.horizon());
  };
  auto lower_var = [&](double s) { return std::expm1(log_lower(s)); };  // certified Var(omega) >= c^H - 1
  std::string seq;
  for (double s : {1.0, 2.0, 4.0, 8.0, 16.0})
    seq += (seq.empty() ? "" : ", ") + std::string("s=") + format_value(s) + ": Var " +
           format_value(omega_variance(mdp0, par, at(s), base)) + " >= lower bound " + format_value(lower_var(s));
  // The s at which the certified bound passes a level L: the bound is increasing in s (pi_theta(0|x)
  // falls in s in every state), so bisect after doubling.
  auto s_beyond = [&](double level) -> double {
    double lo = 0, hi = 1;
    while (!(log_lower(hi) > std::log1p(level))) {
      lo = hi;
      hi *= 2;
      if (hi > 1e6) return INFINITY;
    }
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (log_lower(mid) > std::log1p(level) ? hi : lo) = mid;
    }
    return hi;
  };
  const double W = c.W_omega_path, level = std::max(2.0 * W, 1.0);
  const double sW = s_beyond(level), s100 = s_beyond(1e100);
  const double lb = std::isfinite(sW) ? lower_var(sW) : lower_var(16.0);
  auto g = check_le(
      "assumption 5",
      "global: Var(omega(tau|theta~, theta)) <= W for all theta, theta~ (certified lower bound c(s)^H - 1 at "
      "theta = theta~ + s dir)",
      lb, W, omega_variance_tolerance(mdp0, lb),
      r.description + "; agent 0's model, theta~ = theta_0^0, dir = -phi(x, action 0) in every state x; the bound " +
          "min_x (pi~(0|x)^2/pi_theta(0|x))^H - 1 (closed form, no DP) passes W = W_omega_path = " + format_value(W) +
          " at s = " + format_value(sW) + " and 1e100 at s = " + format_value(s100) +
          (std::isfinite(s100) ? " (it passes every finite W: no global bound exists)" : " (no certified growth)") +
          "; the DP's Var and the bound: " + seq);
  g.kind = CheckKind::Arithmetic;
  out.push_back(g);
  return out;
}

}  // namespace mdnpg::proofs_checks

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
//    in every state, s = 1, 2, 4, 8, 16. Then E[omega^2] >= prod over a trajectory of
//    pi~(0|s)^2 / pi(0|s) grows like e^{s H}: Var has no finite sup over R^d x R^d, so the global
//    claim fails for any finite W; reported as Var(s = 16) <= W_omega_path failing, with the
//    sequence in the witness.
// What it can show: that the assumption as stated (a global W) is false for softmax policies, and
// the path-local value actually used. What it cannot show: a finite global W (there is none).
#include <cmath>
#include <limits>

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

std::vector<CheckResult> check_assumption_5(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const auto& par = *r.models.parametrization;
  const auto its = iterates(r);
  for (std::size_t t = 0; t + 1 < its.size(); ++t)
    for (Eigen::Index i = 0; i < its[t]->cols(); ++i) {
      const auto& mdp = r.models.mdps[static_cast<std::size_t>(i)];
      const double var = omega_variance(mdp, par, column(*its[t + 1], i), column(*its[t], i));
      const double tol = omega_variance_tolerance(mdp, var);
      out.push_back(check_le("assumption 5", "path: Var(omega(tau|theta_i^t, theta_i^{t+1})) <= W_omega_path", var,
                             c.W_omega_path, tol,
                             r.description + "; t = " + std::to_string(t) + ", agent " + std::to_string(i) +
                                 ", W_omega_path = " + format_value(c.W_omega_path)));
    }
  // Global: a sequence of pairs with unbounded variance.
  const auto base = column(*its[0], 0);
  std::vector<double> dir(base.size(), 0.0);
  for (int s = 0; s < par.num_states(); ++s) {
    const auto sup = par.support(s);
    const auto phi = par.local_features(s);  // |I(s)| x A column-major: column 0 = phi(s, 0)
    for (std::size_t k = 0; k < sup.size(); ++k) dir[static_cast<std::size_t>(sup[k])] -= phi[k];
  }
  std::string seq;
  double var = 0, prev = -1;
  bool increasing = true;
  for (double s : {1.0, 2.0, 4.0, 8.0, 16.0}) {
    auto th = base;
    for (std::size_t k = 0; k < th.size(); ++k) th[k] += s * dir[k];
    var = omega_variance(r.models.mdps[0], par, th, base);
    increasing = increasing && var > prev;
    prev = var;
    seq += (seq.empty() ? "" : ", ") + std::string("s=") + format_value(s) + ": " + format_value(var);
  }
  auto g = check_le(
      "assumption 5",
      "global: Var(omega(tau|theta~, theta)) <= W for all theta, theta~ (theta = theta~ + s dir, s = 16)", var,
      c.W_omega_path, omega_variance_tolerance(r.models.mdps[0], var),
      r.description + "; agent 0's model, theta~ = theta_0^0, dir = -phi(s, action 0) in every state; Var(s) = " + seq +
          (increasing ? " (increasing without bound: no finite W)" : " (not increasing)") +
          "; W = W_omega_path = " + format_value(c.W_omega_path));
  g.kind = CheckKind::Arithmetic;
  out.push_back(g);
  return out;
}

}  // namespace mdnpg::proofs_checks

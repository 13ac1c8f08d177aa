// `eq d` (inside the proof of Lemma `errorX`):
//   ||d^t - 1 (x) dbar^t||^2 <= (G^2 / (2 mu_F^2)) ||d^t||^2 + (2 / mu_F^2) ||y^{t+1} - 1 (x) ybar^{t+1}||^2,
// using 1/G I <= H_i^t <= 1/mu_F I (`eig of H`). Pathwise, every t, no step-size condition.
// Exact from the run's d^t and y^{t+1}; the constants come from paper_constants (mu_F = eps of
// F + eps I, G = 2 per softmax block).
// Evidence: ||d - 1 dbar||^2 <= ||d||^2 for every d (centring is an orthogonal projection), so
// whenever G^2/(2 mu_F^2) >= 1 the first term alone dominates and the inequality holds for any
// run: structural at those constants. The premise `eig of H` (lambda_max(F_i) + mu_F <= G) leaves
// G/mu_F >= 1, so the statement can bite only for mu_F in (G/sqrt2, G - max lambda_max(F_i)]
// (G = 2, lambda_max <= 1/2: eps in (1.414, 1.5]). There it is evaluated too, on the run's
// y^{t+1} with d' = (F_i(theta_i^t) + eps' I)^{-1} y_i^{t+1}, eps' the middle of that interval
// (independent evidence: the inequality can fail there).
#include <algorithm>
#include <cmath>

#include "assumption_common.hpp"
#include "mdnpg/core/preconditioner.hpp"
#include "mdnpg/proofs_checks/checks.hpp"

namespace mdnpg::proofs_checks {

namespace {
CheckResult eq_d_at(const Eigen::MatrixXd& d, const Eigen::MatrixXd& y, double G, double mu_F, std::string witness) {
  const double lhs = core::consensus_error(d);
  const double rhs = G * G / (2 * mu_F * mu_F) * d.squaredNorm() + 2 / (mu_F * mu_F) * core::consensus_error(y);
  // Consensus errors and squared norms of d x n matrices (a mean over n, a sum over the n d
  // entries: n + n d + 1 roundings each), three of them, and products of constants: m = 3 (n + n d + 1) + 10.
  const double n = static_cast<double>(d.cols()), nd = static_cast<double>(d.size());
  return check_le("eq d", "||d - 1 dbar||^2 <= G^2/(2 mu_F^2) ||d||^2 + 2/mu_F^2 ||y - 1 ybar||^2", lhs, rhs,
                  rounding_tolerance(3 * (n + nd + 1) + 10, std::max(lhs, rhs)), std::move(witness));
}
}  // namespace

std::vector<CheckResult> check_eq_d(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double coefficient = c.G * c.G / (2 * c.mu_F * c.mu_F);
  const std::string why = "||d - 1 dbar||^2 <= ||d||^2 for every d, and G^2/(2 mu_F^2) = " + format_value(coefficient) +
                          " >= 1: holds for any run at these constants; it can fail only for mu_F > G/sqrt2 = " +
                          format_value(c.G / std::sqrt(2.0));
  double lambda_max = 0;
  for (const auto& st : r.states) {
    auto res = eq_d_at(st.d, st.y, c.G, c.mu_F, r.description + "; t = " + std::to_string(st.t));
    out.push_back(coefficient >= 1 ? as_structural(std::move(res), why) : std::move(res));
    for (Eigen::Index i = 0; i < st.exact.agent.rows(); ++i) lambda_max = std::max(lambda_max, st.exact.agent(i, 1));
  }
  // Where it can fail: eps' in (G/sqrt2, G - max lambda_max(F_i)], if that interval is not empty.
  const double lo = c.G / std::sqrt(2.0), hi = c.G - lambda_max;
  if (!(coefficient >= 1) || !(lo < hi) || r.models.factored) return out;
  const double eps = 0.5 * (lo + hi);
  core::PreconditionerOptions po;
  po.damping = eps;
  for (const auto& st : r.states) {
    Eigen::MatrixXd d = st.d;
    for (Eigen::Index i = 0; i < st.d.cols(); ++i) {
      const auto& mdp = r.models.mdps[static_cast<std::size_t>(i)];
      const auto pol = policy(r, column(st.theta, i));
      const auto F = tabular::fisher_information_horizon_averaged(mdp, pol);
      const auto di = core::apply_preconditioner_dense(F, column(st.y, i), po);
      d.col(i) = Eigen::Map<const Eigen::VectorXd>(di.data(), static_cast<Eigen::Index>(di.size()));
    }
    out.push_back(eq_d_at(
        d, st.y, c.G, eps,
        r.description + "; t = " + std::to_string(st.t) + "; re-preconditioned at eps' = " + format_value(eps) +
            " (G^2/(2 eps'^2) = " + format_value(c.G * c.G / (2 * eps * eps)) + " < 1, where the statement can fail)"));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

// Lemma `errorX` (both parts), Assumptions `assumption 6`, `assumption 1`, `assumption 4`:
//   eqErrorX:  ||theta^{t+1} - 1 thetabar^{t+1}||^2 <= (1+rho^2)/2 ||theta^t - 1 thetabar^t||^2
//              + 4 eta^2/(mu_F^2 (1-rho^2)) ||y^{t+1} - 1 ybar^{t+1}||^2 + G^2 eta^2/(mu_F^2 (1-rho^2)) ||d^t||^2
//   eqErrorX2: ||theta^{t+1} - 1 thetabar^{t+1}||^2 <= 2 rho^2 ||theta^t - ..||^2
//              + 4 eta^2 rho^2/mu_F^2 ||y^{t+1} - ..||^2 + G^2 eta^2 rho^2/mu_F^2 ||d^t||^2
// Pathwise, every t >= 0, no step-size condition. rho from the W actually used (dense SVD).
// Not applicable when rho = 1 (part 1 divides by 1 - rho^2).
#include <cmath>

#include "mdnpg/proofs_checks/checks.hpp"

namespace mdnpg::proofs_checks {
namespace {
const Eigen::MatrixXd& next_theta(const RunInstance& r, std::size_t k) {
  return k + 1 < r.states.size() ? r.states[k + 1].theta : r.theta_final;
}
}  // namespace

namespace {
/// Both sides of Lemma errorX from consensus errors of d x n matrices (a mean over n and a squared
/// norm over the n d entries: n + n d + 1 roundings each; the mixing step before the lhs, n more),
/// three on the right with products of constants (12 more): m = 3 (2n + n d + 1) + 12, on terms up
/// to max(lhs, rhs) + ||theta^{t+1}||_F^2: the entries of theta^{t+1} carry their rounding into the
/// consensus error even where its exact value is 0 (W = J/n gives rho = 0 and rhs = 0).
double consensus_tolerance(const RunInstance& r, double scale) {
  const double n = static_cast<double>(r.W.rows()), d = r.models.parametrization->num_params();
  return rounding_tolerance(3 * (2 * n + n * d + 1) + 12, scale);
}
}  // namespace

std::vector<CheckResult> check_error_x(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double eta = r.options.step_size, rho2 = c.rho * c.rho, m2 = c.mu_F * c.mu_F;
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const std::string w = r.description + "; t = " + std::to_string(st.t) + ", rho = " + std::to_string(c.rho);
    const double lhs = core::consensus_error(next_theta(r, k));
    if (!(rho2 < 1)) {
      out.push_back(not_applicable("eqErrorX", "Lemma errorX part 1", CheckKind::PathwiseInequality,
                                   w + " (rho = 1: the bound divides by 1 - rho^2)", lhs, INFINITY));
      continue;
    }
    const double rhs = (1 + rho2) / 2 * core::consensus_error(st.theta) +
                       4 * eta * eta / (m2 * (1 - rho2)) * core::consensus_error(st.y) +
                       c.G * c.G * eta * eta / (m2 * (1 - rho2)) * st.d.squaredNorm();
    out.push_back(check_le("eqErrorX", "Lemma errorX part 1", lhs, rhs,
                           consensus_tolerance(r, std::max(lhs, rhs) + next_theta(r, k).squaredNorm()), w));
  }
  return out;
}

std::vector<CheckResult> check_error_x2(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double eta = r.options.step_size, rho2 = c.rho * c.rho, m2 = c.mu_F * c.mu_F;
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const double lhs = core::consensus_error(next_theta(r, k));
    const double rhs = 2 * rho2 * core::consensus_error(st.theta) +
                       4 * eta * eta * rho2 / m2 * core::consensus_error(st.y) +
                       c.G * c.G * eta * eta * rho2 / m2 * st.d.squaredNorm();
    out.push_back(check_le("eqErrorX2", "Lemma errorX part 2", lhs, rhs,
                           consensus_tolerance(r, std::max(lhs, rhs) + next_theta(r, k).squaredNorm()),
                           r.description + "; t = " + std::to_string(st.t) + ", rho = " + std::to_string(c.rho)));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

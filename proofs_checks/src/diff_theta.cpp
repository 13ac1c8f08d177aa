// `diff theta` (proof of Lemma `lemma tracking`):
//   E||theta^t - theta^{t-1}||^2 <= 9 E||theta^{t-1} - 1 thetabar^{t-1}||^2
//       + 12 eta^2 rho^2/mu_F^2 E||y^t - 1 ybar^t||^2 + 6 G^2 eta^2/mu_F^2 E||d^{t-1}||^2.
// The proof (three-term split, `eqErrorX2`, ||dbar||^2 <= ||d||^2/n, rho < 1, mu_F <= G) is
// pathwise, so it is checked [PATH] at every t = 1..T+1 (theta^{T+1} = theta_final).
// Stored: theta^{t-1} = states[t-1].theta, y^t = states[t-1].y, d^{t-1} = states[t-1].d.
// It can show an understated rho, mu_F or G; it cannot show anything in expectation.
#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

std::vector<CheckResult> check_diff_theta(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double eta2 = r.options.step_size * r.options.step_size, rho2 = c.rho * c.rho, m2 = c.mu_F * c.mu_F;
  const std::string eq =
      "||theta^t - theta^{t-1}||^2 <= 9 ||theta^{t-1} - ..||^2 + 12 eta^2 rho^2/mu_F^2 ||y^t - ..||^2 + 6 G^2 "
      "eta^2/mu_F^2 ||d^{t-1}||^2";
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const Eigen::MatrixXd& next = path_next_theta(r, k);
    const double lhs = (next - st.theta).squaredNorm();
    const double rhs = 9 * core::consensus_error(st.theta) + 12 * eta2 * rho2 / m2 * core::consensus_error(st.y) +
                       6 * c.G * c.G * eta2 / m2 * st.d.squaredNorm();
    // theta^t = fl(W (theta^{t-1} + eta d^{t-1})): the difference loses n u (||theta|| + eta||d||)
    // per entry, so lhs is accurate to 4 n u (||theta^{t-1}|| + eta ||d^{t-1}||)^2. rhs: two
    // consensus errors and a squared norm of d x n matrices (n d products and sums, n means each)
    // times products of constants: m = 3 (n d + n) + 12 roundings on |rhs|.
    const double scale = st.theta.norm() + r.options.step_size * st.d.norm();
    const double nd = c.n * static_cast<double>(st.theta.rows());
    const double tol = rounding_tolerance(3 * (nd + c.n) + 12, rhs) + 4.0 * c.n * kU * scale * scale;
    out.push_back(check_le("diff theta", eq, lhs, rhs, tol, at(r, st.t + 1) + " (theta^t vs theta^{t-1})"));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

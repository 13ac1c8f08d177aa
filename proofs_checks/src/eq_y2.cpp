// `eq Y2` (proof of Lemma `lemma tracking`):
//   E||y^{t+1} - 1 ybar^{t+1}||^2 <= (1+rho^2)/2 E||y^t - 1 ybar^t||^2 + (1+rho^2) rho^2/(1-rho^2) E||v^t -
//   v^{t-1}||^2.
// The proof is Young's inequality with c = (1-rho^2)/(2 rho^2) applied to
// ((W - J/n)(x)I)(y^t + v^t - v^{t-1}) plus `key eq`: it holds on every realisation, so it is
// checked pathwise [PATH] at every t = 0..T (t = 0 with y^0 = 0, v^{-1} = 0: y^1 = W v^0).
// Stored: y^{t+1} = states[t].y, v^t = states[t].v. NotApplicable when rho >= 1.
// It can show a wrong tracker (y not updated with v^t - v^{t-1}) or an understated rho; it cannot
// show anything about the expectation (it is stronger than the paper's statement).
#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

std::vector<CheckResult> check_y2(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double rho2 = c.rho * c.rho;
  const std::string eq =
      "||y^{t+1} - 1 ybar^{t+1}||^2 <= (1+rho^2)/2 ||y^t - ..||^2 + (1+rho^2) rho^2/(1-rho^2) ||v^t - v^{t-1}||^2";
  if (!(rho2 < 1)) return {not_applicable("eq Y2", eq, CheckKind::PathwiseInequality, r.description + " (rho = 1)")};
  const double coef = (1 + rho2) * rho2 / (1 - rho2);
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const Eigen::MatrixXd y_prev = k == 0 ? Eigen::MatrixXd::Zero(st.y.rows(), st.y.cols()) : r.states[k - 1].y;
    const Eigen::MatrixXd v_prev = k == 0 ? Eigen::MatrixXd::Zero(st.v.rows(), st.v.cols()) : r.states[k - 1].v;
    const double dv2 = (st.v - v_prev).squaredNorm();
    const double lhs = core::consensus_error(st.y);
    const double rhs = (1 + rho2) / 2 * core::consensus_error(y_prev) + coef * dv2;
    // Tolerance: y^{t+1} = fl(W (y^t + v^t - v^{t-1})) carries an entry error of about n u times the
    // size of the mixed terms; its effect on lhs is at most 2 sqrt(lhs) |err| + |err|^2, bounded by
    // 8 n u (||y^t|| + ||v^t|| + ||v^{t-1}||)^2. rhs: a consensus error and a squared norm of d x n
    // matrices (n d products and sums, n means) times constants: m = 2 (n d + n) + 8 on |rhs|.
    const double scale = y_prev.norm() + st.v.norm() + v_prev.norm();
    const double nd = c.n * static_cast<double>(st.y.rows());
    const double tol = rounding_tolerance(2 * (nd + c.n) + 8, rhs) + 8.0 * c.n * kU * scale * scale;
    out.push_back(check_le("eq Y2", eq, lhs, rhs, tol, at(r, st.t) + ", rho = " + format_general(c.rho)));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

// `eq Y1` (Lemma `lemma tracking`, first part):
//   E||y^1 - 1 ybar^1||^2 <= n rho^2 nubar^2/B + rho^2 sum_i ||grad V_i(thetabar^0)||^2.
// Exact left side by B12: y^1 - 1 ybar^1 = ((W - J/n)(x)I) v^0, the v_i^0 independent with mean
// grad V_i(theta^0) and trace covariance Var(g_i(theta^0))/B, so
//   E||y^1 - ..||^2 = ||((W-J/n)(x)I) m||^2 + sum_i D_ii Var(g_i(theta^0))/B, D = (W-J/n)^T (W-J/n).
// [COND] at t = 0 (no conditioning: the expectation is over the initial batch). Right side with
// three choices of nubar^2: the mean of the exact Var(g_i(theta^0)) (the tightest valid choice at
// t = 0), the path max nubar2_path, and the global bound C_g^2. It can show an understated rho
// and a wrong variance scaling; the test validates the exact value by Monte Carlo over batches.
#include "mdnpg/core/conditional_moments.hpp"
#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

double exact_initial_tracking_error(const RunInstance& r) {
  const auto& s0 = r.states.at(0);
  const Eigen::MatrixXd& m = s0.exact.grad_local;
  std::vector<double> s(static_cast<std::size_t>(m.cols()));
  for (Eigen::Index i = 0; i < m.cols(); ++i)
    s[static_cast<std::size_t>(i)] = s0.exact.agent(i, 2) / r.options.batch_size;
  return core::expected_mixed_consensus_error(r.W, Eigen::MatrixXd::Zero(m.rows(), m.cols()), m, s);
}

std::vector<CheckResult> check_y1(const RunInstance& r, const PaperConstants& c) {
  const auto& s0 = r.states.at(0);
  const double lhs = exact_initial_tracking_error(r);
  const double rho2 = c.rho * c.rho, B = r.options.batch_size, n = c.n;
  const double g2 = s0.exact.grad_local.squaredNorm();  // theta_i^0 = thetabar^0 for every i
  std::vector<CheckResult> out;
  const std::pair<const char*, double> choices[] = {
      {"nubar^2 = mean_i Var(g_i(theta^0))", s0.exact.agent.col(2).mean()},
      {"nubar^2 = nubar2_path", c.nubar2_path},
      {"nubar^2 = C_g^2", c.nubar2_Cg}};
  for (const auto& [name, nu2] : choices) {
    const double rhs = n * rho2 * nu2 / B + rho2 * g2;
    // lhs and rhs are sums of O(n d) products of exact quantities (each ~1e-15 relative):
    // 64 n d u (|lhs| + |rhs|). Where W = J/n (rho = 0) both sides vanish and what is left is the
    // rounding of W - J/n: entries off by at most 2u, so ||W - J/n||_2 <= 2 n u and the computed
    // lhs is at most (2 n u)^2 (||m||^2 + sum_i Var_i/B); the floor is 16 times that.
    const double d = static_cast<double>(s0.exact.grad_local.rows());
    const double floor = 16.0 * 4.0 * n * n * kU * kU * d * (g2 + s0.exact.agent.col(2).sum() / B);
    const double tol = 64.0 * n * d * kU * (std::abs(lhs) + std::abs(rhs)) + floor;
    out.push_back(conditional(check_le(
        "eq Y1",
        std::string("E||y^1 - 1 ybar^1||^2 <= n rho^2 nubar^2/B + rho^2 sum_i ||grad V_i(thetabar^0)||^2, ") + name,
        lhs, rhs, tol, at(r, 0) + ", " + name + " = " + format_general(nu2) + ", rho = " + format_general(c.rho))));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

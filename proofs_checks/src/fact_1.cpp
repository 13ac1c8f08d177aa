// `fact 1` (proof of Lemma `lemma tracking`, eq. (61) of Jiang et al.):
//   E||v^t - v^{t-1}||^2 <= (8(1-beta)^2 L_g^2 + 8(1-beta)^2 C_g^2 C_omega^2 + 4 beta^2 L_g^2) E||theta^t -
//   theta^{t-1}||^2
//       + 4 n beta^2 nubar^2 + 4 beta^2 sum_i E||grad V_i(theta_i^{t-1}) - v_i^{t-1}||^2,
// followed by "coefficient <= 12 Phi^2 for 0 <= beta <= 1".
// [COND]: given F_k everything on the right (theta^{k+1}, theta^k, v^k) is F_k-measurable, and the
// left side E[||v^{k+1} - v^k||^2 | F_k] is exact (moment DP of lib/, agent column 5). C_omega^2
// uses the path-local W_omega (PaperConstants). nubar^2: the per-step exact mean of
// Var(g_i(theta_i^{k+1})) (tightest; k < T only), nubar2_path, and C_g^2.
// [ARITH] for the coefficient claim; [MC] for the unconditional form on an ensemble.
// It can show an understated Phi (L_g, C_omega) or nubar^2; it cannot test the sup over theta
// behind the paper's W_omega (no finite computation attains it).
#include <algorithm>

#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

double fact1_coefficient(const PaperConstants& c, double beta) {
  const double ob2 = (1 - beta) * (1 - beta);
  return 8 * ob2 * c.L_g * c.L_g + 8 * ob2 * c.C_g * c.C_g * c.C_omega2 + 4 * beta * beta * c.L_g * c.L_g;
}

namespace {
const std::string kEq =
    "E[||v^{t+1} - v^t||^2 | F_t] <= coef ||theta^{t+1} - theta^t||^2 + 4 n beta^2 nubar^2 + 4 beta^2 sum_i ||grad "
    "V_i(theta_i^t) - v_i^t||^2";
}

std::vector<CheckResult> check_fact1(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double beta = r.options.momentum, coef = fact1_coefficient(c, beta), n = c.n;
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const double lhs = st.exact.agent.col(5).sum();
    const double step2 = (path_next_theta(r, k) - st.theta).squaredNorm();
    const double err2 = (st.exact.grad_local - st.v).squaredNorm();
    std::vector<std::pair<std::string, double>> choices;
    if (k + 1 < r.states.size())
      choices.emplace_back("nubar^2 = mean_i Var(g_i(theta_i^{t+1}))", r.states[k + 1].exact.agent.col(2).mean());
    choices.emplace_back("nubar^2 = nubar2_path", c.nubar2_path);
    choices.emplace_back("nubar^2 = C_g^2", c.nubar2_Cg);
    for (const auto& [name, nu2] : choices) {
      const double rhs = coef * step2 + 4 * n * beta * beta * nu2 + 4 * beta * beta * err2;
      // lhs: the sum over n agents of a moment-DP value (dp_chain roundings each); rhs: squared norms
      // over the n d entries and products of constants: m = dp_chain + 2 n d + n + 10.
      const double nd = static_cast<double>(st.theta.size());
      const double tol = rounding_tolerance(dp_chain(r) + 2 * nd + static_cast<double>(st.theta.cols()) + 10,
                                            std::abs(lhs) + std::abs(rhs));
      out.push_back(conditional(check_le("fact 1", kEq + ", " + name, lhs, rhs, tol,
                                         at(r, st.t) + ", " + name + " = " + format_general(nu2) + ", coef = " +
                                             format_general(coef) + ", ||dtheta||^2 = " + format_general(step2))));
    }
  }
  return out;
}

std::vector<CheckResult> check_fact1_coefficient(const PaperConstants& c, double beta) {
  const double phi12 = 12 * c.Phi2;
  const double worst = std::max(fact1_coefficient(c, 0.0), fact1_coefficient(c, 1.0));
  return {
      check_condition("fact 1: coefficient",
                      "max_{0<=beta<=1} (8(1-beta)^2 L_g^2 + 8(1-beta)^2 C_g^2 C_omega^2 + 4 beta^2 L_g^2) <= 12 Phi^2",
                      worst, phi12,
                      "endpoints beta = 0, 1 (convex in beta); L_g = " + format_general(c.L_g) +
                          ", C_g^2 C_omega^2 = " + format_general(c.C_g * c.C_g * c.C_omega2)),
      check_condition("fact 1: coefficient", "coefficient at the run's beta <= 12 Phi^2", fact1_coefficient(c, beta),
                      phi12, "beta = " + format_general(beta))};
}

std::vector<CheckResult> check_fact1_mc(const Ensemble& e, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const std::pair<const char*, double> choices[] = {{"nubar^2 = ensemble path max", c.nubar2_path},
                                                    {"nubar^2 = C_g^2", c.nubar2_Cg}};
  for (const auto& [name, nu2] : choices) {
    std::vector<double> lhs, rhs;
    for (const auto& r : e.runs) {
      const double beta = r.options.momentum, coef = fact1_coefficient(c, beta);
      double l = 0, rr = 0;
      for (std::size_t k = 0; k + 1 < r.states.size(); ++k) {
        const auto& st = r.states[k];
        l += (r.states[k + 1].v - st.v).squaredNorm();
        rr += coef * (r.states[k + 1].theta - st.theta).squaredNorm() + 4 * c.n * beta * beta * nu2 +
              4 * beta * beta * (st.exact.grad_local - st.v).squaredNorm();
      }
      lhs.push_back(l);
      rhs.push_back(rr);
    }
    auto res = check_mean_le("fact 1: unconditional",
                             std::string("sum_{t=1}^{T} E||v^t - v^{t-1}||^2 <= sum_t (coef E||theta^t - "
                                         "theta^{t-1}||^2 + 4 n beta^2 nubar^2 + 4 beta^2 E||e^{t-1}||^2), ") +
                                 name,
                             lhs, rhs, e.description + ", " + name + " = " + format_general(nu2));
    res.kind = CheckKind::MonteCarloInequality;
    out.push_back(res);
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

namespace mdnpg::proofs_checks {
// The step of (61) of Jiang behind the 4 beta^2 L_g^2 term: ||grad V_i(theta_i^{t+1}) - grad V_i(theta_i^t)||
// <= L_g ||theta_i^{t+1} - theta_i^t||. Lemma 1 (ii) gives the L_g-Lipschitz property for g(tau; .) at a
// fixed tau, not for grad V_i = E_{tau ~ p(theta)}[g(tau; theta)], whose distribution moves with theta
// (Lemma 1 (i) gives L, and the exact split gives L_g + C_g C_omega). Informative [PATH] per agent.
std::vector<CheckResult> check_fact1_gradient_lipschitz(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  for (std::size_t k = 0; k + 1 < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const auto& nx = r.states[k + 1];
    for (Eigen::Index i = 0; i < st.theta.cols(); ++i) {
      const double lhs = (nx.exact.grad_local.col(i) - st.exact.grad_local.col(i)).norm();
      const double rhs = c.L_g * (nx.theta.col(i) - st.theta.col(i)).norm();
      out.push_back(
          check_le("fact 1: gradient step with L_g",
                   "||grad V_i(theta_i^{t+1}) - grad V_i(theta_i^t)|| <= L_g ||theta_i^{t+1} - theta_i^t||", lhs, rhs,
                   // two DP gradients (dp_chain roundings), a difference and norms over d
                   rounding_tolerance(dp_chain(r) + 2.0 * static_cast<double>(st.theta.rows()) + 4, lhs + rhs),
                   path_detail::at(r, st.t) + ", agent " + std::to_string(i)));
    }
  }
  return out;
}
}  // namespace mdnpg::proofs_checks

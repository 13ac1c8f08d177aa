// `eq Y3` and `Error Y` (Lemma `lemma tracking`, second part):
//   eq Y3:   E||y^{t+1} - ..||^2 <= (1+rho^2)/2 E||y^t - ..||^2 + 8 n beta^2 nubar^2/(1-rho^2)
//              + 24 Phi^2/(1-rho^2) E||theta^t - theta^{t-1}||^2 + 8 beta^2/(1-rho^2) sum_i E||grad V_i(theta_i^{t-1})
//              - v_i^{t-1}||^2
//            (`eq Y2` + `fact 1` + coefficient <= 12 Phi^2 + rho < 1; no step-size condition);
//   Error Y: if eta <= mu_F (1-rho^2)/(24 sqrt2 Phi) and 0 <= beta <= 1, for t >= 1:
//            E||y^{t+1} - ..||^2 <= (3+rho^2)/4 E||y^t - ..||^2 + 8 n beta^2 nubar^2/(1-rho^2)
//              + 8 beta^2/(1-rho^2) E||gradtilde V(theta^{t-1}) - v^{t-1}||^2
//              + 216 Phi^2/(1-rho^2) E||theta^{t-1} - ..||^2 + 144 Phi^2 G^2 eta^2/(mu_F^2 (1-rho^2)) E||d^{t-1}||^2.
// [COND] exact: with k = t - 1 every right-side term is F_k-measurable (y^{k+1}, theta^{k+1},
// theta^k, v^k, d^k) and the left side is E[||y^{k+2} - ..||^2 | F_k] by B12 (the run's
// expected_next_tracking_error, from the exact conditional mean and trace covariance of v^{k+1}).
// nubar^2 choices as in `fact 1`. `Error Y` as stated is NotApplicable when its step-size
// condition (a separate [ARITH] result) fails; `Error Y: outside condition` evaluates it anyway.
// It can show an understated Phi or rho and a corrupted tracker; it cannot show the unconditional
// statement beyond what the conditional one implies (it is the stronger form).
#include <cmath>

#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

namespace {
std::vector<std::pair<std::string, double>> nubar_choices(const RunInstance& r, const PaperConstants& c,
                                                          std::size_t k) {
  std::vector<std::pair<std::string, double>> ch;
  if (k + 1 < r.states.size())
    ch.emplace_back("nubar^2 = mean_i Var(g_i(theta_i^{t+1}))", r.states[k + 1].exact.agent.col(2).mean());
  ch.emplace_back("nubar^2 = nubar2_path", c.nubar2_path);
  ch.emplace_back("nubar^2 = C_g^2", c.nubar2_Cg);
  return ch;
}
// lhs: B12 (NOTATION.md) sums n^2 d terms of the exact conditional moments, each a DP value
// (dp_chain roundings; a mean and a trace covariance, 2 dp_chain); rhs: consensus errors of d x n
// matrices and products of constants (n d + n + 12): m = 2 dp_chain + n^2 d + n d + n + 12 on terms up
// to |lhs| + |rhs|.
double cond_tol(const RunInstance& r, double lhs, double rhs) {
  const double n = static_cast<double>(r.W.rows()), d = r.models.parametrization->num_params();
  return rounding_tolerance(2 * dp_chain(r) + n * n * d + n * d + n + 12, std::abs(lhs) + std::abs(rhs));
}
}  // namespace

std::vector<CheckResult> check_y3(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double rho2 = c.rho * c.rho, beta = r.options.momentum, n = c.n;
  const std::string eq =
      "E[||y^{t+2} - ..||^2 | F_t] <= (1+rho^2)/2 ||y^{t+1} - ..||^2 + 8 n beta^2 nubar^2/(1-rho^2) + 24 "
      "Phi^2/(1-rho^2) ||theta^{t+1} - theta^t||^2 + 8 beta^2/(1-rho^2) ||e^t||^2";
  if (!(rho2 < 1)) return {not_applicable("eq Y3", eq, CheckKind::ConditionalInequality, r.description + " (rho = 1)")};
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const double lhs = st.exact.expected_next_tracking_error;
    const double step2 = (path_next_theta(r, k) - st.theta).squaredNorm();
    const double err2 = (st.exact.grad_local - st.v).squaredNorm();
    for (const auto& [name, nu2] : nubar_choices(r, c, k)) {
      const double rhs = (1 + rho2) / 2 * core::consensus_error(st.y) + 8 * n * beta * beta * nu2 / (1 - rho2) +
                         24 * c.Phi2 / (1 - rho2) * step2 + 8 * beta * beta / (1 - rho2) * err2;
      out.push_back(conditional(check_le("eq Y3", eq + ", " + name, lhs, rhs, cond_tol(r, lhs, rhs),
                                         at(r, st.t) + " (bounds y^{t+2} given F_t), " + name + " = " +
                                             format_general(nu2) + ", Phi^2 = " + format_general(c.Phi2))));
    }
  }
  return out;
}

CheckResult check_error_y_condition(const RunInstance& r, const PaperConstants& c, const std::string& label) {
  const double bound = c.mu_F * (1 - c.rho * c.rho) / (24 * std::sqrt(2.0) * std::sqrt(c.Phi2));
  auto res = check_condition(
      label, "eta <= mu_F (1-rho^2)/(24 sqrt2 Phi) and 0 <= beta <= 1", r.options.step_size, bound,
      r.description + ", Phi = " + format_general(std::sqrt(c.Phi2)) + ", rho = " + format_general(c.rho) +
          ", mu_F = " + format_general(c.mu_F) + ": eta must be <= " + format_general(bound));
  if (r.options.momentum < 0 || r.options.momentum > 1) res.verdict = Verdict::Fails;
  return res;
}

std::vector<CheckResult> check_error_y(const RunInstance& r, const PaperConstants& c, bool outside_condition) {
  const double rho2 = c.rho * c.rho, beta = r.options.momentum, n = c.n, eta = r.options.step_size;
  const std::string eq =
      "E[||y^{t+2} - ..||^2 | F_t] <= (3+rho^2)/4 ||y^{t+1} - ..||^2 + 8 n beta^2 nubar^2/(1-rho^2) + 8 "
      "beta^2/(1-rho^2) ||e^t||^2 + 216 Phi^2/(1-rho^2) ||theta^t - ..||^2 + 144 Phi^2 G^2 eta^2/(mu_F^2 (1-rho^2)) "
      "||d^t||^2";
  const auto cond = check_error_y_condition(r, c);
  const bool holds = cond.verdict != Verdict::Fails && rho2 < 1;
  if (!holds && !outside_condition)
    return {not_applicable("Error Y", eq, CheckKind::ConditionalInequality,
                           r.description + ": step-size condition fails (eta = " + format_general(eta) + " > " +
                               format_general(cond.rhs) + ")")};
  if (!(rho2 < 1))
    return {not_applicable("Error Y: outside condition", eq, CheckKind::ConditionalInequality,
                           r.description + " (rho = 1)")};
  const std::string label = outside_condition ? "Error Y: outside condition" : "Error Y";
  std::vector<CheckResult> out;
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const double lhs = st.exact.expected_next_tracking_error;
    const double err2 = (st.exact.grad_local - st.v).squaredNorm();
    for (const auto& [name, nu2] : nubar_choices(r, c, k)) {
      const double rhs = (3 + rho2) / 4 * core::consensus_error(st.y) + 8 * n * beta * beta * nu2 / (1 - rho2) +
                         8 * beta * beta / (1 - rho2) * err2 +
                         216 * c.Phi2 / (1 - rho2) * core::consensus_error(st.theta) +
                         144 * c.Phi2 * c.G * c.G * eta * eta / (c.mu_F * c.mu_F * (1 - rho2)) * st.d.squaredNorm();
      out.push_back(conditional(check_le(label, eq + ", " + name, lhs, rhs, cond_tol(r, lhs, rhs),
                                         at(r, st.t + 1) + " (paper's t; given F_" + std::to_string(st.t) + "), " +
                                             name + " = " + format_general(nu2) + ", eta = " + format_general(eta) +
                                             " vs condition " + format_general(cond.rhs))));
    }
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

// Lemma `accumulated Error Y` (eq `error accumulated Y`) and Lemma `accumulatedErrorX`
//:
//   error accumulated Y: if eta <= mu_F (1-rho^2)/(24 sqrt2 Phi) and beta < 1,
//     sum_{t=1}^T E||y^t - ..||^2 <= A_1 + 1632 Phi^2/(1-rho^2)^2 sum_{t=0}^T E||theta^t - ..||^2
//                                      + 960 Phi^2 kappa_F^2 eta^2/(1-rho^2)^2 sum_{t=0}^{T-1} E||d^t||^2,
//     A_1 = 4 n rho^2 nubar^2/(B(1-rho^2)) + 32 n T beta^2 nubar^2/(1-rho^2)^2 + 32 n beta nubar^2/(B(1-rho^2)^2)
//           + 64 n T nubar^2 beta^3/(1-rho^2)^2 + 4 rho^2/(1-rho^2) ||gradtilde V(theta^0)||^2;
//   accumulatedErrorX: if 0 < eta < mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2+Phi^2))) and beta < 1,
//     sum_{t=0}^T E||theta^t - ..||^2 <= 16 A_1 eta^2/(mu_F^2 (1-rho^2)^2) + 10 G^2 eta^2/(mu_F^2 (1-rho^2)^3)
//     sum_{t=0}^T E||d^t||^2.
// [MC] on an ensemble of independent runs (paired per-run sums, Student-t CI), with the ensemble's
// fixed constants (path max W_omega and nubar^2 over its runs; also nubar^2 = C_g^2). The step-size
// conditions are [ARITH] results; as stated the lemmas are NotApplicable when they fail, and the
// `: outside condition` labels evaluate them anyway. Also the pre-substitution pathwise form of
// accumulatedErrorX (eqErrorX + lemma6a, no expectation) [PATH] on every run and prefix.
// They can show an understated rho or Phi; the MC comparisons cannot show violations smaller
// than the CI half-width.
#include <cmath>

#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

double accumulated_A1(const PaperConstants& c, double nu2, int T, double beta, int B, double grad0_norm2) {
  const double rho2 = c.rho * c.rho, n = c.n, om = 1 - rho2;
  return 4 * n * rho2 * nu2 / (B * om) + 32 * n * T * beta * beta * nu2 / (om * om) +
         32 * n * beta * nu2 / (B * om * om) + 64 * n * T * nu2 * beta * beta * beta / (om * om) +
         4 * rho2 / om * grad0_norm2;
}

CheckResult check_accumulated_x_condition(double eta, const PaperConstants& c, const std::string& label) {
  const double rho2 = c.rho * c.rho;
  const double bound = c.mu_F * std::pow(1 - rho2, 3) / (c.kappa_F * std::sqrt(1632000 * (c.L * c.L + c.Phi2)));
  auto res = check_condition(label, "eta < mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2+Phi^2)))", eta, bound,
                             "L = " + format_general(c.L) + ", Phi = " + format_general(std::sqrt(c.Phi2)) +
                                 ", kappa_F = " + format_general(c.kappa_F) + ", rho = " + format_general(c.rho) +
                                 ": eta must be < " + format_general(bound));
  if (!(eta < bound)) res.verdict = Verdict::Fails;
  return res;
}

namespace {
CheckResult tracking_condition(const Ensemble& e, const PaperConstants& c, const std::string& label) {
  const double eta = e.runs.at(0).options.step_size;
  const double bound = c.mu_F * (1 - c.rho * c.rho) / (24 * std::sqrt(2.0) * std::sqrt(c.Phi2));
  auto res = check_condition(
      label, "eta <= mu_F (1-rho^2)/(24 sqrt2 Phi) and beta < 1", eta, bound,
      e.description + ", Phi = " + format_general(std::sqrt(c.Phi2)) + ": eta must be <= " + format_general(bound));
  if (!(e.runs.at(0).options.momentum < 1)) res.verdict = Verdict::Fails;
  return res;
}

struct RunSums {
  double y_1_T = 0, theta_0_T = 0, d_0_Tm1 = 0, d_0_T = 0;
};
RunSums sums(const RunInstance& r) {
  RunSums s;
  const std::size_t N = r.states.size();  // T + 1
  for (std::size_t k = 0; k < N; ++k) {
    if (k + 1 < N) s.y_1_T += core::consensus_error(r.states[k].y);  // y^{k+1}, k+1 = 1..T
    s.theta_0_T += core::consensus_error(r.states[k].theta);
    if (k + 1 < N) s.d_0_Tm1 += r.states[k].d.squaredNorm();
    s.d_0_T += r.states[k].d.squaredNorm();
  }
  return s;
}

template <class Lhs, class Rhs>
std::vector<CheckResult> mc_both_choices(const Ensemble& e, const PaperConstants& c, const std::string& label,
                                         const std::string& eq, Lhs lhs_f, Rhs rhs_f) {
  std::vector<CheckResult> out;
  const std::pair<const char*, double> choices[] = {{"nubar^2 = ensemble path max", c.nubar2_path},
                                                    {"nubar^2 = C_g^2", c.nubar2_Cg}};
  for (const auto& [name, nu2] : choices) {
    std::vector<double> l, r;
    for (const auto& run : e.runs) {
      l.push_back(lhs_f(run));
      r.push_back(rhs_f(run, nu2));
    }
    auto res = check_mean_le(
        label, eq + ", " + name, l, r,
        e.description + ", " + name + " = " + format_general(nu2) + ", Phi^2 = " + format_general(c.Phi2));
    res.kind = CheckKind::MonteCarloInequality;
    out.push_back(res);
  }
  return out;
}
}  // namespace

std::vector<CheckResult> check_error_accumulated_y(const Ensemble& e, const PaperConstants& c, bool outside_condition) {
  const std::string eq =
      "sum_{t=1}^T E||y^t - ..||^2 <= A_1 + 1632 Phi^2/(1-rho^2)^2 sum_{t=0}^T E||theta^t - ..||^2 + 960 Phi^2 "
      "kappa_F^2 eta^2/(1-rho^2)^2 sum_{t<T} E||d^t||^2";
  std::vector<CheckResult> out{tracking_condition(e, c, "error accumulated Y: step-size condition")};
  const bool holds = out[0].verdict != Verdict::Fails;
  const double om = 1 - c.rho * c.rho;
  if (!holds) {
    out.push_back(not_applicable("error accumulated Y", eq, CheckKind::MonteCarloInequality,
                                 e.description + ": step-size condition fails"));
    if (!outside_condition) return out;
  }
  auto res = mc_both_choices(
      e, c, outside_condition ? "error accumulated Y: outside condition" : "error accumulated Y", eq,
      [](const RunInstance& r) { return sums(r).y_1_T; },
      [&](const RunInstance& r, double nu2) {
        const auto s = sums(r);
        const double eta = r.options.step_size;
        const int T = r.options.iterations;
        return accumulated_A1(c, nu2, T, r.options.momentum, r.options.batch_size,
                              r.states[0].exact.grad_local.squaredNorm()) +
               1632 * c.Phi2 / (om * om) * s.theta_0_T +
               960 * c.Phi2 * c.kappa_F * c.kappa_F * eta * eta / (om * om) * s.d_0_Tm1;
      });
  out.insert(out.end(), res.begin(), res.end());
  return out;
}

std::vector<CheckResult> check_accumulated_error_x(const Ensemble& e, const PaperConstants& c, bool outside_condition) {
  const std::string eq =
      "sum_{t=0}^T E||theta^t - ..||^2 <= 16 A_1 eta^2/(mu_F^2 (1-rho^2)^2) + 10 G^2 eta^2/(mu_F^2 (1-rho^2)^3) "
      "sum_{t=0}^T E||d^t||^2";
  const double eta = e.runs.at(0).options.step_size;
  std::vector<CheckResult> out{check_accumulated_x_condition(eta, c, "accumulatedErrorX: step-size condition")};
  if (!(e.runs.at(0).options.momentum < 1)) out[0].verdict = Verdict::Fails;
  const bool holds = out[0].verdict != Verdict::Fails;
  const double om = 1 - c.rho * c.rho, m2 = c.mu_F * c.mu_F;
  if (!holds) {
    out.push_back(not_applicable("accumulatedErrorX", eq, CheckKind::MonteCarloInequality,
                                 e.description + ": step-size condition fails"));
    if (!outside_condition) return out;
  }
  auto res = mc_both_choices(
      e, c, outside_condition ? "accumulatedErrorX: outside condition" : "accumulatedErrorX", eq,
      [](const RunInstance& r) { return sums(r).theta_0_T; },
      [&](const RunInstance& r, double nu2) {
        const auto s = sums(r);
        const int T = r.options.iterations;
        const double A1 = accumulated_A1(c, nu2, T, r.options.momentum, r.options.batch_size,
                                         r.states[0].exact.grad_local.squaredNorm());
        return 16 * A1 * eta * eta / (m2 * om * om) + 10 * c.G * c.G * eta * eta / (m2 * om * om * om) * s.d_0_T;
      });
  out.insert(out.end(), res.begin(), res.end());
  return out;
}

std::vector<CheckResult> check_accumulated_error_x_pathwise(const RunInstance& r, const PaperConstants& c) {
  const std::string eq =
      "sum_{t=0}^T ||theta^t - ..||^2 <= 4 G^2 eta^2/(mu_F^2 (1-rho^2)^3) sum_{t<=T} ||d^t||^2 + 8 eta^2/(mu_F^2 "
      "(1-rho^2)^2) sum_{t=1}^T ||y^t - ..||^2";
  const double rho2 = c.rho * c.rho;
  if (!(rho2 < 1))
    return {
        not_applicable("accumulatedErrorX: pathwise", eq, CheckKind::PathwiseInequality, r.description + " (rho = 1)")};
  const double eta2 = r.options.step_size * r.options.step_size, m2 = c.mu_F * c.mu_F, om = 1 - rho2;
  std::vector<CheckResult> out;
  double sx = 0, sd = 0, sy = 0;
  const std::size_t N = r.states.size();
  for (std::size_t T = 0; T <= N; ++T) {  // prefixes T = 0..T_run + 1 (theta^{T+1} = theta_final)
    sx += core::consensus_error(T < N ? r.states[T].theta : r.theta_final);
    if (T < N) sd += r.states[T].d.squaredNorm();  // d^{T+1} does not exist: its omission only lowers the bound
    if (T >= 1) sy += core::consensus_error(r.states[T - 1].y);  // y^T
    const double rhs = 4 * c.G * c.G * eta2 / (m2 * om * om * om) * sd + 8 * eta2 / (m2 * om * om) * sy;
    // Sums of T + 2 consensus errors and squared norms (each n d products and sums, n means) and
    // their products with constants: m = (T + 2)(n d + n) + 4 (T + 2) n + 8 roundings on sx + rhs.
    const double nd = c.n * static_cast<double>(r.states.front().theta.rows()), terms = static_cast<double>(T + 2);
    const double tol = rounding_tolerance(terms * (nd + c.n) + 4 * terms * c.n + 8, sx + rhs);
    out.push_back(
        check_le("accumulatedErrorX: pathwise", eq, sx, rhs, tol, r.description + "; prefix T = " + std::to_string(T)));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

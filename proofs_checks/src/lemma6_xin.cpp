// Lemma `lemma6Xin` (Lemma 6 of Xin et al.): for nonnegative {a_t}, {b_t}, {c_t},
// d > 0 and gamma = q in (0, 1):
//   lemma6a: if a_t <= q a_{t-1} + q b_{t-1} + c_t + d (t >= 1), then for T >= 1
//            sum_{t=0}^T a_t <= (a_0 + sum_{t=0}^{T-1} b_t + sum_{t=1}^T c_t + d T)/(1-q);
//   lemma6b: if a_{t+1} <= q a_t + b_{t-1} + d (t >= 1), then for T >= 2
//            sum_{t=1}^T a_t <= (a_1 + sum_{t=0}^{T-2} b_t + d T)/(1-q).
// Deterministic [PATH]: checked for every T on given sequences (random ones built with equality
// in the properties: the worst case), and on the runs' recorded consensus errors with the b, c of
// the proof of `accumulatedErrorX` (premise: eqErrorX in the form eq tmp1, checked pathwise).
// d = 0 is allowed here (the conclusion is continuous in d; the runs' premise has d = 0).
// A sequence violating the premise (q >= 1, or a_t above the recursion) gives NotApplicable for the
// statement as stated; the conclusion evaluated regardless must then fail (negative controls).
#include <algorithm>
#include <cmath>

#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

namespace {
bool basic_premise(const Lemma6Sequences& s, std::string* why) {
  if (!(s.q > 0 && s.q < 1)) {
    if (why) *why = "q = " + format_general(s.q) + " not in (0, 1)";
    return false;
  }
  if (s.d < 0) {
    if (why) *why = "d < 0";
    return false;
  }
  for (const auto* v : {&s.a, &s.b, &s.c})
    for (double x : *v)
      if (!(x >= 0)) {
        if (why) *why = "a negative (or NaN) entry";
        return false;
      }
  return true;
}
/// The premise's allowance carried into the conclusion, premise_rounding/(1-q); 0 for q >= 1, where
/// the lemma does not apply and the conclusion is evaluated regardless (negative controls).
double premise_carry(const Lemma6Sequences& s) { return s.q < 1 ? s.premise_rounding / (1 - s.q) : 0.0; }
}  // namespace

bool lemma6a_premise(const Lemma6Sequences& s, double rel_tol, std::string* why) {
  if (!basic_premise(s, why)) return false;
  for (std::size_t t = 1; t < s.a.size(); ++t) {
    const double rhs = s.q * s.a[t - 1] + s.q * s.b[t - 1] + s.c[t] + s.d;
    if (s.a[t] > rhs * (1 + rel_tol) + 1e-300) {
      if (why)
        *why = "a_" + std::to_string(t) + " = " + format_general(s.a[t]) +
               " > q a_{t-1} + q b_{t-1} + c_t + d = " + format_general(rhs);
      return false;
    }
  }
  return true;
}

bool lemma6b_premise(const Lemma6Sequences& s, double rel_tol, std::string* why) {
  if (!basic_premise(s, why)) return false;
  for (std::size_t t = 1; t + 1 < s.a.size(); ++t) {
    const double rhs = s.q * s.a[t] + s.b[t - 1] + s.d;
    if (s.a[t + 1] > rhs * (1 + rel_tol) + 1e-300) {
      if (why)
        *why = "a_" + std::to_string(t + 1) + " = " + format_general(s.a[t + 1]) +
               " > q a_t + b_{t-1} + d = " + format_general(rhs);
      return false;
    }
  }
  return true;
}

// Sums of up to N + 1 nonnegative terms, each side: 4 (N + 2) u times the sums, plus the premise's
// allowance premise_rounding/(1-q) on them (Lemma6Sequences::premise_rounding).
std::vector<CheckResult> check_lemma6a(const Lemma6Sequences& s, bool require_premise) {
  const std::string eq = "sum_{t=0}^T a_t <= (a_0 + sum_{t<T} b_t + sum_{t=1}^T c_t + d T)/(1-q)";
  std::string why;
  if (require_premise && !lemma6a_premise(s, s.premise_rounding, &why))
    return {not_applicable("lemma6a", eq, CheckKind::PathwiseInequality, s.description + ": premise fails: " + why)};
  std::vector<CheckResult> out;
  double sa = s.a.at(0), sb = 0, sc = 0;
  for (std::size_t T = 1; T < s.a.size(); ++T) {
    sa += s.a[T];
    sb += s.b[T - 1];
    sc += s.c[T];
    const double rhs = (s.a[0] + sb + sc + s.d * static_cast<double>(T)) / (1 - s.q);
    const double tol = (premise_carry(s) + 4.0 * static_cast<double>(T + 2) * kU) * (sa + std::abs(rhs)) + 1e-300;
    out.push_back(check_le("lemma6a", eq, sa, rhs, tol,
                           s.description + "; T = " + std::to_string(T) + ", q = " + format_general(s.q)));
  }
  return out;
}

std::vector<CheckResult> check_lemma6b(const Lemma6Sequences& s, bool require_premise) {
  const std::string eq = "sum_{t=1}^T a_t <= (a_1 + sum_{t=0}^{T-2} b_t + d T)/(1-q)";
  std::string why;
  if (require_premise && !lemma6b_premise(s, s.premise_rounding, &why))
    return {not_applicable("lemma6b", eq, CheckKind::PathwiseInequality, s.description + ": premise fails: " + why)};
  std::vector<CheckResult> out;
  if (s.a.size() < 3) return out;
  double sa = s.a[1], sb = 0;
  for (std::size_t T = 2; T < s.a.size(); ++T) {
    sa += s.a[T];
    sb += s.b[T - 2];
    const double rhs = (s.a[1] + sb + s.d * static_cast<double>(T)) / (1 - s.q);
    const double tol = (premise_carry(s) + 4.0 * static_cast<double>(T + 2) * kU) * (sa + std::abs(rhs)) + 1e-300;
    out.push_back(check_le("lemma6b", eq, sa, rhs, tol,
                           s.description + "; T = " + std::to_string(T) + ", q = " + format_general(s.q)));
  }
  return out;
}

Lemma6Sequences lemma6_equality_sequences(std::vector<double> b, std::vector<double> c, double a0, double a1, double q,
                                          double d, bool form_b) {
  Lemma6Sequences s;
  s.q = q;
  s.d = d;
  const std::size_t N = b.size();
  s.a.assign(N, 0.0);
  if (N > 0) s.a[0] = a0;
  if (!form_b) {
    for (std::size_t t = 1; t < N; ++t) s.a[t] = q * s.a[t - 1] + q * b[t - 1] + c[t] + d;
  } else {
    if (N > 1) s.a[1] = a1;
    for (std::size_t t = 1; t + 1 < N; ++t) s.a[t + 1] = q * s.a[t] + b[t - 1] + d;
  }
  s.b = std::move(b);
  s.c = std::move(c);
  s.c.resize(N, 0.0);
  s.description = std::string("sequences built with equality (") + (form_b ? "6b" : "6a") +
                  " form), N = " + std::to_string(N ? N - 1 : 0);
  return s;
}

std::vector<CheckResult> check_lemma6_on_run(const RunInstance& r, const PaperConstants& c, bool form_b) {
  const double rho2 = c.rho * c.rho, eta2 = r.options.step_size * r.options.step_size, m2 = c.mu_F * c.mu_F;
  const std::size_t N = r.states.size() + 1;  // a_0..a_{T+1}
  Lemma6Sequences s;
  s.q = (1 + rho2) / 2;
  s.d = 0;
  // The premise is eqErrorX (or eq tmp1) on the run's iterates: it holds up to the rounding of
  // those steps, m = 12 (2n + n d + 1) + 40 operations on the step's largest term
  // (lemma_error_x_steps.cpp step_tolerance), taken relative to the premise's right-hand side.
  const double nd = c.n * static_cast<double>(r.states.front().theta.rows());
  s.premise_rounding = rounding_tolerance(12 * (2 * c.n + nd + 1) + 40, 1.0);
  s.a.resize(N);
  s.b.assign(N, 0.0);
  s.c.assign(N, 0.0);
  for (std::size_t t = 0; t < N; ++t)
    s.a[t] = core::consensus_error(t < r.states.size() ? r.states[t].theta : r.theta_final);
  if (!form_b) {
    // eq tmp1: a_t <= q a_{t-1} + q (2 kappa_F^2 eta^2/(1-rho^2)^2) ||d^{t-1}||^2 + 4 eta^2/(mu_F^2 (1-rho^2)) ||y^t -
    // ..||^2.
    for (std::size_t t = 0; t + 1 < N; ++t) {
      s.b[t] = 2 * c.kappa_F * c.kappa_F * eta2 / ((1 - rho2) * (1 - rho2)) * r.states[t].d.squaredNorm();
      s.c[t + 1] = 4 * eta2 / (m2 * (1 - rho2)) * core::consensus_error(r.states[t].y);
    }
    s.description = r.description + " (a_t = ||theta^t - 1 thetabar^t||^2, b, c of eq tmp1)";
    return check_lemma6a(s);
  }
  // eqErrorX: a_{t+1} <= q a_t + b_{t-1} with b_{t-1} = 4 eta^2/(mu_F^2 (1-rho^2)) ||y^{t+1} - ..||^2 + G^2
  // eta^2/(mu_F^2 (1-rho^2)) ||d^t||^2.
  for (std::size_t s_ = 0; s_ + 1 < r.states.size(); ++s_)
    s.b[s_] = 4 * eta2 / (m2 * (1 - rho2)) * core::consensus_error(r.states[s_ + 1].y) +
              c.G * c.G * eta2 / (m2 * (1 - rho2)) * r.states[s_ + 1].d.squaredNorm();
  s.description = r.description + " (a_t = ||theta^t - 1 thetabar^t||^2, b_{t-1} of eqErrorX at t)";
  return check_lemma6b(s);
}

}  // namespace mdnpg::proofs_checks

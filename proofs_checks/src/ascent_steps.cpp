// The numbered steps of the proof of Lemma `lemma ascent` (Section `proof lemma ascent`,
// CHECKLIST 5.2), each transcribed as printed, every t (and agent i where the step is per agent):
//
//   eq1   V(thetabar^{t+1}) >= V(thetabar^t) + eta <grad V(thetabar^t), dbar^t> - (L eta^2/2) ||dbar^t||^2
//         checked as eta <grad V(thetabar^t), dbar^t> - (V(thetabar^{t+1}) - V(thetabar^t)) <= (L eta^2/2)||dbar^t||^2
//   tmp1  eta mu_F ||d_i||^2 <= eta/(2 mu_F) ||y_i^{t+1} - ybar^{t+1}||^2 + (eta mu_F/2) ||d_i||^2 + eta <vbar^t, d_i>
//   tmp2  0 >= -eta <vbar, d_i> + (eta mu_F/2)||d_i||^2 - eta/(2 mu_F)||y_i - ybar||^2
//         checked as (eta mu_F/2)||d_i||^2 <= eta <vbar, d_i> + eta/(2 mu_F)||y_i - ybar||^2
//   eq2   0 >= -eta <vbar, dbar> + (eta mu_F/(2n)) ||d||^2 - eta/(2 n mu_F) ||y - 1 ybar||^2 (same rearrangement)
//   eq3   V(thetabar^{t+1}) >= V(thetabar^t) - (4 eta/mu_F)||grad V(thetabar) - vbar||^2 - eta/(2n mu_F)||y - 1 ybar||^2
//              + (eta mu_F/(8n))||d||^2 + (eta mu_F/(4n))||d||^2             [needs 0 < eta <= mu_F/(8L), step (c)]
//   eq3 step (c) arithmetic [ARITH]: with gamma = mu_F/8, (eta mu_F - 2 gamma eta - 2 L eta^2)/(4n) >= eta mu_F/(8n)
//   eq4   (eta mu_F/(4n))||d||^2 >= (eta mu_F/(8 n G^2)) sum_i ||grad V(theta_i)||^2 - (3 eta/(4 n mu_F))||y - 1 ybar||^2
//              - (3 eta/(4 mu_F))||vbar - grad V(thetabar)||^2 - (3 L^2 eta/(4 n mu_F))||theta - 1 thetabar||^2
//   eq5   V(thetabar^{t+1}) >= V(thetabar^t) - (19 eta/(4 mu_F))||grad V(thetabar) - vbar||^2 + (eta mu_F/(8n))||d||^2
//              + (eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 - (5 eta/(4 n mu_F))||y - 1 ybar||^2
//              - (3 L^2 eta/(4 n mu_F))||theta - 1 thetabar||^2                       [needs the condition]
//   eq6   ||grad V(thetabar) - vbar||^2 <= (2L^2/n)||theta - 1 thetabar||^2 + 2||gradbar V(theta) - vbar||^2,
//         with its fact ||grad V(thetabar) - gradbar V(theta)||^2 <= (L^2/n)||theta - 1 thetabar||^2
//   tmp 3 V(thetabar^{t+1}) >= V(thetabar^t) - (19 eta/(2 mu_F))||gradbar V(theta) - vbar||^2 + (eta mu_F/(8n))||d||^2
//              + (eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 - (5 eta/(4 n mu_F))||y - 1 ybar||^2
//              - (41 L^2 eta/(4 n mu_F))||theta - 1 thetabar||^2                      [needs the condition]
// Every inequality is checked in the form "positive terms <= positive terms" (moving the
// negative ones across; eq1 as remainder <= bound), so that lhs/rhs is a tightness ratio; the
// inequality is the same.
// grad V is the exact gradient of the global V = mean_j V_j; gradbar V(theta) = mean_i grad V_i(theta_i);
// vbar^t is the mean of the run's v^t (= ybar^{t+1}, checked by `average tracking`).
// Tolerances: ascent_terms.hpp (8 m u sum |terms|, plus 2 e_V where a difference of two V values
// enters, plus the rounding of thetabar^{t+1} - thetabar^t - eta dbar^t in eq1 and of a difference
// of two exact gradients in the eq (6) fact).
// Can show: which step of the proof fails on a realised path (they are pathwise), and how loose
// each is. Cannot show: anything in expectation.
#include <cmath>

#include "ascent_terms.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {
namespace {
using namespace ascent_detail;
constexpr double u = tol::kUnitRoundoff;

template <class F>
std::vector<CheckResult> per_step(const RunInstance& r, F f) {
  std::vector<CheckResult> out;
  for (std::size_t k = 0; k < r.states.size(); ++k) out.push_back(f(step_terms(r, k)));
  return out;
}

std::vector<CheckResult> eq3(const RunInstance& r, const PaperConstants& c, const std::string& label) {
  const auto ro = rounding(r, c);
  const double eta = r.options.step_size, mu = c.mu_F;
  return per_step(r, [&](const StepTerms& s) {
    const double l1 = eta * mu / (8 * s.n) * s.d2, l2 = eta * mu / (4 * s.n) * s.d2;
    const double r1 = s.V_next - s.V_t, r2 = 4 * eta / mu * s.err_mean2, r3 = eta / (2 * s.n * mu) * s.y_cons;
    return le(label,
              "(eta mu_F/(8n))||d||^2 + (eta mu_F/(4n))||d||^2 <= V(thetabar^{t+1}) - V(thetabar^t) + (4 eta/mu_F)||grad V(thetabar) - vbar||^2 + eta/(2n mu_F)||y - 1 ybar||^2",
              l1 + l2, r1 + r2 + r3, ro.terms({l1, l2, s.V_next, s.V_t, r2, r3}) + 2 * ro.eV + 4 * eta / mu * s.e_err_mean2,
              where(r, s.t) + "; V(thetabar^{t+1}) - V(thetabar^t) = " + num(r1));
  });
}

std::vector<CheckResult> eq5(const RunInstance& r, const PaperConstants& c, const std::string& label) {
  const auto ro = rounding(r, c);
  const double eta = r.options.step_size, mu = c.mu_F, G2 = c.G * c.G, L2 = c.L * c.L;
  return per_step(r, [&](const StepTerms& s) {
    const double l1 = eta * mu / (8 * s.n) * s.d2, l2 = eta * mu / (8 * s.n * G2) * s.sum_grad2;
    const double r1 = s.V_next - s.V_t, r2 = 19 * eta / (4 * mu) * s.err_mean2, r3 = 5 * eta / (4 * s.n * mu) * s.y_cons,
                 r4 = 3 * L2 * eta / (4 * s.n * mu) * s.theta_cons, e2 = 19 * eta / (4 * mu) * s.e_err_mean2;
    return le(label,
              "(eta mu_F/(8n))||d||^2 + (eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 <= V(thetabar^{t+1}) - V(thetabar^t) + (19 eta/(4mu_F))||grad V(thetabar) - vbar||^2 + (5eta/(4n mu_F))||y - 1 ybar||^2 + (3L^2 eta/(4n mu_F))||theta - 1 thetabar||^2",
              l1 + l2, r1 + r2 + r3 + r4, ro.terms({l1, l2, s.V_next, s.V_t, r2, r3, r4}) + 2 * ro.eV + e2,
              where(r, s.t) + "; V(thetabar^{t+1}) - V(thetabar^t) = " + num(r1));
  });
}

std::vector<CheckResult> tmp3(const RunInstance& r, const PaperConstants& c, const std::string& label) {
  const auto ro = rounding(r, c);
  const double eta = r.options.step_size, mu = c.mu_F, G2 = c.G * c.G, L2 = c.L * c.L;
  return per_step(r, [&](const StepTerms& s) {
    const double l1 = eta * mu / (8 * s.n) * s.d2, l2 = eta * mu / (8 * s.n * G2) * s.sum_grad2;
    const double r1 = s.V_next - s.V_t, r2 = 19 * eta / (2 * mu) * s.err_bar2, r3 = 5 * eta / (4 * s.n * mu) * s.y_cons,
                 r4 = 41 * L2 * eta / (4 * s.n * mu) * s.theta_cons, e2 = 19 * eta / (2 * mu) * s.e_err_bar2;
    return le(label,
              "(eta mu_F/(8n))||d||^2 + (eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 <= V(thetabar^{t+1}) - V(thetabar^t) + (19 eta/(2mu_F))||gradbar V(theta) - vbar||^2 + (5eta/(4n mu_F))||y - 1 ybar||^2 + (41L^2 eta/(4n mu_F))||theta - 1 thetabar||^2",
              l1 + l2, r1 + r2 + r3 + r4, ro.terms({l1, l2, s.V_next, s.V_t, r2, r3, r4}) + 2 * ro.eV + e2,
              where(r, s.t) + "; V(thetabar^{t+1}) - V(thetabar^t) = " + num(r1));
  });
}

/// tmp1 (as_tmp2 = false) or tmp2 (true), per agent.
std::vector<CheckResult> tmp12(const RunInstance& r, const PaperConstants& c, bool as_tmp2) {
  std::vector<CheckResult> out;
  const auto ro = rounding(r, c);
  const double eta = r.options.step_size, mu = c.mu_F;
  for (const auto& st : r.states) {
    const Eigen::VectorXd vbar = st.v.rowwise().mean(), ybar = st.y.rowwise().mean();
    for (Eigen::Index i = 0; i < st.d.cols(); ++i) {
      const double di2 = st.d.col(i).squaredNorm(), yi2 = (st.y.col(i) - ybar).squaredNorm(), ip = vbar.dot(st.d.col(i));
      const std::string w = where(r, st.t) + ", agent " + std::to_string(i);
      if (!as_tmp2) {
        const double lhs = eta * mu * di2, a = eta / (2 * mu) * yi2, b = eta * mu / 2 * di2, cc = eta * ip;
        out.push_back(le("tmp1", "eta mu_F ||d_i||^2 <= eta/(2mu_F)||y_i - ybar||^2 + (eta mu_F/2)||d_i||^2 + eta <vbar, d_i>", lhs,
                         a + b + cc, ro.terms({lhs, a, b, cc}), w));
      } else {
        const double lhs = eta * mu / 2 * di2, a = eta * ip, b = eta / (2 * mu) * yi2;
        out.push_back(le("tmp2", "0 >= -eta<vbar, d_i> + (eta mu_F/2)||d_i||^2 - eta/(2mu_F)||y_i - ybar||^2, as (eta mu_F/2)||d_i||^2 <= eta<vbar, d_i> + eta/(2mu_F)||y_i - ybar||^2",
                         lhs, a + b, ro.terms({lhs, a, b}), w));
      }
    }
  }
  return out;
}
}  // namespace

std::vector<CheckResult> check_eq1(const RunInstance& r, const PaperConstants& c) {
  const auto ro = rounding(r, c);
  const double eta = r.options.step_size;
  return per_step(r, [&](const StepTerms& s) {
    const double lhs = eta * s.ip_grad_dbar, dV = s.V_next - s.V_t, q = c.L * eta * eta / 2 * s.dbar2;
    // The proof's first line has <grad V, thetabar^{t+1} - thetabar^t>; replacing the increment by
    // eta dbar^t (the average-tracking identity) is exact up to the computed residual delta plus its
    // rounding, which moves both sides by at most (||grad V|| + L ||eta dbar||) (delta + 4u size).
    const double delta = s.mean_step_residual + 4 * u * s.mean_step_size;
    const double tol = ro.terms({lhs, s.V_next, s.V_t, q}) + 2 * ro.eV + (s.grad_at_mean_norm + c.L * eta * std::sqrt(s.dbar2)) * delta;
    // Checked as "minus the second-order remainder <= its bound": the ratio is the tightness of
    // the paper's L along the realised step (both sides of the printed form can be negative).
    return le("eq1", "eta <grad V(thetabar^t), dbar^t> - (V(thetabar^{t+1}) - V(thetabar^t)) <= (L eta^2/2)||dbar^t||^2", lhs - dV, q, tol,
              where(r, s.t) + "; V(thetabar^{t+1}) - V(thetabar^t) = " + num(dV) + ", (L eta^2/2)||dbar||^2 = " + num(q));
  });
}

std::vector<CheckResult> check_tmp1(const RunInstance& r, const PaperConstants& c) { return tmp12(r, c, false); }
std::vector<CheckResult> check_tmp2(const RunInstance& r, const PaperConstants& c) { return tmp12(r, c, true); }

std::vector<CheckResult> check_eq2(const RunInstance& r, const PaperConstants& c) {
  const auto ro = rounding(r, c);
  const double eta = r.options.step_size, mu = c.mu_F;
  return per_step(r, [&](const StepTerms& s) {
    const double lhs = eta * mu / (2 * s.n) * s.d2, a = eta * s.ip_vbar_dbar, b = eta / (2 * s.n * mu) * s.y_cons;
    return le("eq2", "(eta mu_F/(2n))||d||^2 <= eta <vbar, dbar> + eta/(2n mu_F)||y - 1 ybar||^2 (eq2 rearranged)", lhs, a + b,
              ro.terms({lhs, a, b}), where(r, s.t));
  });
}

std::vector<CheckResult> check_eq3_arithmetic(const RunInstance& r, const PaperConstants& c) {
  const double eta = r.options.step_size, mu = c.mu_F, n = static_cast<double>(r.W.rows()), gamma_free = mu / 8;
  const double a = eta * mu, b = 2 * gamma_free * eta, q = 2 * c.L * eta * eta;
  const double lhs = eta * mu / (8 * n), rhs = (a - b - q) / (4 * n);
  // Floating constants: each side a few rounded operations on terms of size |a|, |b|, |q| (at
  // eta = mu_F/(8L) exactly the two sides are equal, so rounding must not decide): 8 u sum / (4n).
  return {le("ascent: eq (3) arithmetic", "(eta mu_F - 2 gamma eta - 2 L eta^2)/(4n) >= eta mu_F/(8n) with gamma = mu_F/8",
             lhs, rhs, 8 * u * (a + b + q) / (4 * n), r.description + "; " + ascent_condition(r, c).witness, CheckKind::Arithmetic)};
}

std::vector<CheckResult> check_eq3(const RunInstance& r, const PaperConstants& c) {
  return ascent_detail::conditional(r, c, "eq3", false, [&](const std::string& l) { return eq3(r, c, l); });
}
std::vector<CheckResult> check_eq3_outside(const RunInstance& r, const PaperConstants& c) {
  return ascent_detail::conditional(r, c, "eq3", true, [&](const std::string& l) { return eq3(r, c, l); });
}

std::vector<CheckResult> check_eq4(const RunInstance& r, const PaperConstants& c) {
  const auto ro = rounding(r, c);
  const double eta = r.options.step_size, mu = c.mu_F, G2 = c.G * c.G, L2 = c.L * c.L;
  return per_step(r, [&](const StepTerms& s) {
    const double lhs = eta * mu / (8 * s.n * G2) * s.sum_grad2;
    const double r1 = eta * mu / (4 * s.n) * s.d2, r2 = 3 * eta / (4 * s.n * mu) * s.y_cons, r3 = 3 * eta / (4 * mu) * s.err_mean2,
                 r4 = 3 * L2 * eta / (4 * s.n * mu) * s.theta_cons;
    return le("eq4",
              "(eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 <= (eta mu_F/(4n))||d||^2 + (3eta/(4n mu_F))||y - 1 ybar||^2 + (3eta/(4mu_F))||vbar - grad V(thetabar)||^2 + (3L^2 eta/(4n mu_F))||theta - 1 thetabar||^2",
              lhs, r1 + r2 + r3 + r4, ro.terms({lhs, r1, r2, r3, r4}) + 3 * eta / (4 * mu) * s.e_err_mean2, where(r, s.t));
  });
}

std::vector<CheckResult> check_eq5(const RunInstance& r, const PaperConstants& c) {
  return ascent_detail::conditional(r, c, "eq5", false, [&](const std::string& l) { return eq5(r, c, l); });
}
std::vector<CheckResult> check_eq5_outside(const RunInstance& r, const PaperConstants& c) {
  return ascent_detail::conditional(r, c, "eq5", true, [&](const std::string& l) { return eq5(r, c, l); });
}

std::vector<CheckResult> check_eq6(const RunInstance& r, const PaperConstants& c) {
  const auto ro = rounding(r, c);
  const double L2 = c.L * c.L;
  return per_step(r, [&](const StepTerms& s) {
    const double a = 2 * L2 / s.n * s.theta_cons, b = 2 * s.err_bar2;
    return le("eq6", "||grad V(thetabar) - vbar||^2 <= (2L^2/n)||theta - 1 thetabar||^2 + 2||gradbar V(theta) - vbar||^2",
              s.err_mean2, a + b, ro.terms({s.err_mean2, a, b}) + s.e_err_mean2 + 2 * s.e_err_bar2, where(r, s.t));
  });
}

std::vector<CheckResult> check_eq6_fact(const RunInstance& r, const PaperConstants& c) {
  const auto ro = rounding(r, c);
  const double L2 = c.L * c.L;
  return per_step(r, [&](const StepTerms& s) {
    const double rhs = L2 / s.n * s.theta_cons;
    // lhs is the squared norm of a difference of two exact gradients (allowance e_gap, ascent_terms.hpp).
    return le("ascent: eq (6) fact", "||grad V(thetabar) - gradbar V(theta)||^2 <= (L^2/n)||theta - 1 thetabar||^2", s.gap_mean_bar2,
              rhs, ro.terms({s.gap_mean_bar2, rhs}) + s.e_gap, where(r, s.t));
  });
}

std::vector<CheckResult> check_tmp3(const RunInstance& r, const PaperConstants& c) {
  return ascent_detail::conditional(r, c, "tmp 3", false, [&](const std::string& l) { return tmp3(r, c, l); });
}
std::vector<CheckResult> check_tmp3_outside(const RunInstance& r, const PaperConstants& c) {
  return ascent_detail::conditional(r, c, "tmp 3", true, [&](const std::string& l) { return tmp3(r, c, l); });
}

}  // namespace mdnpg::proofs_checks

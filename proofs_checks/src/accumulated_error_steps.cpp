// The proofs of Lemmas `accumulated Error Y` and `accumulatedErrorX` (Sections `proof lemma
// accumulated error Y`, `proof lemma accumulated X`) as chains: their inequalities in expectation
// are the lemmas' own statements (`error accumulated Y`, `accumulatedErrorX`, with the pathwise
// form before substitution `accumulatedErrorX: pathwise` and the lemmas they invoke: `Error Y`,
// `lemma6a`, `lemma6b`, `eq v2`, `eq Y1`); what the proofs add are steps on constants, each a
// statement here with the run's constants (Structural evidence: each is true for every input meeting
// the premises, with the reason in its note; they check the printed arithmetic; q = (3+rho^2)/4 for Error Y,
// q = (1+rho^2)/2 for eq tmp1, kappa_F = G/mu_F):
//   error accumulated Y: step lemma6b constants   1/(1-q) (8, 216, 144) = (32, 864, 576)/(1-rho^2)
//   error accumulated Y: step A_1                 the terms collected after steps (a), (b) equal A_1 as printed
//   error accumulated Y: step last                864 + 768 beta <= 1632 and 576 G^2/mu_F^2 + 384 beta <= 960
//   G^2/mu_F^2
//                                                 (beta < 1 and beta <= kappa_F^2)
//   eq tmp1: step coefficient                     G^2 eta^2/(mu_F^2 (1-rho^2)) <= ((1+rho^2)/2) 2 eta^2
//   kappa_F^2/(1-rho^2)^2 accumulatedErrorX: step lemma6a constants     1/(1-q) q 2 eta^2 kappa_F^2/(1-rho^2)^2 <= 4
//   G^2 eta^2/(mu_F^2 (1-rho^2)^3)
//                                                 and 1/(1-q) 4 eta^2/(mu_F^2 (1-rho^2)) = 8 eta^2/(mu_F^2 (1-rho^2)^2)
//   accumulatedErrorX: step 1/2                   8 eta^2/(mu_F^2 (1-rho^2)^2) 1632 Phi^2/(1-rho^2)^2 <= 1/2
//   accumulatedErrorX: step 5                     4 G^2 eta^2/(mu_F^2 (1-rho^2)^3) + 8 eta^2 960 Phi^2 G^2
//   eta^2/(mu_F^4 (1-rho^2)^4)
//                                                 <= 5 G^2 eta^2/(mu_F^2 (1-rho^2)^3)
// The last two are claimed for eta below the lemma's bound mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2 + Phi^2))):
// evaluated at that bound and at the run's eta when inside (NotApplicable, with the values, outside).
#include <algorithm>
#include <cmath>

#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

std::vector<std::string> accumulated_error_step_labels() {
  return {"error accumulated Y: step lemma6b constants",
          "error accumulated Y: step A_1",
          "error accumulated Y: step last",
          "eq tmp1: step coefficient",
          "accumulatedErrorX: step lemma6a constants",
          "accumulatedErrorX: step 1/2",
          "accumulatedErrorX: step 5"};
}

namespace {
/// Why each step cannot fail for inputs meeting the lemmas' premises (rho < 1, 0 <= beta < 1,
/// kappa_F >= 1, eta below the bound): they check the printed arithmetic, so a wrong number in
/// the text fails them, and nothing else can.
std::string why_structural(const std::string& label) {
  if (label == "error accumulated Y: step lemma6b constants")
    return "4 (8, 216, 144) = (32, 864, 576): arithmetic of the printed numbers, true for every rho < 1";
  if (label == "error accumulated Y: step A_1")
    return "the collected terms and the printed A_1 are the same polynomial in (n, rho, nubar^2, B, beta, T): true "
           "for every input";
  if (label == "error accumulated Y: step last")
    return "864 + 768 beta <= 1632 for beta <= 1 and 384 beta <= 384 G^2/mu_F^2 for beta <= kappa_F^2: true for every "
           "beta < 1 (kappa_F >= 1)";
  if (label == "eq tmp1: step coefficient")
    return "the ratio of the sides is (1-rho^2)/(1+rho^2) <= 1: true for every rho < 1 (tight at rho = 0)";
  if (label == "accumulatedErrorX: step lemma6a constants")
    return "2 (1+rho^2) <= 4 and the c-coefficient an identity: true for every rho <= 1";
  if (label == "accumulatedErrorX: step 1/2")
    return "at the bound it is 8 (1-rho^2)^2 Phi^2/(1000 kappa_F^2 (L^2 + Phi^2)) <= 8/1000: true for every input, "
           "so also below the bound";
  return "at the bound the second term is at most 7680/1632000 of the first's scale: true for every input below the "
         "bound";
}
CheckResult structural_step(CheckResult r) {
  if (r.kind != CheckKind::Identity) r.kind = CheckKind::Arithmetic;
  const std::string why = why_structural(r.label);
  return as_structural(std::move(r), why);
}
}  // namespace

std::vector<CheckResult> check_accumulated_error_steps(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double rho2 = c.rho * c.rho, om = 1 - rho2;
  const std::string w = r.description + ", rho = " + format_general(c.rho) + ", Phi^2 = " + format_general(c.Phi2) +
                        ", mu_F = " + format_general(c.mu_F) + ", G = " + format_general(c.G);
  if (!(rho2 < 1)) {
    for (const auto& l : accumulated_error_step_labels())
      out.push_back(not_applicable(l, "steps on constants with 1/(1-rho^2)", CheckKind::Arithmetic, w + " (rho = 1)"));
    return out;
  }
  const double eta = r.options.step_size, beta = r.options.momentum, n = c.n, B = r.options.batch_size;
  const double T = static_cast<double>(r.states.size()) - 1, m2 = c.mu_F * c.mu_F, G2 = c.G * c.G, P = c.Phi2;
  const double k2 = c.kappa_F * c.kappa_F, nu2 = c.nubar2_path;
  // Sums of a dozen products of constants: rounding_tolerance(24, the larger side).
  auto le = [&](const std::string& label, const std::string& eq, double lhs, double rhs, const std::string& wx) {
    out.push_back(structural_step(check_le(label, eq, lhs, rhs, rounding_tolerance(24, std::max(lhs, rhs)), wx)));
  };
  auto id = [&](const std::string& label, const std::string& eq, double lhs, double rhs, const std::string& wx) {
    out.push_back(
        structural_step(check_identity(label, eq, lhs, rhs, rounding_tolerance(24, std::max(std::abs(lhs), rhs)), wx)));
  };
  // Lemma 6b on Error Y: q = (3+rho^2)/4, 1/(1-q) = 4/(1-rho^2).
  const double qy = (3 + rho2) / 4;
  id("error accumulated Y: step lemma6b constants",
     "1/(1-q) (8 + 216 + 144), q = (3+rho^2)/4, = (32 + 864 + 576)/(1-rho^2)", (8 + 216 + 144) / (1 - qy),
     (32 + 864 + 576) / om, w);
  // A_1 from its pieces: (4/(1-rho^2)) (n rho^2 nu^2/B + rho^2 ||grad V(theta^0)||^2) + 32 n T beta^2 nu^2/(1-rho^2)^2
  // + (32 beta^2/(1-rho^2)^2)(n nu^2/(beta B) + 2 n beta T nu^2), against the printed A_1.
  const double g0 =
      r.states.front().exact.grad_local.cols() == r.W.rows() ? r.states.front().exact.grad_local.squaredNorm() : 0.0;
  const double pieces = 4 / om * (n * rho2 * nu2 / B + rho2 * g0) + 32 * n * T * beta * beta * nu2 / (om * om) +
                        (beta > 0 ? 32 * beta * beta / (om * om) * (n * nu2 / (beta * B) + 2 * n * beta * T * nu2) : 0);
  const double A1 = 4 * n * rho2 * nu2 / (B * om) + 32 * n * T * beta * beta * nu2 / (om * om) +
                    32 * n * beta * nu2 / (B * om * om) + 64 * n * T * nu2 * beta * beta * beta / (om * om) +
                    4 * rho2 / om * g0;
  id("error accumulated Y: step A_1", "the terms collected after steps (a), (b) = A_1 as printed", pieces, A1,
     w + ", beta = " + format_general(beta) + ", B = " + format_general(B) + ", T = " + format_general(T) +
         ", nubar^2 = " + format_general(nu2));
  // Coefficient by coefficient, as printed (of sum cons(theta) and of sum ||d||^2).
  le("error accumulated Y: step last",
     "864 Phi^2 + 768 beta Phi^2 <= 1632 Phi^2 (the coefficient of sum cons(theta^t))", (864 + 768 * beta) * P,
     1632 * P, w + ", beta = " + format_general(beta));
  le("error accumulated Y: step last",
     "576 Phi^2 G^2 eta^2/mu_F^2 + 384 beta eta^2 Phi^2 <= 960 Phi^2 G^2 eta^2/mu_F^2 (the coefficient of sum "
     "||d^t||^2)",
     (576 * G2 / m2 + 384 * beta) * P * eta * eta, 960 * P * G2 * eta * eta / m2,
     w + ", beta = " + format_general(beta));
  // eq tmp1 and Lemma 6a: q = (1+rho^2)/2, 1/(1-q) = 2/(1-rho^2).
  const double qx = (1 + rho2) / 2, e2 = eta * eta;
  le("eq tmp1: step coefficient",
     "G^2 eta^2/(mu_F^2 (1-rho^2)) <= ((1+rho^2)/2) 2 eta^2 kappa_F^2/(1-rho^2)^2 (2/(1+rho^2) <= 2/(1-rho^2))",
     G2 * e2 / (m2 * om), qx * 2 * e2 * k2 / (om * om), w);
  le("accumulatedErrorX: step lemma6a constants",
     "1/(1-q) q 2 eta^2 kappa_F^2/(1-rho^2)^2 + 1/(1-q) 4 eta^2/(mu_F^2 (1-rho^2)) <= 4 G^2 eta^2/(mu_F^2 (1-rho^2)^3) "
     "+ 8 eta^2/(mu_F^2 (1-rho^2)^2)",
     qx * 2 * e2 * k2 / (om * om) / (1 - qx) + 4 * e2 / (m2 * om) / (1 - qx),
     4 * G2 * e2 / (m2 * om * om * om) + 8 * e2 / (m2 * om * om), w);
  // The two steps claimed below the lemma's step-size bound.
  const double eta_b = c.mu_F * om * om * om / (c.kappa_F * std::sqrt(1632000 * (c.L * c.L + P)));
  const auto half = [&](double e) { return 8 * e * e / (m2 * om * om) * 1632 * P / (om * om); };
  const auto five = [&](double e) {
    return (4 * G2 * e * e / (m2 * om * om * om) + 8 * e * e / (m2 * om * om) * 960 * P * G2 * e * e / (m2 * om * om)) /
           (5 * G2 * e * e / (m2 * om * om * om));
  };
  const std::string wb =
      w + ", the bound mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2 + Phi^2))) = " + format_general(eta_b);
  le("accumulatedErrorX: step 1/2", "8 eta^2/(mu_F^2 (1-rho^2)^2) 1632 Phi^2/(1-rho^2)^2 <= 1/2, at the bound",
     half(eta_b), 0.5, wb);
  le("accumulatedErrorX: step 5",
     "(4 G^2 eta^2/(mu_F^2 (1-rho^2)^3) + 8 eta^2 960 Phi^2 G^2 eta^2/(mu_F^4 (1-rho^2)^4)) / (5 G^2 eta^2/(mu_F^2 "
     "(1-rho^2)^3)) <= 1, at the bound",
     five(eta_b), 1.0, wb);
  if (eta < eta_b) {
    le("accumulatedErrorX: step 1/2", "the same at the run's eta", half(eta), 0.5,
       wb + ", eta = " + format_general(eta));
    le("accumulatedErrorX: step 5", "the same at the run's eta", five(eta), 1.0, wb + ", eta = " + format_general(eta));
  } else {
    const std::string why = wb + ", eta = " + format_general(eta) + ": above the bound, where the step is not claimed";
    out.push_back(not_applicable("accumulatedErrorX: step 1/2", "the same at the run's eta", CheckKind::Arithmetic, why,
                                 half(eta), 0.5));
    out.push_back(not_applicable("accumulatedErrorX: step 5", "the same at the run's eta", CheckKind::Arithmetic, why,
                                 five(eta), 1.0));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

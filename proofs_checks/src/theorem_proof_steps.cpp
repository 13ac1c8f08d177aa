// The proof of Theorem `main result` (Section "Proof of Theorem main result") from the lemmas to
// the 8-term bound, as the chain of its coefficient steps: each printed inequality between
// coefficients that the proof derives from the conditions on eta and beta, evaluated at (eta,
// beta) inside the conditions (eta = f eta_max for f in {1e-3, 1/2, 0.999}, beta in {beta_min(eta),
// sqrt(beta_min/n), 0.999/n} when beta_min(eta) < 1/n) with each run's path-local constants
// (the global ones have eta_max = 0). The steps (kappa = kappa_F = G/mu_F, g = 1 - rho^2):
//   (i)   912 Phi^2 eta^2 G^2/(n^2 beta mu_F^2) <= G^2/(2n)
//   (ii)  1824 Phi^2 G^2/(beta n^2 mu_F^2) + 82 G^2 L^2/(n mu_F^2) <= g^6 G^2/(100 n kappa^2 eta^2)
//   (iii) (10 G^2/(n mu_F^2)) 960 Phi^2 kappa^2 eta^2/g^2 <= G^2/(4n)
//   (iv)  g^6 G^2/(100 n kappa^2 eta^2) + 16320 G^2 Phi^2/(n mu_F^2 g^2) <= g^4 G^2/(50 n kappa^2 eta^2)
//   (v)   (g^4 G^2/(50 n kappa^2 eta^2)) 10 G^2 eta^2/(mu_F^2 g^3) <= G^2/(5n)
//   (vi)  (g^4 G^2/(50 n kappa^2 eta^2)) 16 eta^2/(mu_F^2 g^2) <= 16 G^2/(50 n mu_F^2)   (per unit of A_1)
//   (vii) 10 + 16/50 <= 11   (the A_1 coefficients collected)
//   (last) the bound as the proof's last-but-one line, 8 G^2 Delta/(T eta mu_F) + 76 nubar^2 kappa^2/(n T beta B)
//          + 152 beta nubar^2 kappa^2/n + 11 G^2 A_1/(n T mu_F^2) with A_1 of Lemma `accumulated Error Y`,
//          equals the Theorem's eight terms (TheoremConstants::bound_terms): the expansion is an identity.
#include <algorithm>
#include <cmath>

#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::proofs_checks {

std::vector<ProofStepLabel> theorem_step_labels() {
  const std::string p = "proof of Theorem main result, ";
  return {{"main result: step (i)", p + "912 Phi^2 eta^2 G^2/(n^2 beta mu_F^2) <= G^2/(2n)"},
          {"main result: step (ii)", p + "the theta-consensus coefficient <= g^6 G^2/(100 n kappa^2 eta^2)"},
          {"main result: step (iii)", p + "the d coefficient of error accumulated Y <= G^2/(4n)"},
          {"main result: step (iv)", p + "the theta-consensus coefficients <= g^4 G^2/(50 n kappa^2 eta^2)"},
          {"main result: step (v)", p + "accumulatedErrorX's d term <= G^2/(5n)"},
          {"main result: step (vi)", p + "accumulatedErrorX's A_1 term <= 16 A_1 G^2/(50 n mu_F^2)"},
          {"main result: step (vii)", p + "10 + 16/50 <= 11"},
          {"main result: step last", p + "the last-but-one line expands to the eight terms"}};
}

std::vector<CheckResult> check_theorem_proof_steps(const TheoremConstants& k, const std::string& witness, double B,
                                                   double T) {
  std::vector<std::pair<double, double>> at;  // (eta, beta) inside the conditions
  for (double f : {1e-3, 0.5, 0.999}) {
    const double eta = f * k.eta_max, bmin = k.beta_min(eta), bmax = k.beta_max();
    if (bmin < bmax)
      for (double beta : {bmin, std::sqrt(bmin * bmax), 0.999 * bmax}) at.emplace_back(eta, beta);
  }
  return check_theorem_proof_steps_at(k, witness, B, T, at);
}

std::vector<CheckResult> check_theorem_proof_steps_at(const TheoremConstants& k, const std::string& witness, double B,
                                                      double T, const std::vector<std::pair<double, double>>& at) {
  std::vector<CheckResult> out;
  const double g = 1 - k.rho * k.rho, G2 = k.G * k.G, mu2 = k.mu_F * k.mu_F, k2 = k.kappa_F * k.kappa_F;
  const double n = k.n, Phi2 = k.Phi2, L2 = k.L * k.L;
  if (!(k.eta_max > 0) || !(g > 0)) {
    for (const auto& s : theorem_step_labels())
      out.push_back(not_applicable(
          s.label, s.printed, CheckKind::Arithmetic,
          witness + " (" + k.form + " constants: no admissible eta, eta_max = " + format_value(k.eta_max) + ")"));
    return out;
  }
  // Each side is a product of at most a dozen rounded factors: m = 24 on the larger side.
  auto le = [&](const std::string& label, const std::string& eq, double lhs, double rhs, const std::string& w) {
    out.push_back(check_le(label, eq, lhs, rhs, rounding_tolerance(24, std::max(std::abs(lhs), std::abs(rhs))), w));
  };
  const auto labels = theorem_step_labels();
  for (const auto& [eta, beta] : at) {
    const double e2 = eta * eta, bmin = k.beta_min(eta), bmax = k.beta_max();
    {
      const std::string w = witness + "; " + k.form + " constants, eta = " + format_value(eta / k.eta_max) +
                            " eta_max = " + format_value(eta) + ", beta = " + format_value(beta) + " (interval [" +
                            format_value(bmin) + ", " + format_value(bmax) + "))";
      le(labels[0].label, labels[0].printed, 912 * Phi2 * e2 * G2 / (n * n * beta * mu2), G2 / (2 * n), w);
      le(labels[1].label, labels[1].printed, 1824 * Phi2 * G2 / (beta * n * n * mu2) + 82 * G2 * L2 / (n * mu2),
         std::pow(g, 6) * G2 / (100 * n * k2 * e2), w);
      le(labels[2].label, labels[2].printed, 10 * G2 / (n * mu2) * 960 * Phi2 * k2 * e2 / (g * g), G2 / (4 * n), w);
      le(labels[3].label, labels[3].printed,
         std::pow(g, 6) * G2 / (100 * n * k2 * e2) + 16320 * G2 * Phi2 / (n * mu2 * g * g),
         std::pow(g, 4) * G2 / (50 * n * k2 * e2), w);
      le(labels[4].label, labels[4].printed,
         std::pow(g, 4) * G2 / (50 * n * k2 * e2) * 10 * G2 * e2 / (mu2 * g * g * g), G2 / (5 * n), w);
      le(labels[5].label, labels[5].printed, std::pow(g, 4) * G2 / (50 * n * k2 * e2) * 16 * e2 / (mu2 * g * g),
         16 * G2 / (50 * n * mu2), w);
      le(labels[6].label, labels[6].printed, 10 + 16.0 / 50, 11, w);
      // The expansion: A_1 (Lemma accumulated Error Y) with this run's nubar^2, Delta, ||gradtilde V(theta^0)||^2.
      const double nu = k.nubar2, r2 = k.rho * k.rho;
      const double A1 = 4 * n * r2 * nu / (B * g) + 32 * n * T * beta * beta * nu / (g * g) +
                        32 * n * beta * nu / (B * g * g) + 64 * n * T * nu * beta * beta * beta / (g * g) +
                        4 * r2 / g * k.grad0_norm2;
      const double printed = 8 * G2 * k.delta / (T * eta * k.mu_F) + 76 * nu * k2 / (n * T * beta * B) +
                             152 * beta * nu * k2 / n + 11 * G2 * A1 / (n * T * mu2);
      const double terms = k.bound(eta, beta, B, T);
      out.push_back(check_identity(labels[7].label, labels[7].printed, printed, terms,
                                   rounding_tolerance(60, std::max(printed, terms)), w));
    }
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

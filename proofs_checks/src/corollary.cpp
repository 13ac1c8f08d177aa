// Corollary `corollary`: with eta = mu_F n^{2/3}/(kappa_F sqrt(L^2+Phi^2) T^{1/3}),
// beta = n^{1/3}/T^{2/3}, B = ceil(T^{1/3}/n^{2/3}), for all T > 1632000^{3/2} n^2/(1-rho^2)^9,
//   E||grad V||^2 <= (8 Delta kappa_F^3 sqrt(L^2 + Phi) + 228 nubar^2 kappa_F^2)/(nT)^{2/3}
//     + 44 rho^2 kappa_F^2 ||gradtilde V(theta^0)||^2/((1-rho^2) nT)
//     + 396 kappa_F^2 nubar^2 n^{2/3}/((1-rho^2)^2 T^{4/3}) + 1056 nubar^2 kappa_F^2 n/((1-rho^2)^2 T^2).
// Checks on constants: the choices satisfy the Theorem's conditions (which the Corollary invokes;
// also the proof's own eta), the Theorem's bound at the choices is below the Corollary's bound,
// and the proof's lines one by one (corollary_step_labels). Note the printed
// statement uses sqrt(L^2 + Phi^2) in eta but sqrt(L^2 + Phi) in the bound (and the proof uses
// sqrt(L^2 + Phi) in eta): the bound is checked as printed and with the consistent term.
// T ranges over the threshold times 1 + 1e-9, 10, 1e3, 1e6 (the Corollary claims all T above it).
#include <cmath>

#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {
namespace {
const double kThresholdFactors[] = {1 + 1e-9, 10.0, 1e3, 1e6};
CheckResult arithmetic(CheckResult r) {
  r.kind = CheckKind::Arithmetic;
  r.evidence = Evidence::Condition;  // arithmetic on the constants and the printed formulas
  return r;
}
}  // namespace

std::vector<CheckResult> check_corollary_conditions(const TheoremConstants& k, const std::string& witness) {
  std::vector<CheckResult> out;
  if (!(k.eta_max > 0)) return out;  // no admissible step size at all: reported by `main result: invoked conditions`
  for (double f : kThresholdFactors) {
    const double T = f * k.corollary_T_min;
    const auto ch = corollary_choice(k, T);
    const std::string w = witness + "; " + k.form + " constants, T = " + format_value(T) + " (threshold x " +
                          format_value(f) + "), eta = " + format_value(ch.eta) + ", beta = " + format_value(ch.beta) +
                          ", B = " + format_value(ch.B);
    // Rounding: eta_max and eta each carry a few relative ulps; the comparison at T just above the
    // threshold has relative room (1 + 1e-9)^{1/3} - 1 ~ 3e-10, far above them.
    out.push_back(check_condition("corollary: theorem conditions",
                                  "eta(T) < mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2+Phi^2)))", ch.eta, k.eta_max,
                                  w));
    out.push_back(check_condition("corollary: theorem conditions",
                                  "1632000 (L^2+Phi^2) kappa_F^2 eta^2/(n mu_F^2 (1-rho^2)^6) <= beta(T)",
                                  k.beta_min(ch.eta), ch.beta, w));
    out.push_back(check_condition("corollary: theorem conditions", "beta(T) < 1/n", ch.beta, k.beta_max(), w));
    // The proof substitutes another eta, with sqrt(L^2 + Phi): at the threshold it is below
    // eta_max only when Phi < 1 (eta_proof/eta_max = sqrt((L^2 + Phi^2)/(L^2 + Phi)) (T_min/T)^{1/3}).
    const double eta_proof = corollary_proof_choice(k, T).eta;
    out.push_back(check_condition("corollary: theorem conditions",
                                  "eta_proof(T) < mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2+Phi^2))), the proof's "
                                  "eta with sqrt(L^2 + Phi)",
                                  eta_proof, k.eta_max, w + ", eta_proof = " + format_value(eta_proof)));
  }
  return out;
}

std::vector<CheckResult> check_corollary_bound(const TheoremConstants& k, const std::string& witness, bool as_printed) {
  std::vector<CheckResult> out;
  if (!(k.eta_max > 0)) return out;
  const std::string label = as_printed ? "corollary" : "corollary (first term with Phi^2)";
  for (double f : kThresholdFactors) {
    const double T = f * k.corollary_T_min;
    const auto ch = corollary_choice(k, T);
    const double theorem = k.bound(ch.eta, ch.beta, ch.B, T);
    const double corollary = as_printed ? corollary_bound_as_printed(k, T) : corollary_bound_consistent(k, T);
    // Both sides are sums of at most eight positive terms of at most 12 operations each (products,
    // quotients, pow and sqrt to within an ulp), the Corollary's choices 10 more: m = 8 (12 + 10) + 8.
    out.push_back(arithmetic(check_le(label, "Theorem bound at the Corollary's choices <= Corollary bound", theorem,
                                      corollary, rounding_tolerance(8 * 22 + 8, std::max(theorem, corollary)),
                                      witness + "; " + k.form + " constants, T = " + format_value(T) +
                                          " (threshold x " + format_value(f) + "), Delta<=" + format_value(k.delta) +
                                          ", nubar^2=" + format_value(k.nubar2))));
  }
  return out;
}

std::vector<ProofStep> corollary_step_labels() {
  const std::string p = "proof of Corollary corollary, ";
  return {
      {"corollary: step 1", p + "8 Delta G^2/(eta T mu_F) = 8 Delta kappa_F^3 sqrt(L^2 + Phi)/(nT)^{2/3}", true},
      {"corollary: step 2", p + "76 nubar^2 kappa_F^2/(n beta T B) <= 76 nubar^2 kappa_F^2/(nT)^{2/3}", false},
      {"corollary: step 3", p + "152 beta nubar^2 kappa_F^2/n = 152 nubar^2 kappa_F^2/(nT)^{2/3}", true},
      {"corollary: step 4",
       p + "44 rho^2 nubar^2 kappa_F^2/(B T (1-rho^2)) <= 44 rho^2 nubar^2 kappa_F^2 n^{2/3}/((1-rho^2)^2 T^{4/3})",
       false},
      {"corollary: step 5",
       p + "352 beta^2 nubar^2 kappa_F^2/(1-rho^2)^2 <= 352 nubar^2 kappa_F^2 n^{2/3}/((1-rho^2)^2 T^{4/3})", false},
      {"corollary: step 6",
       p + "352 beta nubar^2 kappa_F^2/(B T (1-rho^2)^2) <= 352 nubar^2 kappa_F^2 n/((1-rho^2)^2 T^2)", false},
      {"corollary: step 7", p + "704 nubar^2 kappa_F^2 beta^3/(1-rho^2)^2 = 704 nubar^2 kappa_F^2 n/((1-rho^2)^2 T^2)",
       true},
      {"corollary: step collect",
       p + "the right-hand sides and the eighth term, collected, <= the Corollary's bound (76 + 152 = 228, "
           "44 rho^2 + 352 <= 396, 352 + 704 = 1056)",
       false},
      {"corollary: chain", p + "the Theorem's eight terms at the proof's choices <= the Corollary's bound", false}};
}

namespace {
/// Why each step of the Corollary's proof holds for every input with rho < 1 and B the printed
/// ceiling: they check the printed algebra, so a wrong exponent or number fails them.
std::string corollary_step_why(std::size_t k) {
  switch (k) {
    case 0: return "an identity in (Delta, G, mu_F, n, T) given the proof's eta and kappa_F = G/mu_F";
    case 1:
      return "B >= T^{1/3}/n^{2/3} (the ceiling): holds for every T, n; fails only without the ceiling's lower bound";
    case 2: return "beta = n^{1/3}/T^{2/3}: an identity";
    case 3: return "B >= T^{1/3}/n^{2/3} and 1/(1-rho^2) <= 1/(1-rho^2)^2: holds for every rho < 1";
    case 4: return "beta^2 = n^{2/3}/T^{4/3}: an identity printed as <=";
    case 5: return "B >= T^{1/3}/n^{2/3}: holds for every T, n";
    case 6: return "beta^3 = n/T^2: an identity";
    case 7: return "44 rho^2 + 352 <= 396 for rho <= 1; the other coefficients are sums of the printed numbers";
    default: return "the composition of steps 1 to collect: holds whenever they do";
  }
}
}  // namespace

CorollaryChoice corollary_proof_choice(const TheoremConstants& k, double T) {
  // The proof's eta has sqrt(L^2 + Phi) (the statement's has sqrt(L^2 + Phi^2): that difference
  // is `corollary (first term with Phi^2)`'s, not a second finding); beta and B as printed.
  auto ch = corollary_choice(k, T);
  ch.eta = k.mu_F * std::pow(k.n, 2.0 / 3) / (k.kappa_F * std::sqrt(k.L * k.L + std::sqrt(k.Phi2)) * std::cbrt(T));
  return ch;
}

std::vector<CheckResult> check_corollary_proof_steps_at(const TheoremConstants& k, const std::string& witness, double T,
                                                        const CorollaryChoice& ch) {
  std::vector<CheckResult> out;
  const auto labels = corollary_step_labels();
  const double g = 1 - k.rho * k.rho, n = k.n, r2 = k.rho * k.rho, k2 = k.kappa_F * k.kappa_F, nu = k.nubar2;
  const double root = std::sqrt(k.L * k.L + std::sqrt(k.Phi2));  // sqrt(L^2 + Phi), as the proof prints it
  const double nT23 = std::pow(n * T, 2.0 / 3), n23T43 = std::pow(n, 2.0 / 3) / std::pow(T, 4.0 / 3);
  const std::string w = witness + "; " + k.form + " constants, T = " + format_value(T) +
                        ", eta = " + format_value(ch.eta) + ", beta = " + format_value(ch.beta) +
                        ", B = " + format_value(ch.B) + ", rho = " + format_value(k.rho);
  const auto terms = k.bound_terms(ch.eta, ch.beta, ch.B, T);
  // The right-hand sides as printed.
  const double rhs[7] = {8 * k.delta * k2 * k.kappa_F * root / nT23,
                         76 * nu * k2 / nT23,
                         152 * nu * k2 / nT23,
                         44 * r2 * nu * k2 / (g * g) * n23T43,
                         352 * nu * k2 / (g * g) * n23T43,
                         352 * nu * k2 / (g * g) * n / (T * T),
                         704 * nu * k2 / (g * g) * n / (T * T)};
  // Each side is a product of at most 12 rounded factors (pow, cbrt and sqrt within an ulp): m = 24.
  for (std::size_t i = 0; i < 7; ++i) {
    const double tol = rounding_tolerance(24, std::max(std::abs(terms[i]), std::abs(rhs[i])));
    auto r = labels[i].identity ? check_identity(labels[i].label, labels[i].reference, terms[i], rhs[i], tol, w)
                                : check_le(labels[i].label, labels[i].reference, terms[i], rhs[i], tol, w);
    r.kind = labels[i].identity ? CheckKind::Identity : CheckKind::Arithmetic;
    out.push_back(as_structural(std::move(r), corollary_step_why(i)));
  }
  double collected = terms[7];
  for (double x : rhs) collected += x;
  const double corollary = corollary_bound_as_printed(k, T);
  // Sums of 8 terms of the sizes above: m = 8 * 24 + 8.
  const double tol = rounding_tolerance(8 * 24 + 8, std::max(std::abs(collected), std::abs(corollary)));
  for (std::size_t i : {7, 8}) {
    auto r = check_le(labels[i].label, labels[i].reference, i == 7 ? collected : k.bound(ch.eta, ch.beta, ch.B, T),
                      corollary, tol, w);
    r.kind = CheckKind::Arithmetic;
    out.push_back(as_structural(std::move(r), corollary_step_why(i)));
  }
  return out;
}

std::vector<CheckResult> check_corollary_proof_steps(const TheoremConstants& k, const std::string& witness) {
  std::vector<CheckResult> out;
  if (!(1 - k.rho * k.rho > 0) || !(k.mu_F > 0) || !std::isfinite(k.Phi2)) {
    for (const auto& s : corollary_step_labels())
      out.push_back(not_applicable(s.label, s.reference, CheckKind::Arithmetic,
                                   witness + " (" + k.form + " constants: rho = " + format_value(k.rho) +
                                       ", Phi^2 = " + format_value(k.Phi2) + ")"));
    return out;
  }
  for (double f : kThresholdFactors) {
    const double T = f * k.corollary_T_min;
    for (auto& r : check_corollary_proof_steps_at(k, witness + " (threshold x " + format_value(f) + ")", T,
                                                  corollary_proof_choice(k, T)))
      out.push_back(std::move(r));
  }
  return out;
}

std::vector<CheckResult> check_steady_state_decreases_in_n(const std::string& family, double (*rho_of_n)(int),
                                                           int n_max, double nubar2, double kappa_F) {
  // Remark after the Theorem: the T-independent terms, at one beta < 1/n_max for every n.
  std::vector<CheckResult> out;
  const double beta = 0.5 / n_max, k2 = kappa_F * kappa_F;
  auto steady = [&](int n) {
    const double g = 1 - rho_of_n(n) * rho_of_n(n);
    return 152 * beta * nubar2 * k2 / n + 352 * beta * beta * nubar2 * k2 / (g * g) +
           704 * nubar2 * k2 * beta * beta * beta / (g * g);
  };
  for (int n = 3; n < n_max; ++n)
    out.push_back(arithmetic(check_le(
        "remark: steady state", "steady-state error(n+1) <= steady-state error(n)", steady(n + 1), steady(n),
        rounding_tolerance(3 * 8 + 2 + 6, steady(n)),  // three terms of <= 8 operations, two sums; rho(n): 6
        family + ", n = " + std::to_string(n) + " -> " + std::to_string(n + 1) + ", rho = " +
            format_value(rho_of_n(n)) + " -> " + format_value(rho_of_n(n + 1)) + ", beta = " + format_value(beta) +
            ", nubar^2 = " + format_value(nubar2) + ", kappa_F = " + format_value(kappa_F))));
  // "the impact of the graph through rho can be reduced with small beta": the rho term relative to
  // the 1/n term, (352 beta^2/(1-rho^2)^2)/(152 beta/n), decreases as beta decreases (at n_max).
  const double g = 1 - rho_of_n(n_max) * rho_of_n(n_max);
  for (double b : {1e-1, 1e-2, 1e-3}) {
    auto rel = [&](double bb) { return (352 * bb * bb / (g * g) + 704 * bb * bb * bb / (g * g)) / (152 * bb / n_max); };
    out.push_back(arithmetic(check_le(
        "remark: steady state", "rho-term/(1/n-term) at beta/10 <= at beta", rel(b / 10), rel(b),
        rounding_tolerance(20, rel(b)),  // rel: 15 products and quotients, a sum, beta / 10
        family + ", n = " + std::to_string(n_max) + ", beta = " + format_value(b) + " -> " + format_value(b / 10))));
  }
  return out;
}

std::vector<CheckResult> check_linear_speedup_algebra(const std::vector<int>& ns, const std::vector<double>& Ts) {
  std::vector<CheckResult> out;
  for (int n : ns)
    for (double T : Ts) {
      const double base = std::pow(n * T, -2.0 / 3);
      const std::string w =
          "n = " + std::to_string(n) + ", T = " + format_value(T) + (T >= double(n) * n ? "" : " (T < n^2)");
      out.push_back(arithmetic(check_le("remark: linear speedup", "n^{2/3} T^{-4/3} <= (nT)^{-2/3} (T >= n^2)",
                                        std::pow(n, 2.0 / 3) * std::pow(T, -4.0 / 3), base, rounding_tolerance(6, base),
                                        w)));  // two pow and a product a side
      out.push_back(arithmetic(check_le("remark: linear speedup", "n T^{-2} <= (nT)^{-2/3}", n / (T * T), base,
                                        rounding_tolerance(6, base), w)));
      out.push_back(arithmetic(check_le("remark: linear speedup", "(nT)^{-1} <= (nT)^{-2/3}", 1 / (n * T), base,
                                        rounding_tolerance(6, base), w)));
      // Iteration complexity: T(eps) = eps^{-3}/n iterations give (nT)^{-2/3} = eps^2 (identity).
      const double eps = std::sqrt(base);
      out.push_back(arithmetic(check_identity(
          "remark: linear speedup", "(n T(eps))^{-2/3} = eps^2 with T(eps) = eps^{-3}/n",
          std::pow(n * (std::pow(eps, -3.0) / n), -2.0 / 3), eps * eps, 16 * tol::kUnitRoundoff * eps * eps, w)));
    }
  return out;
}

}  // namespace mdnpg::proofs_checks

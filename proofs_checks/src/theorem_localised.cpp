// Theorem `main result` at its own constants under the smallest finite localisation that gives
// them meaning (theorem_checks.hpp, "localised constants"). Globally W_omega = sup Var(omega) =
// +inf for softmax (`assumption 5`), so Phi and the step-size bound are infinite/zero. On the box
// Theta_R = {theta : ||theta||_inf <= R} every constant is finite: for tabular softmax
//   pi(a|s) in [1/(1 + (A-1) e^{2R}), 1/(1 + (A-1) e^{-2R})],
// so a per-decision ratio pi~/pi is at most r_R = (1 + (A-1) e^{2R}) / (1 + (A-1) e^{-2R}),
// omega <= r_R^H, and Var(omega) = E[omega^2] - 1 <= sup omega E[omega] - 1 = r_R^H - 1 (E[omega] = 1).
// The localisation is the box of the run's own largest |theta|: an algorithm projected on it
// would never project, so the run is a run of the localised algorithm.
#include <algorithm>
#include <cmath>

#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::proofs_checks {

double box_omega_variance_bound(int num_actions, double R, int decisions) {
  const double a = num_actions - 1.0;
  const double log_ratio = std::log1p(a * std::exp(2 * R)) - std::log1p(a * std::exp(-2 * R));
  return std::expm1(decisions * log_ratio);
}

double localisation_radius(const RunInstance& r) {
  double R = 0;
  for (const auto& st : r.states) R = std::max(R, st.theta.cwiseAbs().maxCoeff());
  if (r.theta_final.size() > 0) R = std::max(R, r.theta_final.cwiseAbs().maxCoeff());
  return R;
}

bool localisable(const RunInstance& r) {
  return !r.models.factored && r.models.parametrization->kind() == tabular::PolicyKind::TabularSoftmax &&
         !r.models.mdps.empty();
}

TheoremConstants localised_theorem_constants(const PaperConstants& c, const RunInstance& r, double R) {
  auto k = theorem_constants_given_W_omega(
      c, box_omega_variance_bound(r.models.parametrization->num_actions(), R, r.models.mdps.front().horizon()));
  k.form = "localised to ||theta||_inf <= " + format_value(R);
  k.delta = delta_upper_bound(r);
  k.grad0_norm2 = r.states.empty() ? 0.0 : r.states.front().exact.grad_local.squaredNorm();
  return k;
}

std::string localised_constants_text(const TheoremConstants& k, double R, const std::string& which_box) {
  return "constants: the paper's global L, L_g, C_g, G, M, mu_F, kappa_F, nubar^2 <= C_g^2, and W_omega = r_R^H - 1 "
         "= " +
         format_value(k.W_omega) + " (sup Var(omega) on the box ||theta||_inf <= R = " + format_value(R) + ", " +
         which_box + ") so Phi = " + format_value(std::sqrt(k.Phi2)) + ", eta_max = " + format_value(k.eta_max);
}

std::vector<CheckResult> check_theorem_localised_conditions(const RunInstance& r, const PaperConstants& c) {
  const std::string label = "main result: localised step-size condition";
  const std::string eq = "eta < eta_max with the Theorem's constants on the smallest box holding the run";
  if (!localisable(r))
    return {not_applicable(label, eq, CheckKind::Arithmetic,
                           r.description + ": the box bound on Var(omega) is derived for tabular softmax only")};
  const double R = localisation_radius(r);
  const auto k = localised_theorem_constants(c, r, R);
  const double eta = r.options.step_size;
  return {check_condition(label, eq, eta, k.eta_max,
                          r.description + "; " + localised_constants_text(k, R, "the run's own largest |theta|") +
                              "; the run's eta = " + format_value(eta) + " is " + format_value(eta / k.eta_max) +
                              " times eta_max")};
}

Ensemble localised_inside_conditions(const Ensemble& base, double margin, double* R_out) {
  const auto& r0 = base.runs.front();
  // The box: theta^0's largest |entry| plus a margin for the run to move in; eta = eta_max/2 of
  // that box, beta = 1/(2n) in [beta_min(eta), 1/n) (beta_min(eta_max/2) = 1/(4n)), B = 1.
  double R = 0;
  for (double x : r0.theta0) R = std::max(R, std::abs(x));
  R += margin;
  *R_out = R;
  return rerun_inside_conditions(base, localised_theorem_constants(paper_constants(r0), r0, R),
                                 "of the box ||theta||_inf <= " + format_value(R));
}

std::vector<CheckResult> check_theorem_localised_bound(const Ensemble& base) {
  const std::string label = "main result (localised constants)";
  const std::string eq = "E||grad V(theta_out)||^2 <= Theorem bound with the constants of the box holding the runs";
  std::vector<CheckResult> out;
  if (base.runs.size() < 2) return out;
  if (!localisable(base.runs.front()))
    return {not_applicable(label, eq, CheckKind::MonteCarloInequality,
                           base.description + ": the box bound on Var(omega) is derived for tabular softmax only")};
  double R = 0;
  const Ensemble e = localised_inside_conditions(base, kLocalisationMargin, &R);
  const auto& r0 = e.runs.front();
  const auto k = localised_theorem_constants(paper_constants(r0), r0, R);
  const double eta = r0.options.step_size, beta = r0.options.momentum;
  const int B = r0.options.batch_size, T = r0.options.iterations;
  double R_used = 0, change = 0;
  std::vector<double> lhs, rhs;
  const double bound = k.bound(eta, beta, B, T);
  for (const auto& r : e.runs) {
    R_used = std::max(R_used, localisation_radius(r));
    double s = 0;
    for (const auto& rec : r.records) s += rec.grad_norm2_avg;
    lhs.push_back(s / static_cast<double>(r.records.size()));
    rhs.push_back(bound);
    const double first = r.records.front().grad_norm2_avg, last = r.records.back().grad_norm2_avg;
    change = std::max(change, std::abs(last - first) / first);
  }
  const std::string w =
      e.description + "; " + localised_constants_text(k, R, "||theta^0||_inf + " + format_value(kLocalisationMargin)) +
      "; the runs stay in ||theta||_inf <= " + format_value(R_used) + "; over T = " + std::to_string(T) +
      " iterations the measured (1/n) sum_i ||grad V(theta_i^t)||^2 changed by at most " + format_value(change) +
      " relative (a 1% change would need about " + format_value(0.01 / std::max(change, 1e-300) * T) + " iterations)";
  if (!(R_used <= R))
    return {not_applicable(label, eq, CheckKind::MonteCarloInequality, w + " (a run left the box: not localised)")};
  out.push_back(check_mean_le(label, eq, lhs, rhs, w));
  return out;
}

}  // namespace mdnpg::proofs_checks

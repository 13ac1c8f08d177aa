// Theorem `main result` (Section 3): its conditions, the conditions of the lemmas its proof
// invokes, and its bound.
//   Conditions: 0 < eta < mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2+Phi^2))) and
//               1632000 (L^2+Phi^2) kappa_F^2 eta^2/(n mu_F^2 (1-rho^2)^6) <= beta < 1/n.
//   Bound: E||grad V(theta_out)||^2 <= (eight terms, TheoremConstants::bound_terms).
// theta_out is uniform over {theta_i^t : i <= n, t = 0..T}, so E||grad V(theta_out)||^2 =
// E[(1/(n(T+1))) sum_{i,t} ||grad V(theta_i^t)||^2]: exact given the path (IterationRecord::
// grad_norm2_avg is computed with the exact layer); only the path is random, and the expectation
// over paths is estimated by the ensemble with a paired Student-t interval ([MC]).
// Can show: how far the bound is from what runs achieve (its ratio), with every constant; whether
// the paper's own constants admit any step size. Cannot show: the bound for a sup-valued nubar^2
// or W_omega on the path (the path-local values are attained values, optimistic as bounds; the
// global ones are infinite for W_omega); Delta is bracketed from above (B13), which keeps the
// check valid.
#include <algorithm>
#include <cmath>

#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/error.hpp"

namespace mdnpg::proofs_checks {
std::vector<CheckResult> check_theorem_invoked_conditions(const TheoremConstants& k, const std::string& witness) {
  std::vector<CheckResult> out;
  const std::string w = witness + "; " + k.form + " constants: L=" + format_value(k.L) +
                        ", Phi^2=" + format_value(k.Phi2) + ", kappa_F=" + format_value(k.kappa_F) +
                        ", rho=" + format_value(k.rho);
  // An admissible step size exists: eta_max > 0 (fails when W_omega = +inf makes Phi infinite).
  CheckResult exists;
  exists.label = k.form == "global" ? "main result: conditions (global constants)" : "main result: invoked conditions";
  exists.equation = "0 < eta_max = mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2+Phi^2)))";
  exists.kind = CheckKind::Arithmetic;
  exists.lhs = 0;
  exists.rhs = k.eta_max;
  exists.slack = k.eta_max;
  // lhs / rhs = 0 / eta_max: 0 when an eta exists, +inf when eta_max = 0 (a failed condition
  // reads ratio > 1 like every other failure, not 0).
  exists.ratio = k.eta_max > 0 ? 0.0 : INFINITY;
  exists.verdict = k.eta_max > 0 ? Verdict::Holds : Verdict::Fails;
  exists.witness = w + " (eta_max = " + format_value(k.eta_max) + ")";
  out.push_back(exists);
  if (!(k.eta_max > 0) || k.form == "global") return out;
  out.push_back(check_condition("main result: invoked conditions", "eta_max(Theorem) <= mu_F/(8L) (Lemma ascent)",
                                k.eta_max, k.eta_max_ascent, w));
  out.push_back(
      check_condition("main result: invoked conditions",
                      "eta_max(Theorem) <= mu_F (1-rho^2)/(24 sqrt2 Phi) (Lemmas tracking, accumulated Error Y)",
                      k.eta_max, k.eta_max_tracking, w));
  // beta < 1/n <= 1 gives Lemma 8's and the accumulated-error lemmas' beta < 1.
  out.push_back(check_condition("main result: invoked conditions",
                                "beta_max = 1/n <= 1 (beta < 1 of Lemmas 8, accumulatedErrorX)", k.beta_max(), 1.0, w));
  return out;
}

Ensemble rerun_inside_conditions(const Ensemble& base, const TheoremConstants& k, const std::string& where) {
  const auto& r0 = base.runs.front();
  Ensemble e;
  auto o = r0.options;
  o.step_size = 0.5 * k.eta_max;
  o.momentum = 0.5 / k.n;
  o.batch_size = 1;
  e.description = base.description + " at eta = eta_max/2 = " + format_value(o.step_size) + " " + where +
                  ", beta = 1/(2n) = " + format_value(o.momentum);
  for (const auto& b : base.runs) {
    o.seed = b.options.seed;
    e.runs.push_back(
        make_run_instance(r0.models, r0.W, o, r0.theta0, e.description + ", seed " + std::to_string(o.seed)));
  }
  return e;
}

std::vector<CheckResult> check_theorem_bound(const Ensemble& e, const std::string& label, bool require_conditions) {
  std::vector<CheckResult> out;
  if (e.runs.size() < 2) return out;
  // Ensemble-level constants: the max of the path-local values over the runs (one deterministic
  // right-hand side for every run), Delta from the common theta^0.
  auto c = paper_constants(e.runs.front());
  for (const auto& r : e.runs) {
    const auto ci = paper_constants(r);
    c.W_omega_path = std::max(c.W_omega_path, ci.W_omega_path);
    c.nubar2_path = std::max(c.nubar2_path, ci.nubar2_path);
  }
  c.C_omega2 = c.H * (2.0 * c.H * c.G + c.M) * (c.W_omega_path + 1);
  c.Phi2 = c.L_g * c.L_g + c.C_g * c.C_g * c.C_omega2;
  const auto& r0 = e.runs.front();
  const auto k = theorem_constants(c, r0, delta_upper_bound(r0), false);
  const double eta = r0.options.step_size, beta = r0.options.momentum;
  const int B = r0.options.batch_size, T = r0.options.iterations;
  const std::string w = e.description + "; eta=" + format_value(eta) + " (eta_max " + format_value(k.eta_max) +
                        "), beta=" + format_value(beta) + " (interval [" + format_value(k.beta_min(eta)) + ", " +
                        format_value(k.beta_max()) + ")), path-local W_omega=" + format_value(k.W_omega) +
                        ", nubar^2=" + format_value(k.nubar2) + ", Delta<=" + format_value(k.delta);
  const bool inside = eta > 0 && eta < k.eta_max && k.beta_min(eta) <= beta && beta < k.beta_max();
  if (require_conditions && !inside) {
    out.push_back(not_applicable(label, "Theorem main result", CheckKind::MonteCarloInequality,
                                 w + " (outside the Theorem's conditions on eta, beta)", 0, 0));
    return out;
  }
  if (T < 1) return out;
  std::vector<double> lhs, rhs;
  const double bound = k.bound(eta, beta, B, T);
  double change = 0;  // how much the run moved the measured quantity (item: runs inside a condition)
  for (const auto& r : e.runs) {
    double s = 0;
    for (const auto& rec : r.records) s += rec.grad_norm2_avg;
    lhs.push_back(s / static_cast<double>(r.records.size()));
    rhs.push_back(bound);
    const double first = r.records.front().grad_norm2_avg, last = r.records.back().grad_norm2_avg;
    if (first > 0) change = std::max(change, std::abs(last - first) / first);
  }
  out.push_back(check_mean_le(label, "E||grad V(theta_out)||^2 <= Theorem bound (8 terms)", lhs, rhs,
                              w + "; over T = " + std::to_string(T) +
                                  " the measured (1/n) sum_i ||grad V(theta_i^t)||^2 changed by at most " +
                                  format_value(change) + " relative"));
  return out;
}

}  // namespace mdnpg::proofs_checks

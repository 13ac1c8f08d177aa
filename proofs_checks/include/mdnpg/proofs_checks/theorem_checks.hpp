// The Theorem (`main result`), the steady-state Remark after it, the Corollary (`corollary`) and
// the rate claims of the Remark after the Corollary: every constant computed
// for a configuration, in the paper's global form and in a path-local form, the step-size bound,
// the beta interval and the T from which the Corollary applies, and the checks built on them.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/proofs_checks/check_result.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/proofs_checks/suite.hpp"

namespace mdnpg::proofs_checks {

/// The constants the Theorem is stated in, for one configuration. `global` uses the paper's
/// symbols at their sup values (W_omega = sup Var(omega) = +inf for softmax policies, so C_omega,
/// Phi and the step-size bound follow; nubar^2 <= C_g^2); `path-local` uses the values attained on
/// the run (W_omega_path, nubar2_path), which are optimistic as bounds but show how far a run is
/// from the theory.
struct TheoremConstants {
  std::string form;  ///< "global" or "path-local"
  double rho = 0, mu_F = 0, G = 0, M = 0, L = 0, L_g = 0, C_g = 0, W_omega = 0, C_omega2 = 0, Phi2 = 0, kappa_F = 0;
  double nubar2 = 0;       ///< nubar^2 (Assumption `assumption 3`)
  double delta = 0;        ///< an upper bound on Delta = V* - V(thetabar^0) (B13)
  double grad0_norm2 = 0;  ///< ||gradtilde V(theta^0)||^2 = sum_i ||grad V_i(theta^0)||^2
  int n = 0;
  // The conditions of the Theorem:
  double eta_max = 0;          ///< mu_F (1-rho^2)^3 / (kappa_F sqrt(1632000 (L^2 + Phi^2))) (strict bound on eta)
  double corollary_T_min = 0;  ///< 1632000^{3/2} n^2 / (1-rho^2)^9 (the Corollary holds for T above it)
  /// The bounds on eta of the lemmas the Theorem's proof invokes: Lemma `lemma ascent`
  /// eta <= mu_F/(8L); Lemma `tracking` / `error accumulated Y` eta <= mu_F (1-rho^2)/(24 sqrt2 Phi).
  double eta_max_ascent = 0, eta_max_tracking = 0;
  /// beta_min(eta) = 1632000 (L^2+Phi^2) kappa_F^2 eta^2 / (n mu_F^2 (1-rho^2)^6); beta < 1/n.
  double beta_min(double eta) const;
  double beta_max() const { return 1.0 / n; }
  /// The eight terms of the Theorem's right-hand side, in the paper's order, and their sum.
  std::array<double, 8> bound_terms(double eta, double beta, double B, double T) const;
  double bound(double eta, double beta, double B, double T) const;
};

/// The constants of a run in the two forms. delta_upper: an upper bound on Delta (B13).
TheoremConstants theorem_constants(const PaperConstants& c, const RunInstance& r, double delta_upper, bool global);

/// The Theorem's constants in the global form (the paper's sup values, nubar^2 <= C_g^2) except
/// W_omega (Assumption `assumption 5`), which is given: its global value is +inf for softmax
/// policies (theorem_constants(..., global = true)), so a finite W_omega is a choice, e.g.
/// W_omega = 0, the most favourable one: C_omega^2 = H (2 H G + M)(W_omega + 1), Phi^2 and so
/// eta_max, beta_min and the Corollary's eta are monotone in W_omega, and W_omega = 0 gives the
/// largest eta_max and Corollary step any valid W_omega could give. form = "global, W_omega = <value>".
/// Needs no run: Delta and ||gradtilde V(theta^0)||^2 are not computed (NaN, so bound() is NaN
/// rather than a wrong number); everything the conditions and corollary_choice use is set.
TheoremConstants theorem_constants_given_W_omega(const PaperConstants& c, double W_omega);

/// The upper end of the bracket on Delta = V* - V(thetabar^0) (B13, `delta_bracket` of the
/// assumption checks): the non-stationary DP optimum, which keeps the Theorem's bound valid.
double delta_upper_bound(const RunInstance& r);

/// The Corollary's parameter choices for (n, T): eta = mu_F n^{2/3} / (kappa_F sqrt(L^2 + Phi^2) T^{1/3}),
/// beta = n^{1/3} / T^{2/3}, B = ceil(T^{1/3} / n^{2/3}).
struct CorollaryChoice {
  double eta = 0, beta = 0;
  double B = 1;  ///< an integer, kept as double (T^{1/3} for T ~ 1e12 is fine, T itself is not an int)
};
CorollaryChoice corollary_choice(const TheoremConstants& k, double T);
/// The Corollary's bound as printed (with sqrt(L^2 + Phi) in the first term) and with the
/// first term that follows from the Theorem at the printed eta (sqrt(L^2 + Phi^2)).
double corollary_bound_as_printed(const TheoremConstants& k, double T);
double corollary_bound_consistent(const TheoremConstants& k, double T);

/// [ARITH] An admissible eta exists (eta_max > 0) and, in the path-local form, the Theorem's
/// step-size bound implies those of the lemmas its proof uses (ascent, tracking / accumulated
/// error Y). Labels: `main result: conditions (global constants)` for the global form (only the
/// existence of eta: with W_omega = +inf there is none), `main result: invoked conditions` otherwise.
std::vector<CheckResult> check_theorem_invoked_conditions(const TheoremConstants& k, const std::string& witness);
/// base's runs rerun (its first run's models, W and theta^0, each run's seed) at eta = eta_max/2
/// and beta = 1/(2n) of the constants k, B = 1: inside k's conditions, since
/// beta_min(eta_max/2) = 1/(4n). `where` names the constants in the description.
Ensemble rerun_inside_conditions(const Ensemble& base, const TheoremConstants& k, const std::string& where);
/// `main result` [MC]: E[(1/(n(T+1))) sum_{i,t} ||grad V(theta_i^t)||^2] <= the Theorem's bound,
/// on an ensemble; NotApplicable (with the reason) for runs outside the Theorem's conditions on
/// eta and beta with the ensemble's path-local constants. `label` lets the outside-condition
/// evaluation be reported under its own name.
std::vector<CheckResult> check_theorem_bound(const Ensemble& e, const std::string& label, bool require_conditions);
/// `corollary: theorem conditions` [ARITH]: the Corollary's choices satisfy the Theorem's conditions
/// (eta < eta_max and beta_min(eta) <= beta < 1/n) for T above the Corollary's threshold.
std::vector<CheckResult> check_corollary_conditions(const TheoremConstants& k, const std::string& witness);
/// `corollary` [ARITH]: the Theorem's bound at the Corollary's choices is <= the Corollary's bound
/// as printed, for T from the threshold up; and the same with the consistent first term
/// (label `corollary (first term with Phi^2)`).
std::vector<CheckResult> check_corollary_bound(const TheoremConstants& k, const std::string& witness, bool as_printed);
/// `remark: steady state` [ARITH]: the T-independent part of the Theorem's bound,
/// 152 beta nubar^2 kappa^2/n + 352 beta^2 nubar^2 kappa^2/(1-rho^2)^2 + 704 beta^3 nubar^2 kappa^2/(1-rho^2)^2,
/// decreases as n grows (at fixed beta < 1/n_max) for a graph family; rho_of_n gives the family.
std::vector<CheckResult> check_steady_state_decreases_in_n(const std::string& family, double (*rho_of_n)(int),
                                                           int n_max, double nubar2, double kappa_F);
/// `remark: linear speedup` [ARITH]: the algebra of the Remark after the Corollary: for T >= n^2,
/// n^{2/3} T^{-4/3}, n T^{-2} and (nT)^{-1} are all <= (nT)^{-2/3}, over a grid of n and T.
std::vector<CheckResult> check_linear_speedup_algebra(const std::vector<int>& ns, const std::vector<double>& Ts);

/// rho of the paper's ring W = (I + A)/3 on n agents: 1/3 + (2/3) cos(2 pi / n) (n >= 3), and of the complete graph
/// (0).
double rho_ring(int n);
double rho_complete(int n);

// ---------------------------------------------------------------------------------------------
// The Theorem at its own constants, localised (src/theorem_localised.cpp). Globally W_omega = +inf
// (`assumption 5`); on the box ||theta||_inf <= R every constant is finite for tabular softmax:
// Var(omega) <= r_R^H - 1, r_R = (1 + (A-1) e^{2R}) / (1 + (A-1) e^{-2R}) (the largest ratio of two
// policies' probabilities of an action on the box, to the power of the H decisions).

/// r_R^decisions - 1: sup Var(omega(.|theta~, theta)) over theta, theta~ in the box (an upper bound).
double box_omega_variance_bound(int num_actions, double R, int decisions);
/// The run's largest |theta_i^t| over t = 0..T+1: the smallest box holding it.
double localisation_radius(const RunInstance& r);
/// The Theorem's constants on the box of radius R: the global ones with W_omega = the box bound,
/// Delta and ||gradtilde V(theta^0)||^2 of the run (form "localised to ||theta||_inf <= R").
TheoremConstants localised_theorem_constants(const PaperConstants& c, const RunInstance& r, double R);
/// The margin added to ||theta^0||_inf for the box of the localised ensemble.
inline constexpr double kLocalisationMargin = 1.0;
/// `main result: localised step-size condition` [ARITH]: the run's eta < eta_max on the box of
/// its own largest |theta| (not applicable for parametrizations other than tabular softmax).
std::vector<CheckResult> check_theorem_localised_conditions(const RunInstance& r, const PaperConstants& c);
/// `main result (localised constants)` [MC]: the ensemble rerun at eta = eta_max/2 of the box
/// ||theta^0||_inf + kLocalisationMargin (beta = 1/(2n), B = 1), the Theorem's bound with those
/// constants against the measured quantity; the witness says by how much the measured quantity
/// changed over the run. Not applicable if a run leaves the box.
std::vector<CheckResult> check_theorem_localised_bound(const Ensemble& base);

/// The proof of the Theorem from the lemmas to the 8-term bound, its coefficient steps
/// (src/theorem_proof_steps.cpp): "main result: step (i)" .. "(vii)" and "main result: step last",
/// at (eta, beta) inside the conditions of constants k (not applicable when eta_max = 0), for the
/// run's B and T (the expansion step uses them).
struct ProofStepLabel {
  std::string label, printed;
};
/// The proof of Corollary `corollary` (Section "Proof of Corollary corollary") as a chain: its
/// seven term-by-term steps at the proof's choices (eta with sqrt(L^2 + Phi), as the proof prints
/// it; beta = n^{1/3}/T^{2/3}; B = ceil(T^{1/3}/n^{2/3})), the collection into the printed bound
/// and the composed chain (the Theorem's eight terms <= the bound), for T from the Corollary's
/// threshold up. All Structural (they check printed algebra; the reasons are in the notes).
std::vector<ProofStep> corollary_step_labels();
std::vector<CheckResult> check_corollary_proof_steps(const TheoremConstants& k, const std::string& witness);
/// The proof's choices at T (its eta with sqrt(L^2 + Phi)), and the steps at given choices (a
/// test passes B without the ceiling, or another beta, as negative controls).
CorollaryChoice corollary_proof_choice(const TheoremConstants& k, double T);
std::vector<CheckResult> check_corollary_proof_steps_at(const TheoremConstants& k, const std::string& witness, double T,
                                                        const CorollaryChoice& choice);
std::vector<ProofStepLabel> theorem_step_labels();
std::vector<CheckResult> check_theorem_proof_steps(const TheoremConstants& k, const std::string& witness, double B,
                                                   double T);
/// The same at given (eta, beta) pairs (inside or outside the conditions: the steps are only
/// claimed inside).
std::vector<CheckResult> check_theorem_proof_steps_at(const TheoremConstants& k, const std::string& witness, double B,
                                                      double T, const std::vector<std::pair<double, double>>& at);

}  // namespace mdnpg::proofs_checks

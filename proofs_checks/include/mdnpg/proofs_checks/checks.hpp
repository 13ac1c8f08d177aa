// The consensus group's checks on a RunInstance, and the summary every statement's results get.
// Each check evaluates the statement at every iteration t and returns the per-t results; a
// summary keeps the worst ratio lhs/rhs, the number of violations and the witness.
// Files are named after the paper's LaTeX labels: identity_key_eq.cpp (`key eq`),
// identity_average_tracking.cpp (ybar^{t+1} = vbar^t, thetabar^{t+1} = thetabar^t + eta dbar^t),
// lemma_eq_d.cpp (`eq d`), lemma_error_x.cpp (`eqErrorX`, `eqErrorX2`), bound_eig_of_h.cpp (`eig of H`).
#pragma once

#include <optional>

#include <string>
#include <vector>

#include "mdnpg/proofs_checks/check_result.hpp"
#include "mdnpg/proofs_checks/instance.hpp"

namespace mdnpg::proofs_checks {

/// The worst of a statement's per-instance results.
struct CheckSummary {
  std::string label, equation;
  CheckKind kind = CheckKind::Identity;
  int evaluated = 0, violations = 0;
  double worst_ratio = 0;                    ///< max lhs/rhs (inequalities) or max |lhs - rhs| / tolerance (identities)
  CheckResult worst;                         ///< the result with the worst ratio (its witness names t and the instance)
  Verdict verdict = Verdict::NotApplicable;  ///< Fails if any violation, else the worst result's verdict
  /// Evaluations per evidence class (index: Evidence), NotApplicable ones excluded.
  int by_evidence[4] = {0, 0, 0, 0};
  /// The class the verdict rests on: Independent when any evaluation is; otherwise Condition,
  /// Structural, Consistency, in that order of presence. Only Independent support is counted as
  /// support by `mdnpg check` and the report.
  Evidence support = Evidence::Consistency;
  std::vector<std::string> evidence_notes;  ///< the distinct notes of the non-independent evaluations
  int evaluations(Evidence e) const { return by_evidence[static_cast<int>(e)]; }
};
CheckSummary summarize(const std::vector<CheckResult>& results);

/// The sensitivity of a statement's verdict to a scale on its bound (the rhs of an inequality or
/// condition, the tolerance of an identity), found by bisection on the statement's own decision
/// (check_result.hpp le_holds / identity_holds, every evaluation at once) in log f over
/// [kSensitivityMin, kSensitivityMax]:
/// `scale` f* is the flip point: the statement holds with its bound scaled by f >= f* and fails
/// below (bracket_low < f* <= bracket_high = f*, relative width < 1e-20).
///   holds at f = 1: f* <= 1 (a vacuous statement flips far below 1, a tight one just below),
///   0 when no scale in range flips it;
///   fails at f = 1: f* > 1 (how far the bound falls short), +inf when no scale makes it hold.
/// Monte Carlo evaluations (their CI needs the samples) and evaluations whose recorded verdict a
/// custom rule decided (not the shared decision at f = 1) are skipped and counted.
struct BoundSensitivity {
  double scale = NAN;                            ///< f* (NaN when no evaluation could be scaled)
  double bracket_low = NAN, bracket_high = NAN;  ///< the bisection's last bracket around f*
  int evaluations = 0, skipped = 0;
  bool holds_at_one = true;
  /// The statement's hold/fail at a bound scaled by f (over the evaluations not skipped).
  bool holds_at(double f) const;
  std::vector<CheckResult> scaled;  ///< the evaluations used (for holds_at)
};
inline constexpr double kSensitivityMin = 1e-300, kSensitivityMax = 1e300;
BoundSensitivity bound_sensitivity(const std::vector<CheckResult>& results);
/// Whether one result holds with its bound scaled by f (nullopt: Monte Carlo or NotApplicable).
std::optional<bool> holds_with_bound_scaled(const CheckResult& r, double f);

/// `key eq`: ((W - J/n) (x) I) a = ((W - J/n) (x) I)(a - 1 (x) abar) as vectors (the paper states
/// it for norms); needs only W 1 = 1. Checked on the iterates theta^t, y^{t+1}, d^t.
std::vector<CheckResult> check_key_eq(const RunInstance& r);
/// ybar^{t+1} = vbar^t and thetabar^{t+1} = thetabar^t + eta dbar^t (needs 1^T W = 1^T).
std::vector<CheckResult> check_average_tracking(const RunInstance& r);
/// `eq d`: ||d^t - 1 dbar^t||^2 <= (G^2/(2 mu_F^2)) ||d^t||^2 + (2/mu_F^2) ||y^{t+1} - 1 ybar^{t+1}||^2.
std::vector<CheckResult> check_eq_d(const RunInstance& r, const PaperConstants& c);
/// `eqErrorX` (part 1) and `eqErrorX2` (part 2) of Lemma `errorX`, every t (no step-size condition).
std::vector<CheckResult> check_error_x(const RunInstance& r, const PaperConstants& c);
std::vector<CheckResult> check_error_x2(const RunInstance& r, const PaperConstants& c);
/// `eig of H`: ||F_i(theta_i^t)|| <= G (the fact behind 1/G <= H), per agent and t, exact Fisher.
std::vector<CheckResult> check_eig_of_h(const RunInstance& r, const PaperConstants& c);
/// The proof of Lemma `errorX` and of `eq d` step by step (src/lemma_error_x_steps.cpp): one
/// result per printed step and t, labelled "eqErrorX: step ...", "eqErrorX2: step ...",
/// "eq d: step ..."; eqErrorX / eqErrorX2 / eq d themselves are the composed chains.
std::vector<CheckResult> check_error_x_steps(const RunInstance& r, const PaperConstants& c);
/// The step labels, in the proof's order, with where they are and whether the step is an "=".
struct ProofStep {
  std::string label, reference;
  bool identity = false;
};
std::vector<ProofStep> error_x_step_labels();
/// Why an errorX / eq d step cannot fail (it is then Structural evidence), "" for the others.
std::string error_x_step_structural(const std::string& label);
/// The fact proved after `eig of H`: ||F(theta)|| <= G, per agent and t, undamped exact Fisher.
std::vector<CheckResult> check_fisher_norm_le_G(const RunInstance& r, const PaperConstants& c);

}  // namespace mdnpg::proofs_checks

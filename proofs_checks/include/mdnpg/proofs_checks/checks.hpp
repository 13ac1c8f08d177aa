// The consensus group's checks on a RunInstance, and the summary every statement's results get.
// Each check evaluates the statement at every iteration t and returns the per-t results; a
// summary keeps the worst ratio lhs/rhs, the number of violations and the witness.
// Files are named after the paper's LaTeX labels: identity_key_eq.cpp (`key eq`),
// identity_average_tracking.cpp (ybar^{t+1} = vbar^t, thetabar^{t+1} = thetabar^t + eta dbar^t),
// lemma_eq_d.cpp (`eq d`), lemma_error_x.cpp (`eqErrorX`, `eqErrorX2`), bound_eig_of_h.cpp (`eig of H`).
#pragma once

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
/// The fact proved after `eig of H`: ||F(theta)|| <= G, per agent and t, undamped exact Fisher.
std::vector<CheckResult> check_fisher_norm_le_G(const RunInstance& r, const PaperConstants& c);

}  // namespace mdnpg::proofs_checks

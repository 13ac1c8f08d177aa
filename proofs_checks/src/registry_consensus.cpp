// The consensus group: `key eq`, the average-tracking identities, `eq d`, Lemma `errorX` (both
// parts) and `eig of H`, each checked on every built-in run with the run's paper constants.
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "registry_common.hpp"

namespace mdnpg::proofs_checks {
using detail::on_runs;
using detail::only_label;

std::vector<Statement> consensus_statements() {
  std::vector<Statement> s = {
      on_runs("key eq", "Section 4 preamble, eq. key eq", CheckKind::Identity,
              [](const RunInstance& r, const PaperConstants&) { return check_key_eq(r); }),
      on_runs("average tracking",
              "after eq. update compact form: ybar^{t+1} = vbar^t, thetabar^{t+1} = thetabar^t + eta dbar^t",
              CheckKind::Identity,
              [](const RunInstance& r, const PaperConstants&) { return check_average_tracking(r); }),
      on_runs("eig of H", "after Assumption assumption 4", CheckKind::PathwiseInequality, check_eig_of_h),
      on_runs("eig of H: ||F|| <= G", "the fact proved after eq. eig of H", CheckKind::PathwiseInequality,
              check_fisher_norm_le_G),
      on_runs("eq d", "proof of Lemma errorX, eq. eq d", CheckKind::PathwiseInequality, check_eq_d),
      on_runs("eqErrorX", "Lemma errorX part 1, eq. eqErrorX", CheckKind::PathwiseInequality, check_error_x),
      on_runs("eqErrorX2", "Lemma errorX part 2, eq. eqErrorX2", CheckKind::PathwiseInequality, check_error_x2),
  };
  // The proof of Lemma errorX and of eq d, one statement per printed step (lemma_error_x_steps.cpp).
  for (const auto& step : error_x_step_labels()) {
    const std::string label = step.label;
    s.push_back(on_runs(label, step.reference, step.identity ? CheckKind::Identity : CheckKind::PathwiseInequality,
                        [label](const RunInstance& r, const PaperConstants& c) {
                          return only_label(check_error_x_steps(r, c), label);
                        }));
  }
  return s;
}

}  // namespace mdnpg::proofs_checks

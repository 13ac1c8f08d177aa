// The assumption group: Assumptions 2.1-2.6 (`assumption 6`, `assumption 0`, `assumption 1`,
// `assumption 5`, `assumption 3`, `assumption 4`), Lemma 1 (i) and (ii) (`lemma 1`) and Lemma 2
// (unlabelled: `lemma 2`), in the paper's order, each on every built-in run with the run's paper
// constants; probe parameters derive from the suite seed. Lemma 1 (ii) enumerates trajectories,
// so it also runs on the first run of each ensemble (the tiny configuration).
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "registry_common.hpp"

namespace mdnpg::proofs_checks {
using detail::on_every_run;

std::vector<Statement> assumption_statements() {
  return {
      on_every_run(
          "assumption 6", "Assumption 2.1 (W doubly stochastic) and eq. def rho", CheckKind::Identity,
          [](const RunInstance& r, const PaperConstants&, const ProbeOptions&) {
            return check_assumption_6(r.W, r.description);
          },
          true),
      on_every_run(
          "assumption 0", "Assumption 2.2 (V* < infinity), |V| <= R(1-gamma^H)/(1-gamma), V* bracket B13",
          CheckKind::Arithmetic,
          [](const RunInstance& r, const PaperConstants& c, const ProbeOptions&) { return check_assumption_0(r, c); }),
      on_every_run("assumption 1", "Assumption 2.3 (||grad log pi||^2 <= G, ||Hess log pi|| <= M)",
                   CheckKind::PathwiseInequality, check_assumption_1),
      on_every_run(
          "assumption 5", "Assumption 2.4 (Var(omega) <= W)", CheckKind::PathwiseInequality,
          [](const RunInstance& r, const PaperConstants& c, const ProbeOptions&) { return check_assumption_5(r, c); }),
      on_every_run("assumption 3", "Assumption 2.5 (Var(g_i) <= nu_i^2), eq. boundedVariance",
                   CheckKind::PathwiseInequality,
                   [](const RunInstance& r, const PaperConstants& c, const ProbeOptions& p) {
                     return check_assumption_3(r, c, c.C_g, p);
                   }),
      on_every_run("assumption 4", "Assumption 2.6 (F >= mu_F I) and the Remark after it (F + eps I)",
                   CheckKind::PathwiseInequality,
                   [](const RunInstance& r, const PaperConstants& c, const ProbeOptions&) {
                     return check_assumption_4(r, c.mu_F, r.options.preconditioner.damping);
                   }),
      on_every_run("lemma 1 (i)", "Lemma 1 (i), Prop. 5.2 of Xu et al.: V is L-smooth", CheckKind::PathwiseInequality,
                   [](const RunInstance& r, const PaperConstants& c, const ProbeOptions& p) {
                     return check_lemma_1_i(r, c.L, p);
                   }),
      on_every_run(
          "lemma 1 (ii)", "Lemma 1 (ii), Prop. 5.2 of Xu et al.: per-trajectory L_g, C_g",
          CheckKind::PathwiseInequality,
          [](const RunInstance& r, const PaperConstants& c, const ProbeOptions& p) {
            return check_lemma_1_ii(r, c.L_g, c.C_g, p);
          },
          true),
      on_every_run(
          "lemma 2", "Lemma 2 (Lemma 3 of Jiang et al.), eq. variance of importance weight",
          CheckKind::PathwiseInequality,
          [](const RunInstance& r, const PaperConstants& c, const ProbeOptions& p) { return check_lemma_2(r, c, p); }),
      on_every_run("lemma 2: printed '='",
                   "Lemma 2 as printed: its '=' read literally (a finding about the text, counted once per run)",
                   CheckKind::Identity,
                   [](const RunInstance& r, const PaperConstants& c, const ProbeOptions& p) {
                     return std::vector<CheckResult>{
                         lemma_2_printed_equality(lemma_2_pairs(r, p, {0.01, 0.1, 1.0, 3.0}), *r.models.parametrization,
                                                  c.C_omega2, r.description)};
                   }),
  };
}

}  // namespace mdnpg::proofs_checks

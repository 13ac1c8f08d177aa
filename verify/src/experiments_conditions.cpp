// The `conditions` experiment (experiments.hpp): the settings of the paper's experiments (n, eta,
// beta, B, T, the Fisher the preconditioner uses) evaluated against the conditions of the results
// they are said to illustrate, Theorem `main result` and Corollary `corollary`, one condition
// statement each (proofs_checks check_condition: lhs <= rhs, exact arithmetic on constants). No
// training run: the constants are the global ones of proofs_checks::paper_constants for the
// experiment's models, W and options, with W_omega = 0. W_omega's global value is +infinity for
// softmax policies (Assumption `assumption 5`), so no step size meets the Theorem's conditions
// at all; W_omega = 0 is the most favourable finite value (eta_max and the Corollary's step are
// decreasing in W_omega, theorem_checks.hpp), so a condition that fails here fails for every
// finite W_omega, and the ratio says by how much at least.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "experiments_parts.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::verify::experiments_internal {

namespace {
/// lhs < rhs, the strict conditions of the Theorem (eta < eta_max, beta < 1/n): check_condition's
/// lhs <= rhs, failed also at equality (beta = 0.2 with n = 5 is exactly 1/n).
proofs_checks::CheckResult strictly_below(std::string label, std::string equation, double lhs, double rhs,
                                          std::string witness) {
  auto r = proofs_checks::check_condition(std::move(label), std::move(equation), lhs, rhs, std::move(witness));
  if (!(lhs < rhs)) r.verdict = proofs_checks::Verdict::Fails;
  return r;
}
}  // namespace

std::vector<proofs_checks::CheckResult> condition_checks(const ConditionCase& c) {
  using proofs_checks::check_condition;
  core::MdnpgOptions o;
  o.step_size = c.eta;
  o.momentum = c.beta;
  o.batch_size = c.B;
  o.iterations = static_cast<int>(std::min(c.T, 1e9));  // not used by the constants
  o.preconditioner.kind = core::PreconditionerKind::FisherDamped;
  o.preconditioner.damping = c.damping;
  const auto pc = proofs_checks::paper_constants(c.setting->models, Eigen::MatrixXd(c.setting->W), o);
  const auto k = proofs_checks::theorem_constants_given_W_omega(pc, 0.0);
  const int n = pc.n;
  const double T = c.T, B_cor = proofs_checks::corollary_choice(k, T).B;
  const std::string w = c.experiment + ": " + c.name + " (n = " + std::to_string(n) +
                        ", eta = " + format_general(c.eta) + ", beta = " + format_general(c.beta) +
                        ", B = " + std::to_string(c.B) + ", T = " + format_general(c.T) +
                        "; global constants, W_omega = 0, rho = " + format_value(k.rho) +
                        ", mu_F = eps = " + format_value(k.mu_F) + ", kappa_F = " + format_value(k.kappa_F) + ")";
  std::vector<proofs_checks::CheckResult> out;
  out.push_back(
      strictly_below("experiments: eta < eta_max", "eta < eta_max of Theorem main result", c.eta, k.eta_max, w));
  out.push_back(
      check_condition("experiments: beta_min(eta) <= beta",
                      "beta_min(eta) = 1632000 (L^2 + Phi^2) kappa_F^2 eta^2 / (n mu_F^2 (1 - rho^2)^6) <= beta",
                      k.beta_min(c.eta), c.beta, w));
  out.push_back(strictly_below("experiments: beta < 1/n", "beta < 1/n (Theorem main result)", c.beta, k.beta_max(), w));
  out.push_back(check_condition("experiments: T >= T_min", "T_min = 1632000^{3/2} n^2 / (1 - rho^2)^9 <= T (Corollary)",
                                k.corollary_T_min, T, w));
  out.push_back(check_condition("experiments: B >= B(T)", "ceil(T^{1/3} / n^{2/3}) <= B (Corollary's batch size)",
                                B_cor, c.B, w));
  // The analysis preconditions with H_i = (F(theta_i) + eps I)^-1 of the Fisher of eq. `def fim`
  // (Assumption `assumption 4`, eq. `eig of H`); a one-trajectory sample of it is a random matrix
  // correlated with the gradient estimate, which no step of the proofs covers. As a number:
  // the count of sampled Fishers (0 or 1) <= 0.
  out.push_back(check_condition("experiments: exact Fisher",
                                "the preconditioner's Fisher is F(theta) of def fim (1 if sampled, 0 if exact) <= 0",
                                c.sampled_fisher ? 1.0 : 0.0, 0.0,
                                w + (c.sampled_fisher ? "; preconditioner: one-trajectory sampled Fisher + eps I"
                                                      : "; preconditioner: exact Fisher + eps I")));
  return out;
}

ExperimentResult conditions_experiment(const std::vector<ConditionCase>& cases) {
  json rows = json::array(), checks = json::array();
  int met = 0, total = 0;
  double worst_eta = 0;
  for (const auto& c : cases) {
    const auto r = condition_checks(c);
    json row = {c.experiment + ": " + c.name};
    int ok = 0;
    for (const auto& x : r) {
      ok += x.verdict == proofs_checks::Verdict::Holds;
      checks.push_back({c.experiment + ": " + c.name, x.label, x.equation, x.lhs, x.rhs,
                        std::isfinite(x.ratio) ? json(x.ratio) : json(nullptr), proofs_checks::to_string(x.verdict)});
    }
    // columns: eta, eta_max, eta/eta_max, beta, beta_min(eta), 1/n, T, T_min, B, B(T), Fisher, met
    row.push_back(r[0].lhs);
    row.push_back(r[0].rhs);
    row.push_back(r[0].ratio);
    row.push_back(r[1].rhs);
    row.push_back(r[1].lhs);
    row.push_back(r[2].rhs);
    row.push_back(r[3].rhs);
    row.push_back(r[3].lhs);
    row.push_back(r[4].rhs);
    row.push_back(r[4].lhs);
    row.push_back(c.sampled_fisher ? "sampled" : "exact");
    row.push_back(std::to_string(ok) + " of " + std::to_string(r.size()));
    rows.push_back(row);
    met += ok;
    total += static_cast<int>(r.size());
    worst_eta = std::max(worst_eta, r[0].ratio);
  }
  ExperimentResult out;
  out.id = "conditions";
  json docs = json::array();
  docs.push_back(
      {{"kind", "table"},
       {"id", "experiments_against_conditions"},
       {"title", "The experiments' settings against the conditions of Theorem main result and Corollary corollary"},
       {"columns",
        {"setting", "eta", "eta_max", "eta / eta_max", "beta", "beta_min(eta)", "1/n", "T", "T_min (Corollary)", "B",
         "B(T) (Corollary)", "Fisher", "conditions met"}},
       {"rows", rows},
       {"notes",
        "One row per MDNPG-loop setting the experiments run (MDNPG; momentum NPG is MDNPG with n = 1). Global "
        "constants "
        "of proofs_checks::paper_constants for the experiment's models, W and eps (G = 2 per softmax block, M = 1/2, "
        "L, L_g, C_g of Lemma 1, mu_F = eps), with W_omega = 0: its global value is +infinity for softmax policies "
        "(Assumption 5), so no eta meets the Theorem's conditions; 0 is the most favourable finite value, and a "
        "condition failing here fails for every finite W_omega. The Theorem's analysis preconditions with the exact "
        "Fisher of def fim; the experiments (as in the paper's released code) use a one-trajectory sampled Fisher. "
        "The MDPGT, PG-with-entropy and value-propagation runs are baselines: their own papers' conditions, not "
        "MDNPG's, would apply, and none is evaluated here."}});
  docs.push_back({{"kind", "table"},
                  {"id", "condition_statements"},
                  {"title", "One condition statement per setting and condition (lhs <= rhs)"},
                  {"columns", {"setting", "statement", "condition", "lhs", "rhs", "lhs / rhs", "verdict"}},
                  {"rows", checks},
                  {"notes",
                   "Exact arithmetic on constants (no tolerance). Witness of every row: the setting's n, eta, "
                   "beta, B, T and the constants rho, mu_F, kappa_F of the table above."}});
  out.document = docs;
  std::ostringstream s;
  s << "conditions: " << met << " of " << total << " conditions of the Theorem and Corollary hold over " << cases.size()
    << " experiment settings; eta exceeds eta_max (W_omega = 0) by up to " << format_general(worst_eta) << " times";
  out.summary = s.str();
  return out;
}

}  // namespace mdnpg::verify::experiments_internal

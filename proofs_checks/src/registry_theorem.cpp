// The theorem group: Theorem `main result` (conditions, invoked conditions, bound inside and
// outside its conditions), Corollary `corollary`, the Remarks after the Theorem and the Corollary.
#include "mdnpg/proofs_checks/suite.hpp"
#include "registry_common.hpp"
#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::proofs_checks {
namespace {

using detail::append;
using detail::only_label;

/// An ensemble like `base` but at parameters inside the Theorem's conditions: eta = eta_max/2 with
/// the path-local constants of base's first run (a larger eta moves more, so its W_omega is an
/// over-estimate for the new runs and eta_max an under-estimate), beta = 1/(2n) in
/// [beta_min(eta) = 1/(4n), 1/n), B = 1. check_theorem_bound re-checks the conditions with the
/// new runs' own constants.
Ensemble inside_conditions(const Ensemble& base) {
  const auto& r0 = base.runs.front();
  return rerun_inside_conditions(base, theorem_constants(paper_constants(r0), r0, delta_upper_bound(r0), false),
                                 "(Theorem-admissible, path-local constants)");
}

template <class F>
std::vector<CheckResult> per_run(const SuiteContext& ctx, F f) {
  std::vector<CheckResult> all;
  for (const auto& r : ctx.runs) {
    const auto c = paper_constants(r);
    append(all, f(r, c));
  }
  return all;
}
/// The proof's coefficient steps (theorem_proof_steps.cpp), one statement each, at each run's
/// path-local constants.
std::vector<Statement> proof_step_statements() {
  std::vector<Statement> group;
  for (const auto& step : theorem_step_labels()) {
    const std::string label = step.label;
    group.push_back({label, step.printed, CheckKind::Arithmetic, [label](const SuiteContext& ctx) {
                       return per_run(ctx, [&label](const RunInstance& r, const PaperConstants& c) {
                         const auto k = theorem_constants(c, r, delta_upper_bound(r), false);
                         auto mine = only_label(
                             check_theorem_proof_steps(k, r.description, r.options.batch_size, r.options.iterations),
                             label);
                         return with_evidence(std::move(mine), Evidence::Condition,
                                              "arithmetic on the constants at (eta, beta) inside the conditions");
                       });
                     }});
  }
  // The Corollary's proof (corollary.cpp check_corollary_proof_steps): Structural, with reasons.
  for (const auto& step : corollary_step_labels()) {
    const std::string label = step.label;
    group.push_back({label, step.reference, step.identity ? CheckKind::Identity : CheckKind::Arithmetic,
                     [label](const SuiteContext& ctx) {
                       return per_run(ctx, [&label](const RunInstance& r, const PaperConstants& c) {
                         return only_label(check_corollary_proof_steps(
                                               theorem_constants(c, r, delta_upper_bound(r), false), r.description),
                                           label);
                       });
                     }});
  }
  return group;
}
}  // namespace

std::vector<Statement> theorem_statements() {
  std::vector<Statement> group = {
      {"main result: conditions (global constants)",
       "Theorem main result with the paper's constants at their sup values (W_omega = sup Var(omega)): an admissible "
       "eta exists",
       CheckKind::Arithmetic,
       [](const SuiteContext& ctx) {
         // W_omega = +inf (the finding of `assumption 5`): Phi = inf and eta_max = 0 for every run,
         // whatever the run: the same finding again, not a second one.
         return per_run(ctx, [](const RunInstance& r, const PaperConstants& c) {
           const auto k = theorem_constants(c, r, delta_upper_bound(r), true);
           auto res = check_theorem_invoked_conditions(k, r.description);
           return std::isfinite(k.W_omega)
                      ? res
                      : with_evidence(std::move(res), Evidence::Structural,
                                      "W_omega = +inf (assumption 5's finding) makes Phi and kappa-terms infinite and "
                                      "eta_max = 0 for every run: a consequence of that finding, not a second one");
         });
       }},
      {"main result: localised step-size condition",
       "Theorem main result with its own constants on the smallest box ||theta||_inf <= R holding the run (W_omega "
       "finite there): an admissible eta and the run's eta",
       CheckKind::Arithmetic, [](const SuiteContext& ctx) { return per_run(ctx, check_theorem_localised_conditions); }},
      {"main result (localised constants)",
       "Theorem main result at eta = eta_max/2 of the box ||theta^0||_inf + 1, with the constants of that box",
       CheckKind::MonteCarloInequality,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& e : ctx.ensembles) append(all, check_theorem_localised_bound(e));
         return all;
       }},
      {"main result: invoked conditions",
       "Theorem main result (path-local constants): its eta bound is admissible and implies the bounds of Lemmas "
       "ascent and tracking",
       CheckKind::Arithmetic,
       [](const SuiteContext& ctx) {
         return per_run(ctx, [](const RunInstance& r, const PaperConstants& c) {
           return check_theorem_invoked_conditions(theorem_constants(c, r, delta_upper_bound(r), false), r.description);
         });
       }},
      {"main result", "Theorem main result, inside its conditions", CheckKind::MonteCarloInequality,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& e : ctx.ensembles)
           append(all, check_theorem_bound(inside_conditions(e), "main result", true));
         return all;
       }},
      {"main result (outside its conditions)",
       "Theorem main result's bound evaluated on runs whose eta, beta violate its conditions (informative)",
       CheckKind::MonteCarloInequality,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& e : ctx.ensembles)
           append(all, check_theorem_bound(e, "main result (outside its conditions)", false));
         return all;
       }},
      {"remark: steady state",
       "Remark after Theorem main result: the steady-state error decreases with n; small beta reduces rho's impact",
       CheckKind::Arithmetic,
       [](const SuiteContext& ctx) {
         const auto& r = ctx.runs.front();
         const auto k = theorem_constants(paper_constants(r), r, delta_upper_bound(r), false);
         std::vector<CheckResult> all;
         append(all, check_steady_state_decreases_in_n("ring W = (I + A)/3", rho_ring, 32, k.nubar2, k.kappa_F));
         append(all,
                check_steady_state_decreases_in_n("complete graph W = J/n", rho_complete, 32, k.nubar2, k.kappa_F));
         return all;
       }},
      {"corollary: theorem conditions",
       "Corollary corollary: its choices of eta, beta satisfy the Theorem's conditions", CheckKind::Arithmetic,
       [](const SuiteContext& ctx) {
         return per_run(ctx, [](const RunInstance& r, const PaperConstants& c) {
           return check_corollary_conditions(theorem_constants(c, r, delta_upper_bound(r), false), r.description);
         });
       }},
      {"corollary",
       "Corollary corollary, the algebra of its proof: the Theorem's bound with the Corollary's choices substituted is "
       "below the printed bound (the choices lie outside the Theorem's conditions: this says nothing about either "
       "bound holding for MDNPG)",
       CheckKind::Arithmetic,
       [](const SuiteContext& ctx) {
         return per_run(ctx, [](const RunInstance& r, const PaperConstants& c) {
           return check_corollary_bound(theorem_constants(c, r, delta_upper_bound(r), false), r.description, true);
         });
       }},
      {"corollary (first term with Phi^2)",
       "Corollary corollary with the first term 8 Delta kappa^3 sqrt(L^2 + Phi^2) that its eta gives",
       CheckKind::Arithmetic,
       [](const SuiteContext& ctx) {
         return per_run(ctx, [](const RunInstance& r, const PaperConstants& c) {
           return check_corollary_bound(theorem_constants(c, r, delta_upper_bound(r), false), r.description, false);
         });
       }},
      {"remark: linear speedup",
       "Remark after Corollary corollary: the algebra behind O((nT)^{-2/3}) and O(n^{-1} eps^{-3})",
       CheckKind::Arithmetic,
       [](const SuiteContext&) {
         std::vector<CheckResult> all;
         // Each inequality is (n^2/T)^k <= 1 for some k > 0: true for every T >= n^2, the premise
         // of the Remark, so structural; where it can fail (T < n^2) the premise is false, and
         // those evaluations are reported as not applicable with their values.
         const std::string why =
             "each side is (nT)^{-2/3} times (n^2/T)^k, k > 0: holds for every T >= n^2 and "
             "fails for every T < n^2, where the Remark's premise is false";
         for (int n : {1, 2, 5, 10, 50}) {
           std::vector<double> Ts, below;
           for (double T : {1.0, 1e2, 1e3, 1e4, 1e6, 1e9, 1e12}) (T >= double(n) * n ? Ts : below).push_back(T);
           append(all, with_evidence(check_linear_speedup_algebra({n}, Ts), Evidence::Structural, why));
           for (const auto& r : check_linear_speedup_algebra({n}, below))
             all.push_back(not_applicable(r.label, r.equation, r.kind,
                                          r.witness + ": premise T >= n^2 false; " + to_string(r.verdict) + " (ratio " +
                                              format_value(r.ratio) + ")",
                                          r.lhs, r.rhs));
         }
         return all;
       }},
  };
  for (auto& step : proof_step_statements()) group.push_back(std::move(step));
  return group;
}

}  // namespace mdnpg::proofs_checks

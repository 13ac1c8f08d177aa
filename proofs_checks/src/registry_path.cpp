// The path group: Lemma `lemma tracking` (eq Y1, eq Y2, fact 1, diff theta, eq Y3, Error Y),
// Lemma 6 of Xin (lemma6a, lemma6b), Lemmas `accumulated Error Y` and `accumulatedErrorX`, and
// Lemma 8 of Jiang (eq v1, eq v2) with its conditional recursion. Pathwise and conditional
// statements run on every built-in run; Monte Carlo statements on ctx.ensembles. Statements with
// step-size conditions the suite's eta = 0.05 violates are NotApplicable there, evaluated anyway
// under `<label>: outside condition`, and checked as stated on ensembles built here (from
// ctx.seed) at a step size inside the condition.
#include <map>
#include <mutex>

#include "mdnpg/proofs_checks/path_checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "registry_common.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::proofs_checks {
namespace {
using detail::append;
using detail::on_ensembles;
using detail::on_runs;
using detail::only_label;

// Ensembles inside the step-size conditions, built once per (seed, suite, which condition).
const Ensemble& inside(const SuiteContext& ctx, bool theorem_condition) {
  static std::mutex mu;
  static std::map<std::tuple<std::uint64_t, std::string, bool>, Ensemble> cache;
  std::lock_guard<std::mutex> lock(mu);
  const auto key = std::make_tuple(ctx.seed, ctx.suite, theorem_condition);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const int R = ctx.suite == "quick" ? 4 : ctx.suite == "full" ? 30 : 10;
    it = cache
             .emplace(key, inside_condition_ensemble(derive_seed(ctx.seed, theorem_condition ? 7201 : 7200), R,
                                                     theorem_condition))
             .first;
  }
  return it->second;
}

// An [MC] lemma with a step-size condition, on the suite's ensembles and on the one built inside
// the condition; `part` selects the lemma's results or its condition's.
Statement conditioned_mc(std::string label, std::string reference, CheckKind kind, std::string part,
                         bool theorem_condition,
                         std::function<std::vector<CheckResult>(const Ensemble&, const PaperConstants&, bool)> f,
                         bool outside) {
  return {std::move(label), std::move(reference), kind, [=](const SuiteContext& ctx) {
            std::vector<CheckResult> all;
            for (const auto& e : ctx.ensembles) append(all, only_label(f(e, ensemble_constants(e), outside), part));
            if (!outside) {
              const auto& e = inside(ctx, theorem_condition);
              append(all, only_label(f(e, ensemble_constants(e), false), part));
            }
            return all;
          }};
}

// Random nonnegative sequences built with equality (the worst case of Lemma 6), from the seed.
std::vector<Lemma6Sequences> random_equality_sequences(std::uint64_t seed, bool form_b) {
  Rng rng(derive_seed(seed, form_b ? 7301 : 7300));
  std::vector<Lemma6Sequences> out;
  for (int k = 0; k < 20; ++k) {
    const int N = 2 + static_cast<int>(rng.uniform_int(30));
    std::vector<double> b(static_cast<std::size_t>(N + 1)), c(static_cast<std::size_t>(N + 1));
    for (auto& x : b) x = rng.uniform01() < 0.3 ? 0.0 : rng.uniform(0.0, 10.0);
    for (auto& x : c) x = rng.uniform01() < 0.3 ? 0.0 : rng.uniform(0.0, 10.0);
    const double q = rng.uniform(0.01, 0.99), d = rng.uniform(0.0, 2.0);
    auto s = lemma6_equality_sequences(b, c, rng.uniform(0.0, 5.0), rng.uniform(0.0, 5.0), q, d, form_b);
    s.description += ", random #" + std::to_string(k) + " of seed " + std::to_string(seed);
    out.push_back(std::move(s));
  }
  return out;
}
/// The proofs of Lemma lemma tracking and of the accumulated-error lemmas, one statement per
/// printed step (lemma_tracking_steps.cpp, accumulated_error_steps.cpp).
void append_proof_step_statements(std::vector<Statement>& statements) {
  for (const auto& step : tracking_step_labels()) {
    const std::string label = step.label;
    const bool on_constants = label.rfind("eq Y3:", 0) == 0 || label.rfind("Error Y:", 0) == 0;
    statements.push_back(on_runs(label, step.reference,
                                 on_constants    ? CheckKind::Arithmetic
                                 : step.identity ? CheckKind::Identity
                                                 : CheckKind::PathwiseInequality,
                                 [label](const RunInstance& r, const PaperConstants& c) {
                                   return only_label(check_tracking_steps(r, c), label);
                                 }));
  }
  // The steps on constants of the accumulated-error proofs (accumulated_error_steps.cpp).
  for (const auto& label : accumulated_error_step_labels())
    statements.push_back(
        on_runs(label,
                "proof of Lemma " +
                    std::string(label.rfind("error accumulated Y", 0) == 0
                                    ? "accumulated Error Y (Section proof lemma accumulated error Y)"
                                    : "accumulatedErrorX (Section proof lemma accumulated X)") +
                    ", a step on constants",
                label == "error accumulated Y: step lemma6b constants" || label == "error accumulated Y: step A_1"
                    ? CheckKind::Identity
                    : CheckKind::Arithmetic,
                [label](const RunInstance& r, const PaperConstants& c) {
                  return only_label(check_accumulated_error_steps(r, c), label);
                }));
}
}  // namespace

std::vector<Statement> path_statements() {
  std::vector<Statement> statements = {
      on_runs("eq Y2", "proof of Lemma lemma tracking, eq. Y2, pathwise", CheckKind::PathwiseInequality, check_y2),
      on_runs("diff theta", "proof of Lemma lemma tracking, eq. diff theta, pathwise", CheckKind::PathwiseInequality,
              check_diff_theta),
      on_runs("eq Y1", "Lemma lemma tracking, eq. Y1, exact at t = 0 by B12", CheckKind::ConditionalInequality,
              check_y1),
      on_runs("fact 1", "proof of Lemma lemma tracking, eq. fact 1 = (61) of Jiang et al., conditional on F_t, exact",
              CheckKind::ConditionalInequality, check_fact1),
      on_runs(
          "fact 1: coefficient", "proof of Lemma lemma tracking: coefficient of fact 1 <= 12 Phi^2 for 0 <= beta <= 1",
          CheckKind::Arithmetic,
          [](const RunInstance& r, const PaperConstants& c) { return check_fact1_coefficient(c, r.options.momentum); }),
      on_runs("fact 1: gradient step with L_g",
              "the step of (61) of Jiang behind 4 beta^2 L_g^2 in fact 1 (informative; Lemma 1 (ii) does not give it)",
              CheckKind::PathwiseInequality, check_fact1_gradient_lipschitz),
      on_ensembles("fact 1: unconditional", "eq. fact 1, unconditional form, sums over t",
                   CheckKind::MonteCarloInequality, check_fact1_mc),
      on_runs("eq Y3", "proof of Lemma lemma tracking, eq. Y3, conditional on F_t, exact by B12",
              CheckKind::ConditionalInequality, check_y3),
      {"Error Y: step-size condition",
       "Lemma lemma tracking: eta <= mu_F (1-rho^2)/(24 sqrt2 Phi), 0 <= beta <= 1 (suite runs, and the runs built "
       "inside it)",
       CheckKind::Arithmetic,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& r : ctx.runs) all.push_back(check_error_y_condition(r, paper_constants(r)));
         for (const auto& r : inside(ctx, false).runs) all.push_back(check_error_y_condition(r, paper_constants(r)));
         return all;
       }},
      {"Error Y",
       "Lemma lemma tracking, eq. Error Y, conditional on F_t, exact; NotApplicable outside its step-size condition",
       CheckKind::ConditionalInequality,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& r : ctx.runs) append(all, check_error_y(r, paper_constants(r), false));
         const auto& e = inside(ctx, false);
         for (const auto& r : e.runs) append(all, check_error_y(r, paper_constants(r), false));
         return all;
       }},
      on_runs("Error Y: outside condition", "eq. Error Y evaluated outside its step-size condition (informative)",
              CheckKind::ConditionalInequality,
              [](const RunInstance& r, const PaperConstants& c) { return check_error_y(r, c, true); }),
      {"lemma6a", "Lemma lemma6Xin (Lemma 6 of Xin et al.), eq. lemma6a", CheckKind::PathwiseInequality,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& s : random_equality_sequences(ctx.seed, false)) append(all, check_lemma6a(s));
         for (const auto& r : ctx.runs) append(all, check_lemma6_on_run(r, paper_constants(r), false));
         return all;
       }},
      {"lemma6b", "Lemma lemma6Xin (Lemma 6 of Xin et al.), eq. lemma6b", CheckKind::PathwiseInequality,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& s : random_equality_sequences(ctx.seed, true)) append(all, check_lemma6b(s));
         for (const auto& r : ctx.runs) append(all, check_lemma6_on_run(r, paper_constants(r), true));
         return all;
       }},
      conditioned_mc("error accumulated Y: step-size condition",
                     "Lemma accumulated Error Y: eta <= mu_F (1-rho^2)/(24 sqrt2 Phi), beta < 1", CheckKind::Arithmetic,
                     "error accumulated Y: step-size condition", false, check_error_accumulated_y, false),
      conditioned_mc("error accumulated Y",
                     "Lemma accumulated Error Y, eq. error accumulated Y, Monte Carlo over independent runs",
                     CheckKind::MonteCarloInequality, "error accumulated Y", false, check_error_accumulated_y, false),
      conditioned_mc("error accumulated Y: outside condition",
                     "eq. error accumulated Y outside its step-size condition (informative)",
                     CheckKind::MonteCarloInequality, "error accumulated Y: outside condition", false,
                     check_error_accumulated_y, true),
      conditioned_mc("accumulatedErrorX: step-size condition",
                     "Lemma accumulatedErrorX: eta < mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2+Phi^2))), beta < 1",
                     CheckKind::Arithmetic, "accumulatedErrorX: step-size condition", true, check_accumulated_error_x,
                     false),
      conditioned_mc("accumulatedErrorX", "Lemma accumulatedErrorX, Monte Carlo over independent runs",
                     CheckKind::MonteCarloInequality, "accumulatedErrorX", true, check_accumulated_error_x, false),
      conditioned_mc("accumulatedErrorX: outside condition",
                     "Lemma accumulatedErrorX outside its step-size condition (informative)",
                     CheckKind::MonteCarloInequality, "accumulatedErrorX: outside condition", true,
                     check_accumulated_error_x, true),
      on_runs("accumulatedErrorX: pathwise", "proof of Lemma accumulatedErrorX before substituting error accumulated Y",
              CheckKind::PathwiseInequality, check_accumulated_error_x_pathwise),
      on_ensembles("eq v1", "Lemma lemma jiang2021 (Lemma 8 of Jiang et al.), eq. v1", CheckKind::MonteCarloInequality,
                   check_v1),
      on_ensembles("eq v2", "Lemma lemma jiang2021 (Lemma 8 of Jiang et al.), eq. v2", CheckKind::MonteCarloInequality,
                   check_v2),
      on_runs("lemma jiang2021: recursion", "the exact conditional recursion behind Lemma 8 of Jiang et al.",
              CheckKind::Identity,
              [](const RunInstance& r, const PaperConstants&) { return check_v_recursion_identity(r); }),
      on_runs("lemma jiang2021: recursion bound", "its inequality form, conditional on F_t",
              CheckKind::ConditionalInequality, check_v_recursion_bound),
  };
  append_proof_step_statements(statements);
  return statements;
}

}  // namespace mdnpg::proofs_checks

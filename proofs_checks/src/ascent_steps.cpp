// The steps of the proof of Lemma `lemma ascent` (Section `proof lemma ascent`) that are one
// inequality per t between weighted sums of the per-step quantities of ascent_terms.hpp, as
// printed:
//   eq1   V(thetabar^{t+1}) >= V(thetabar^t) + eta <grad V(thetabar^t), dbar^t> - (L eta^2/2) ||dbar^t||^2
//   eq2   0 >= -eta <vbar, dbar> + (eta mu_F/(2n)) ||d||^2 - eta/(2 n mu_F) ||y - 1 ybar||^2
//   eq3   V(thetabar^{t+1}) >= V(thetabar^t) - (4 eta/mu_F)||grad V(thetabar) - vbar||^2 - eta/(2n mu_F)||y - 1
//   ybar||^2
//              + (eta mu_F/(8n))||d||^2 + (eta mu_F/(4n))||d||^2             [needs 0 < eta <= mu_F/(8L), step (c)]
//   eq4   (eta mu_F/(4n))||d||^2 >= (eta mu_F/(8 n G^2)) sum_i ||grad V(theta_i)||^2 - (3 eta/(4 n mu_F))||y - 1
//   ybar||^2
//              - (3 eta/(4 mu_F))||vbar - grad V(thetabar)||^2 - (3 L^2 eta/(4 n mu_F))||theta - 1 thetabar||^2
//   eq5   V(thetabar^{t+1}) >= V(thetabar^t) - (19 eta/(4 mu_F))||grad V(thetabar) - vbar||^2 + (eta mu_F/(8n))||d||^2
//              + (eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 - (5 eta/(4 n mu_F))||y - 1 ybar||^2
//              - (3 L^2 eta/(4 n mu_F))||theta - 1 thetabar||^2                       [needs the condition]
//   eq6   ||grad V(thetabar) - vbar||^2 <= (2L^2/n)||theta - 1 thetabar||^2 + 2||gradbar V(theta) - vbar||^2,
//         with its fact ||grad V(thetabar) - gradbar V(theta)||^2 <= (L^2/n)||theta - 1 thetabar||^2
//   tmp 3 V(thetabar^{t+1}) >= V(thetabar^t) - (19 eta/(2 mu_F))||gradbar V(theta) - vbar||^2 + (eta mu_F/(8n))||d||^2
//              + (eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 - (5 eta/(4 n mu_F))||y - 1 ybar||^2
//              - (41 L^2 eta/(4 n mu_F))||theta - 1 thetabar||^2                      [needs the condition]
// and the [ARITH] step (c) of eq3: with gamma = mu_F/8, (eta mu_F - 2 gamma eta - 2 L eta^2)/(4n) >= eta mu_F/(8n).
//
// One row of step_table() per step: its label, the inequality as checked, the terms of each side
// (coefficient x quantity of StepTerms) and whether it needs the step-size condition. Every
// inequality is checked in the form "positive terms <= positive terms" (negative terms moved
// across), so that lhs/rhs is a tightness ratio; the inequality is the same. eq1 is checked as
// "minus the second-order remainder <= its bound" (both sides of the printed form can be
// negative). grad V is the exact gradient of the global V = mean_j V_j; gradbar V(theta) =
// mean_i grad V_i(theta_i); vbar^t is the mean of the run's v^t (= ybar^{t+1}, checked by
// `average tracking`). Tolerance of a row (ascent_terms.hpp): 8 m u sum |terms| (a V difference
// counted as its two V values), plus 2 e_V when a V difference enters, plus coefficient x the
// allowance of each squared difference of computed vectors, plus eq1's rounding of the
// average-tracking step. tmp1 and tmp2 are per agent (their own loop, step_tmp1_tmp2.cpp).
// Can show: a violation of a step on a realised path (pathwise), and how loose it is. Cannot
// show: anything in expectation.
#include <cmath>
#include <vector>

#include "ascent_terms.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/text.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {
namespace {
using namespace ascent_detail;

/// The constants a coefficient is made of, for one step (n = the step's number of agents).
struct Constants {
  double eta, mu, G2, L, L2, n;
};
using Coefficient = double (*)(const Constants&);

/// coefficient x quantity. `dV` marks the term V(thetabar^{t+1}) - V(thetabar^t) (quantity
/// unused). `allowance`: the rounding allowance of a squared difference of computed vectors
/// (ascent_terms.hpp), added as coefficient x allowance. `shown`: the term's value is printed in
/// the witness under this name.
struct Term {
  Coefficient coefficient;
  double StepTerms::*quantity = nullptr;
  double StepTerms::*allowance = nullptr;
  bool dV = false;
  const char* shown = nullptr;
};

struct StepRow {
  AscentStep step;
  const char* label;
  const char* inequality;  ///< the inequality as checked, lhs <= rhs
  std::vector<Term> lhs, rhs;
  bool needs_condition;  ///< 0 < eta <= mu_F/(8L): eq3 (its step (c)) and the steps built on it, eq5 and tmp 3
  /// A further tolerance term (eq1: the rounding of thetabar^{t+1} - thetabar^t = eta dbar^t).
  double (*extra_tolerance)(const Constants&, const StepTerms&) = nullptr;
};

Term dV(Coefficient k) { return {k, nullptr, nullptr, true}; }

const std::vector<StepRow>& step_table() {
  using S = StepTerms;
  static const std::vector<StepRow> rows = {
      {AscentStep::Eq1,
       "eq1",
       "eta <grad V(thetabar^t), dbar^t> - (V(thetabar^{t+1}) - V(thetabar^t)) <= (L eta^2/2)||dbar^t||^2",
       {{[](const Constants& k) { return k.eta; }, &S::ip_grad_dbar}, dV([](const Constants&) { return -1.0; })},
       {{[](const Constants& k) { return k.L * k.eta * k.eta / 2; }, &S::dbar2, nullptr, false,
         "(L eta^2/2)||dbar||^2"}},
       false,
       // The proof's first line has <grad V, thetabar^{t+1} - thetabar^t>; replacing the increment by
       // eta dbar^t (the average-tracking identity) is exact up to the computed residual delta plus its
       // rounding, which moves both sides by at most (||grad V|| + L ||eta dbar||) (delta + 4u size).
       [](const Constants& k, const StepTerms& s) {
         const double delta = s.mean_step_residual + 4 * tol::kUnitRoundoff * s.mean_step_size;
         return (s.grad_at_mean_norm + k.L * k.eta * std::sqrt(s.dbar2)) * delta;
       }},
      {AscentStep::Eq2,
       "eq2",
       "(eta mu_F/(2n))||d||^2 <= eta <vbar, dbar> + eta/(2n mu_F)||y - 1 ybar||^2 (eq2 rearranged)",
       {{[](const Constants& k) { return k.eta * k.mu / (2 * k.n); }, &S::d2}},
       {{[](const Constants& k) { return k.eta; }, &S::ip_vbar_dbar},
        {[](const Constants& k) { return k.eta / (2 * k.n * k.mu); }, &S::y_cons}},
       false},
      {AscentStep::Eq3,
       "eq3",
       "(eta mu_F/(8n))||d||^2 + (eta mu_F/(4n))||d||^2 <= V(thetabar^{t+1}) - V(thetabar^t) + (4 eta/mu_F)||grad "
       "V(thetabar) - vbar||^2 + eta/(2n mu_F)||y - 1 ybar||^2",
       {{[](const Constants& k) { return k.eta * k.mu / (8 * k.n); }, &S::d2},
        {[](const Constants& k) { return k.eta * k.mu / (4 * k.n); }, &S::d2}},
       {dV([](const Constants&) { return 1.0; }),
        {[](const Constants& k) { return 4 * k.eta / k.mu; }, &S::err_mean2, &S::e_err_mean2},
        {[](const Constants& k) { return k.eta / (2 * k.n * k.mu); }, &S::y_cons}},
       true},
      {AscentStep::Eq4,
       "eq4",
       "(eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 <= (eta mu_F/(4n))||d||^2 + (3eta/(4n mu_F))||y - 1 ybar||^2 + "
       "(3eta/(4mu_F))||vbar - grad V(thetabar)||^2 + (3L^2 eta/(4n mu_F))||theta - 1 thetabar||^2",
       {{[](const Constants& k) { return k.eta * k.mu / (8 * k.n * k.G2); }, &S::sum_grad2}},
       {{[](const Constants& k) { return k.eta * k.mu / (4 * k.n); }, &S::d2},
        {[](const Constants& k) { return 3 * k.eta / (4 * k.n * k.mu); }, &S::y_cons},
        {[](const Constants& k) { return 3 * k.eta / (4 * k.mu); }, &S::err_mean2, &S::e_err_mean2},
        {[](const Constants& k) { return 3 * k.L2 * k.eta / (4 * k.n * k.mu); }, &S::theta_cons}},
       false},
      {AscentStep::Eq5,
       "eq5",
       "(eta mu_F/(8n))||d||^2 + (eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 <= V(thetabar^{t+1}) - V(thetabar^t) + "
       "(19 eta/(4mu_F))||grad V(thetabar) - vbar||^2 + (5eta/(4n mu_F))||y - 1 ybar||^2 + (3L^2 eta/(4n mu_F))||theta "
       "- 1 thetabar||^2",
       {{[](const Constants& k) { return k.eta * k.mu / (8 * k.n); }, &S::d2},
        {[](const Constants& k) { return k.eta * k.mu / (8 * k.n * k.G2); }, &S::sum_grad2}},
       {dV([](const Constants&) { return 1.0; }),
        {[](const Constants& k) { return 19 * k.eta / (4 * k.mu); }, &S::err_mean2, &S::e_err_mean2},
        {[](const Constants& k) { return 5 * k.eta / (4 * k.n * k.mu); }, &S::y_cons},
        {[](const Constants& k) { return 3 * k.L2 * k.eta / (4 * k.n * k.mu); }, &S::theta_cons}},
       true},
      {AscentStep::Eq6Fact,
       "ascent: eq (6) fact",
       "||grad V(thetabar) - gradbar V(theta)||^2 <= (L^2/n)||theta - 1 thetabar||^2",
       // lhs is the squared norm of a difference of two exact gradients (allowance e_gap).
       {{[](const Constants&) { return 1.0; }, &S::gap_mean_bar2, &S::e_gap}},
       {{[](const Constants& k) { return k.L2 / k.n; }, &S::theta_cons}},
       false},
      {AscentStep::Eq6,
       "eq6",
       "||grad V(thetabar) - vbar||^2 <= (2L^2/n)||theta - 1 thetabar||^2 + 2||gradbar V(theta) - vbar||^2",
       {{[](const Constants&) { return 1.0; }, &S::err_mean2, &S::e_err_mean2}},
       {{[](const Constants& k) { return 2 * k.L2 / k.n; }, &S::theta_cons},
        {[](const Constants&) { return 2.0; }, &S::err_bar2, &S::e_err_bar2}},
       false},
      {AscentStep::Tmp3,
       "tmp 3",
       "(eta mu_F/(8n))||d||^2 + (eta mu_F/(8nG^2)) sum_i ||grad V(theta_i)||^2 <= V(thetabar^{t+1}) - V(thetabar^t) + "
       "(19 eta/(2mu_F))||gradbar V(theta) - vbar||^2 + (5eta/(4n mu_F))||y - 1 ybar||^2 + (41L^2 eta/(4n "
       "mu_F))||theta - 1 thetabar||^2",
       {{[](const Constants& k) { return k.eta * k.mu / (8 * k.n); }, &S::d2},
        {[](const Constants& k) { return k.eta * k.mu / (8 * k.n * k.G2); }, &S::sum_grad2}},
       {dV([](const Constants&) { return 1.0; }),
        {[](const Constants& k) { return 19 * k.eta / (2 * k.mu); }, &S::err_bar2, &S::e_err_bar2},
        {[](const Constants& k) { return 5 * k.eta / (4 * k.n * k.mu); }, &S::y_cons},
        {[](const Constants& k) { return 41 * k.L2 * k.eta / (4 * k.n * k.mu); }, &S::theta_cons}},
       true},
  };
  return rows;
}

const StepRow& row_of(AscentStep step) {
  for (const auto& row : step_table())
    if (row.step == step) return row;
  throw InvalidInput("ascent checks", "step", "", std::to_string(static_cast<int>(step)), "a step of the table");
}

/// The row's inequality at one step t: the sides summed left to right, the tolerance and witness as
/// described at the top of this file.
CheckResult evaluate(const StepRow& row, const std::string& label, const Rounding& ro, const Constants& k0,
                     const RunInstance& r, const StepTerms& s) {
  Constants k = k0;
  k.n = s.n;
  const double dv = s.V_next - s.V_t;
  std::vector<double> rounded;     // for ro.terms (which takes |.|): each term, a V difference as its two values
  std::vector<double> allowances;  // coefficient x allowance, added to the tolerance one by one
  bool has_dV = false;
  std::string shown;
  const auto side = [&](const std::vector<Term>& terms) {
    double sum = 0;
    for (std::size_t j = 0; j < terms.size(); ++j) {
      const Term& term = terms[j];
      const double coefficient = term.coefficient(k), value = coefficient * (term.dV ? dv : s.*term.quantity);
      sum = j == 0 ? value : sum + value;
      if (term.dV) {
        has_dV = true;
        rounded.push_back(s.V_next);
        rounded.push_back(s.V_t);
      } else {
        rounded.push_back(value);
      }
      if (term.allowance) allowances.push_back(coefficient * s.*term.allowance);
      if (term.shown) shown += std::string(", ") + term.shown + " = " + format_general(value);
    }
    return sum;
  };
  const double lhs = side(row.lhs), rhs = side(row.rhs);
  double tolerance = ro.terms(rounded);
  if (has_dV) tolerance += 2 * ro.eV;
  for (double a : allowances) tolerance += a;
  if (row.extra_tolerance) tolerance += row.extra_tolerance(k, s);
  std::string witness = where(r, s.t);
  if (has_dV) witness += "; V(thetabar^{t+1}) - V(thetabar^t) = " + format_general(dv);
  if (!shown.empty()) witness += has_dV ? shown : "; " + shown.substr(2);
  return le(label, row.inequality, lhs, rhs, tolerance, witness);
}
}  // namespace

const char* ascent_step_label(AscentStep step) { return row_of(step).label; }

bool ascent_step_needs_condition(AscentStep step) { return row_of(step).needs_condition; }

std::vector<CheckResult> check_ascent_step(AscentStep step, const RunInstance& r, const PaperConstants& c,
                                           ConditionRegion region) {
  const StepRow& row = row_of(step);
  if (!row.needs_condition && region == ConditionRegion::Outside)
    throw InvalidInput("check_ascent_step", "region", row.label, "outside its condition",
                       "Inside: the step has no step-size condition");
  const auto ro = rounding(r, c);
  const Constants k{r.options.step_size, c.mu_F, c.G * c.G, c.L, c.L * c.L, 0};
  const auto eval = [&](const std::string& label) {
    return per_step(r, [&](const StepTerms& s) { return evaluate(row, label, ro, k, r, s); });
  };
  if (!row.needs_condition) return eval(row.label);
  return conditional(r, c, row.label, region, eval);
}

std::vector<CheckResult> check_eq3_arithmetic(const RunInstance& r, const PaperConstants& c) {
  const double eta = r.options.step_size, mu = c.mu_F, n = static_cast<double>(r.W.rows()), gamma_free = mu / 8;
  const double a = eta * mu, b = 2 * gamma_free * eta, q = 2 * c.L * eta * eta;
  const double lhs = eta * mu / (8 * n), rhs = (a - b - q) / (4 * n);
  // Floating constants: each side a few rounded operations on terms of size |a|, |b|, |q| (at
  // eta = mu_F/(8L) exactly the two sides are equal, so rounding must not decide): 8 u sum / (4n).
  return {le("ascent: eq (3) step (c) condition",
             "(eta mu_F - 2 gamma eta - 2 L eta^2)/(4n) >= eta mu_F/(8n) with gamma = mu_F/8", lhs, rhs,
             8 * tol::kUnitRoundoff * (a + b + q) / (4 * n), r.description + "; " + ascent_condition(r, c).witness,
             CheckKind::Arithmetic)};
}

}  // namespace mdnpg::proofs_checks

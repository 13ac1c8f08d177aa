// The result of checking one statement of the paper on one instance, and the comparison
// helpers every check uses (modelled on Boost.Math's check_le): an identity is compared to a
// tolerance derived from the size of its terms; an inequality reports lhs, rhs, slack and ratio;
// a statement whose hypothesis is false for the instance gets `not_applicable`. Every check of
// proofs_checks builds its results with these; no check prints or uses gtest.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace mdnpg::proofs_checks {

/// A bound at least this many times the quantity it bounds is reported Vacuous: three orders of
/// magnitude, where the bound no longer tells the quantity's size.
inline constexpr double kVacuousFactor = 1e3;
/// A ratio lhs / rhs at or above this is reported Tight: within 1e-6 of equality, 1e10 times the
/// unit roundoff (so not rounding) and below any slack a modelling choice leaves.
inline constexpr double kTightRatio = 1.0 - 1e-6;
/// u = 2^-53, the unit roundoff of IEEE double precision.
inline constexpr double kUnitRoundoff = 0x1p-53;
/// The rounding allowance of a comparison whose two sides each come from at most `operations`
/// rounded operations on terms of magnitude at most `scale`: 2 m u scale, the first-order bound
/// gamma_m = m u / (1 - m u) of a chain of m roundings (Higham, Accuracy and Stability of Numerical
/// Algorithms, Lemma 3.1), once per side. Each call site states its m beside the call.
inline double rounding_tolerance(double operations, double scale) {
  return 2.0 * operations * kUnitRoundoff * std::abs(scale);
}

/// The kinds of statement.
enum class CheckKind { Identity, PathwiseInequality, ConditionalInequality, MonteCarloInequality, Arithmetic };
/// Holds: within tolerance with room; Tight: holds with ratio >= kTightRatio (inequalities);
/// Vacuous: holds but the bound is >= kVacuousFactor times the quantity; Fails: violated beyond tolerance;
/// NotApplicable: a hypothesis of the statement is false for this instance; Inconclusive: the
/// evaluation neither confirms nor refutes the statement: for [MC], the 95% interval of
/// E[rhs - lhs] contains both 0 and negative values (more runs are needed); for a limit estimated
/// numerically (`npg optimization`), its error bar reaches half-way to the competing value.
enum class Verdict { Holds, Tight, Vacuous, Fails, NotApplicable, Inconclusive };

/// What kind of evidence one evaluation is (proofs_checks/README.md, "Evidence classes"). Only
/// Independent evaluations count as support for a statement; a failure fails it whatever its class.
///   Independent: the two sides come from computations that share no code below the statement's
///                own arithmetic (two DPs, enumeration against a DP, a closed form against a solver).
///   Consistency: one route on both sides (the same routine, or two routines built on one shared
///                step): it can catch a bookkeeping error, not an error of the mathematics.
///   Structural:  true for every input meeting the premises at these constants (the note says why
///                and at which threshold it could fail); it cannot fail on this instance.
///   Condition:   arithmetic on parameters (a step-size condition, a threshold).
enum class Evidence { Independent, Consistency, Structural, Condition };

const char* to_string(CheckKind k);
const char* to_string(Verdict v);
const char* to_string(Evidence e);

struct CheckResult {
  std::string label;     ///< the paper's LaTeX label, e.g. "eqErrorX"
  std::string equation;  ///< the statement in plain text
  CheckKind kind = CheckKind::Identity;
  double lhs = 0, rhs = 0;
  double slack = 0;      ///< rhs - lhs (inequalities) or -|lhs - rhs| (identities)
  double ratio = 0;      ///< lhs / rhs
  double tolerance = 0;  ///< the derived tolerance the verdict used
  Verdict verdict = Verdict::NotApplicable;
  std::string witness;  ///< instance description, small enough to rerun
  /// Monte Carlo statements: the 95% confidence interval of the mean paired difference
  /// rhs - lhs over `samples` independent runs (NaN otherwise).
  double ci_low = NAN, ci_high = NAN;
  int samples = 0;
  Evidence evidence = Evidence::Independent;  ///< see Evidence; check_condition gives Condition
  std::string evidence_note;  ///< Consistency: the shared route; Structural: why it cannot fail, and where it could
  bool passed() const { return verdict != Verdict::Fails; }
};

/// The decisions behind the verdicts, shared by the builders below and the sensitivity
/// (checks.hpp bound_sensitivity): |lhs - rhs| <= tolerance; both sides within tolerance of 0;
/// lhs <= rhs + tolerance or both sides at rounding level. NaN fails.
bool identity_holds(double lhs, double rhs, double tolerance);
bool at_rounding_level(double lhs, double rhs, double tolerance);
bool le_holds(double lhs, double rhs, double tolerance);

/// |lhs - rhs| <= tolerance, with tolerance = c * m * u * scale supplied by the caller
/// (derived from the number of rounded operations m and the size `scale` of the terms).
CheckResult check_identity(std::string label, std::string equation, double lhs, double rhs, double tolerance,
                           std::string witness);
/// lhs <= rhs + tolerance, the tolerance derived by the caller (rounding_tolerance; a negative one
/// throws std::invalid_argument). Verdict Tight when lhs/rhs >= kTightRatio and Vacuous when
/// rhs >= kVacuousFactor lhs > 0.
/// When both sides are at rounding level (|lhs|, |rhs| <= tolerance) the result holds trivially,
/// with ratio 0.
CheckResult check_le(std::string label, std::string equation, double lhs, double rhs, double tolerance,
                     std::string witness);

/// [MC] E[lhs] <= E[rhs] from R paired samples (lhs_k, rhs_k), k = 1..R, of independent runs
///: the paired differences rhs_k - lhs_k have mean m and a 95% Student-t
/// confidence interval [m - t s/sqrt(R), m + t s/sqrt(R)] (Boost.Math students_t, R - 1 degrees of
/// freedom). Fails when the whole interval lies below 0, Inconclusive when it reaches below 0
/// but not entirely (a violation is as plausible as the statement); otherwise holds, with
/// Vacuous when mean rhs >= kVacuousFactor mean lhs and Tight when mean lhs / mean rhs >= kTightRatio. lhs,
/// rhs are the sample means; ratio = mean lhs / mean rhs. Needs R >= 2.
CheckResult check_mean_le(std::string label, std::string equation, const std::vector<double>& lhs,
                          const std::vector<double>& rhs, std::string witness);

/// [ARITH] a computed condition (e.g. a step-size bound of a lemma) for a configuration: holds
/// when `condition` is true; lhs and rhs are the two sides of the condition as numbers
/// (lhs <= rhs is the condition), reported with ratio and slack.
CheckResult check_condition(std::string label, std::string equation, double lhs, double rhs, std::string witness);

/// r demoted to Consistency evidence: `route` names the computation both sides share.
CheckResult as_consistency(CheckResult r, std::string route);
/// r marked Structural: `why` says why it holds for every input meeting the premises at these
/// constants and at which threshold it could fail.
CheckResult as_structural(CheckResult r, std::string why);
/// Every result of rs marked with the same class and note.
std::vector<CheckResult> with_evidence(std::vector<CheckResult> rs, Evidence e, const std::string& note);

/// A NotApplicable result: a hypothesis of the statement is false for this instance, with the
/// reason in `witness`. lhs and rhs are what the caller could still compute (kept for
/// information; NaN when nothing was computed); slack, ratio and tolerance are 0, so a summary's
/// worst ratio comes from the instances where the statement applies.
CheckResult not_applicable(std::string label, std::string equation, CheckKind kind, std::string witness,
                           double lhs = NAN, double rhs = NAN);

}  // namespace mdnpg::proofs_checks

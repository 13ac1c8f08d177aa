// The rate study's log-log slope fits with confidence intervals over seeds (rate.hpp), and the
// fits over a sweep's cells: in nT, in T at fixed n, in n at fixed T.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mdnpg/verify/rate_study.hpp"

namespace mdnpg::verify {

/// Ordinary least squares of log y on log x: log y = intercept + slope log x.
struct LineFit {
  double slope = 0;
  double intercept = 0;
};
/// Needs >= 2 distinct x; all x, y > 0 and finite (throws std::invalid_argument otherwise).
LineFit fit_loglog(const std::vector<double>& x, const std::vector<double>& y);

/// The slope of one design over S seeds.
///
/// Method: fit per seed, then a Student-t interval over seeds. Each seed s gives one OLS slope
/// b_s of the same design (the same cells, one independent run each); the b_s are i.i.d., so
///   CI = mean(b) +- t_{0.975, S-1} sd(b) / sqrt(S)   (Boost.Math students_t quantile)
/// is an interval for E[b], the least-squares slope of the design, with no assumption about the
/// residuals around the line. A pooled-regression CI would instead assume independent,
/// homoscedastic residuals around a straight line; here the log curve is not straight (the
/// Corollary's bound has four terms of different exponents) and the cells of one seed share the
/// seed's random stream, so those residuals are neither independent nor noise; their spread
/// would be mistaken for uncertainty. Needs S >= 2 for an interval (S = 1: the CI is NaN).
struct SlopeEstimate {
  double slope = 0;                ///< mean of the per-seed slopes
  double intercept = 0;            ///< mean of the per-seed intercepts
  double ci_low = 0, ci_high = 0;  ///< 95% Student-t interval for the slope (NaN when S < 2)
  int seeds = 0;
  std::vector<double> per_seed_slopes;
  double per_seed_sd = std::numeric_limits<double>::quiet_NaN();  ///< sample sd of per_seed_slopes (NaN when S < 2)
};
/// The mean of per-seed slopes (or of any per-seed statistic, e.g. a paired difference of two
/// slopes) with the Student-t interval over seeds above: slope, ci_low, ci_high, seeds,
/// per_seed_slopes and per_seed_sd (the intercept is 0). No seeds: NaN; one seed: no interval.
SlopeEstimate interval_over_seeds(std::vector<double> per_seed_slopes, double confidence = 0.95);
/// per_seed[s] = (x, y) points of seed s (the same design in every seed).
SlopeEstimate estimate_slope(const std::vector<std::pair<std::vector<double>, std::vector<double>>>& per_seed,
                             double confidence = 0.95);

/// The claimed exponent of the Remark after Corollary `corollary`.
inline constexpr double kClaimedExponent = -2.0 / 3.0;
/// The verdict on a slope against the claimed exponent (-2/3 of the Remark after Corollary
/// `corollary`, read as a bound: a decay at least as fast as (nT)^{-2/3}), from the 95% CI:
///   "consistent"          ci_low <= claimed and ci_high < 0 (a slope as steep as claimed is in
///                         the CI, and the CI excludes no decay);
///   "inconclusive"        ci_low <= claimed and ci_high >= 0 (the CI contains both the claimed
///                         exponent and 0: the data cannot tell the claimed decay from no decay);
///   "slower than claimed" ci_low > claimed (the whole CI is above the claimed exponent);
///   "undetermined"        no CI (fewer than 2 seeds).
/// The comparisons are exact (no tolerance): the CI itself carries the statistical uncertainty,
/// and its endpoints are never computed to be exactly -2/3 or 0 except by construction.
std::string slope_verdict(const SlopeEstimate& e, double claimed = kClaimedExponent);
/// The verdict of a baseline's fit: the -2/3 is MDNPG's claim (the Remark after Corollary
/// `corollary`), not theirs, so they get their slope and CI and no verdict word.
inline constexpr const char* kNoVerdict = "no verdict (the claim is MDNPG's; slope and CI only)";

/// A fit over the cells of one (algorithm, topology): kind "nT" (all n and T), "T" (fixed n =
/// `fixed`) or "n" (fixed T = `fixed`).
struct RateFit {
  RateAlgorithm algorithm = RateAlgorithm::Mdnpg;
  std::string topology;
  std::string kind;
  int fixed = 0;
  int points = 0;  ///< cells per seed
  SlopeEstimate estimate;
  std::string verdict;
  std::string describe() const;  ///< one line: slope, CI, verdict
};
std::vector<RateFit> fit_rates(const RateStudyOptions& o, const std::vector<CellResult>& cells);

}  // namespace mdnpg::verify

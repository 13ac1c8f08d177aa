// The rate study's controls with known rates and its power analysis (verify/rate_controls.hpp).
#include <gtest/gtest.h>

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <iostream>

#include "mdnpg/verify/rate_controls.hpp"

namespace mdnpg::verify {
namespace {

double half_width(double sd, int S) {
  const boost::math::students_t dist(S - 1);
  return boost::math::quantile(boost::math::complement(dist, 0.025)) * sd / std::sqrt(static_cast<double>(S));
}

TEST(RateControls, SeedsToSeparateIsTheSmallestSeedCountWhoseHalfWidthIsBelowASixth) {
  for (double sd : {0.01, 0.05, 0.1, 0.2, 0.5, 1.0}) {
    const int S = seeds_to_separate(sd);
    ASSERT_GE(S, 2);
    EXPECT_LT(half_width(sd, S), kSeparationHalfGap) << sd;
    if (S > 2) {
      EXPECT_GE(half_width(sd, S - 1), kSeparationHalfGap) << sd;  // the smallest such S
    }
  }
  // t_{0.975,1} = 12.706: sd = 0.01 separates at 2 seeds (12.706 * 0.01 / sqrt2 = 0.09 < 1/6)
  EXPECT_EQ(seeds_to_separate(0.01), 2);
  EXPECT_EQ(seeds_to_separate(0.0), 2);
  EXPECT_EQ(seeds_to_separate(1e3), kMaxSeedsNeeded + 1);
  EXPECT_THROW(seeds_to_separate(NAN), std::invalid_argument);
  EXPECT_THROW(seeds_to_separate(-1), std::invalid_argument);
}

TEST(RateControls, TheDefaultStudysFitTellsMinusOneThirdFromMinusTwoThirds) {
  const auto o = default_rate_study();
  const auto res = run_rate_controls(o);
  ASSERT_EQ(res.size(), 2u);
  const auto& slow = res[0];
  const auto& fast = res[1];
  EXPECT_NEAR(slow.kind.expected_exponent, -1.0 / 3, 1e-15);
  EXPECT_TRUE(slow.passed) << slow.verdict;
  EXPECT_GT(slow.estimate.ci_low, kClaimedExponent);  // rejects -2/3
  EXPECT_TRUE(fast.passed) << fast.verdict;
  EXPECT_LE(fast.estimate.ci_low, kClaimedExponent);  // does not reject -2/3
  EXPECT_GE(fast.estimate.ci_high, kClaimedExponent);
  EXPECT_NE(power_summary(res).find("the controls pass"), std::string::npos);
  // Deterministic in the root seed: the same numbers again.
  const auto again = run_rate_controls(o);
  EXPECT_EQ(again[1].measured, fast.measured);
}

// Negative control: a curvature too small for the floor to build up before the grid's small T
// (lambda = 1, eta = 0.5 T^{-1/3}) flattens the -2/3 control's slope (measured -0.53 [-0.59,
// -0.48]), and the study must then say it lacks the power instead of passing.
TEST(RateControls, APreAsymptoticGridIsReportedAsLackingPower) {
  RateControlOptions weak;
  weak.lambda = 1.0;
  weak.c_eta = 0.5;
  const auto res = run_rate_controls(default_rate_study(), weak);
  EXPECT_FALSE(res[1].passed) << res[1].verdict;
  EXPECT_NE(power_summary(res).find("lacks the power"), std::string::npos);
}

TEST(RateControls, TheControlStartsAtTheRegularizedMaximizer) {
  const auto o = default_rate_study();
  const RateControlOptions c;
  const auto start = regularized_maximizer(o, c);
  // Without noise the control's measured quantity is the squared gradient at the maximizer.
  RateControlOptions quiet = c;
  quiet.sigma = 0;
  EXPECT_LE(run_rate_control(o, quiet, rate_control_kinds()[0], 10, 1, start), 1e-24);
  EXPECT_THROW(run_rate_control(o, c, rate_control_kinds()[0], 0, 1, start), std::invalid_argument);
}

// Verdict words only for the algorithm whose claim the -2/3 is: MDNPG's fits get one of the
// verdicts, the baselines' fits their slope and CI with kNoVerdict.
TEST(RateControls, OnlyMdnpgsFitsGetAVerdictWord) {
  const auto o = quick_rate_study();
  std::vector<CellResult> cells;
  for (const auto& c : enumerate_cells(o)) cells.push_back(run_cell(o, c));
  int mdnpg = 0, baselines = 0;
  for (const auto& f : fit_rates(o, cells)) {
    if (f.algorithm == RateAlgorithm::Mdnpg) {
      ++mdnpg;
      EXPECT_EQ(f.verdict, slope_verdict(f.estimate));
    } else {
      ++baselines;
      EXPECT_EQ(f.verdict, kNoVerdict);
      EXPECT_TRUE(std::isfinite(f.estimate.slope));  // the slope and CI are still reported
    }
  }
  EXPECT_GT(mdnpg, 0);
  EXPECT_GT(baselines, 0);
}

}  // namespace
}  // namespace mdnpg::verify

namespace mdnpg::verify {
namespace {

// The variance-dominated instance on the default study's grid and seeds (rate_controls.hpp): the
// finding is that the slopes of MDNPG with and without variance reduction separate (the paired
// difference's 95% CI lies above 0); the measured slopes and the top-decade ones are reported, not
// asserted against the theory's -2/3 and -1/3 (the small T are pre-asymptotic, see the header).
TEST(RateVariance, WithAndWithoutVarianceReductionTheSlopesSeparate) {
  auto o = default_rate_study();
  o.threads = 2;
  const auto r = run_variance_study(o);
  std::cout << r.summary << "\n";
  for (const auto& f : r.fits)
    std::cout << "  " << f.name << ": " << f.estimate.slope << ", top decade " << f.top_decade.slope << " ["
              << f.top_decade.ci_low << ", " << f.top_decade.ci_high << "], seeds needed " << f.seeds_needed << "\n";
  ASSERT_EQ(r.fits.size(), 3u);
  for (const auto& f : r.fits) {
    ASSERT_EQ(f.measured.size(), static_cast<std::size_t>(o.seeds)) << f.name;
    for (const auto& row : f.measured)
      for (double m : row) EXPECT_TRUE(std::isfinite(m) && m > 0) << f.name;
    EXPECT_EQ(f.top_decade.seeds, o.seeds) << f.name;  // T = 1000, 3162, 10000
    EXPECT_GE(f.seeds_needed, 2) << f.name;
  }
  EXPECT_EQ(r.fits[0].verdict, slope_verdict(r.fits[0].estimate));  // MDNPG's claim: a verdict word
  EXPECT_EQ(r.fits[1].verdict, kNoVerdict);
  EXPECT_EQ(r.fits[2].verdict, kNoVerdict);
  EXPECT_TRUE(r.separate) << r.summary;
  EXPECT_GT(r.difference.ci_low, 0) << r.summary;
  EXPECT_LT(r.fits[0].estimate.slope, r.fits[1].estimate.slope) << r.summary;
  EXPECT_NE(r.summary.find("the slopes separate"), std::string::npos) << r.summary;
}

// The negative control: with c_beta so large that beta = 1 at every T, "mdnpg" is the run without
// variance reduction (same configuration, same seeds): the difference is exactly 0 and the slopes
// cannot separate. Reproducibility: the same study twice, on 1 and on 2 threads, bit for bit.
TEST(RateVariance, WithoutVarianceReductionOnBothSidesNothingSeparatesAndRunsAreReproducible) {
  auto o = quick_rate_study();
  VarianceStudyOptions v;
  v.constants.c_beta = 1e9;
  o.threads = 1;
  const auto a = run_variance_study(o, v);
  for (double d : a.difference.per_seed_slopes) EXPECT_EQ(d, 0.0);
  EXPECT_FALSE(a.separate) << a.summary;
  EXPECT_EQ(a.fits[0].measured, a.fits[1].measured);
  o.threads = 2;
  const auto b = run_variance_study(o, v);
  EXPECT_EQ(a.fits[2].measured, b.fits[2].measured);
  EXPECT_EQ(a.fits[0].measured, b.fits[0].measured);
  EXPECT_EQ(a.summary, b.summary);
}

}  // namespace
}  // namespace mdnpg::verify

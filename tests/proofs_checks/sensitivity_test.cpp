// Every statement's verdict flips at its reported sensitivity (checks.hpp bound_sensitivity,
// suite.hpp iterate_sensitivity), on the quick suite: at the bracket's two ends the statement is
// rerun (iterates) or re-decided with its bound scaled (bound), and the verdict must differ.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"

namespace mdnpg::proofs_checks {
namespace {

const SuiteContext& quick_suite() {
  static const SuiteContext ctx = make_suite("quick", 0);
  return ctx;
}

bool fails(const Statement& s, const SuiteContext& ctx) { return summarize(s.run(ctx)).violations > 0; }

TEST(SensitivityTest, EveryStatementFlipsAtItsBoundScale) {
  int finite = 0;
  for (const auto& s : statements()) {
    const auto res = s.run(quick_suite());
    const auto b = bound_sensitivity(res);
    if (!std::isfinite(b.scale) || b.scale == 0) continue;  // Monte Carlo only, or nothing in range flips it
    ++finite;
    EXPECT_EQ(b.holds_at(1.0), summarize(res).violations == 0) << s.label;
    EXPECT_TRUE(b.holds_at(b.bracket_high)) << s.label;
    EXPECT_FALSE(b.holds_at(b.bracket_low)) << s.label;
    // The bracket is tight: relative width below 1e-12 (80 halvings of the log range).
    EXPECT_LE(b.bracket_high / b.bracket_low - 1, 1e-12) << s.label;
    // For a statement decided by one inequality the flip is its worst ratio: lhs <= f rhs.
    const auto sum = summarize(res);
    if (sum.kind == CheckKind::PathwiseInequality && sum.worst.tolerance == 0 && sum.worst.ratio > 0) {
      EXPECT_NEAR(b.scale, sum.worst_ratio, 1e-12 * sum.worst_ratio) << s.label;
    }
  }
  EXPECT_GT(finite, 60);
}

TEST(SensitivityTest, EveryStatementFlipsAtItsIterateCorruptionOrIsReportedInsensitive) {
  int sensitive = 0, insensitive = 0;
  for (const auto& s : statements()) {
    const auto it = iterate_sensitivity(s, quick_suite(), 12);
    const bool base = fails(s, quick_suite());
    EXPECT_EQ(it.fails_uncorrupted, base) << s.label;
    if (std::isinf(it.delta)) {
      ++insensitive;
      EXPECT_EQ(fails(s, corrupt_iterates(quick_suite(), kIterateCorruptionMax)), base) << s.label;
      continue;
    }
    ++sensitive;
    // Rerun at the two ends of the bracket: unchanged below, flipped at the reported delta.
    if (it.bracket_low < it.bracket_high) {
      EXPECT_EQ(fails(s, corrupt_iterates(quick_suite(), it.bracket_low)), base) << s.label;
    }
    bool flipped = false;
    try {
      flipped = fails(s, corrupt_iterates(quick_suite(), it.delta)) != base;
    } catch (const std::exception&) {
      flipped = true;  // counted as a flip by iterate_sensitivity too
    }
    EXPECT_TRUE(flipped) << s.label << " at " << it.delta;
  }
  // The identities of the algorithm's update (average tracking, d = H y, recorded vs recomputed)
  // flip at rounding-level corruptions; the statements on the toolkit's own models do not read
  // the runs at all.
  EXPECT_GE(sensitive, 5);
  EXPECT_GE(insensitive, 20);
  const auto* avg = find_statement("average tracking");
  ASSERT_NE(avg, nullptr);
  EXPECT_LT(iterate_sensitivity(*avg, quick_suite(), 12).delta, 1e-10);
}

}  // namespace
}  // namespace mdnpg::proofs_checks

// The memory limit (tabular/memory.hpp): sizes parse as documented and anything else is refused;
// a request above the limit is refused with its estimate before anything is allocated, one at
// the limit passes (negative control); the model builder and the exact calculus check their
// dominant arrays against it.
#include <gtest/gtest.h>

#include <limits>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/memory.hpp"
#include "mdnpg/tabular/policy.hpp"
#include "support/models.hpp"

namespace mdnpg {
namespace {

/// Restores the default limit when a test ends.
struct LimitGuard {
  ~LimitGuard() { set_memory_limit(0); }
};

TEST(MemoryLimitTest, SizesParse) {
  EXPECT_EQ(parse_memory_size("1000000", "t"), 1000000u);
  EXPECT_EQ(parse_memory_size("512K", "t"), 512u << 10);
  EXPECT_EQ(parse_memory_size("64M", "t"), 64u << 20);
  EXPECT_EQ(parse_memory_size("2g", "t"), std::uint64_t{2} << 30);
  EXPECT_EQ(parse_memory_size("1.5G", "t"), std::uint64_t{3} << 29);
  EXPECT_EQ(parse_memory_size("1T", "t"), std::uint64_t{1} << 40);
  for (const char* bad : {"", "0", "-5M", "12Q", "1MB", "nan", "inf", "1e30", "M", "0.5"})
    EXPECT_THROW(parse_memory_size(bad, "t"), InvalidInput) << bad;
}

TEST(MemoryLimitTest, RequestAboveTheLimitIsRefusedWithItsEstimate) {
  LimitGuard g;
  EXPECT_GT(memory_limit(), 0u);  // the default: half the machine's memory
  set_memory_limit(1000);
  EXPECT_NO_THROW(require_memory("x", 1000, "f"));  // at the limit: allowed
  try {
    require_memory("thing", 1001, "the formula");
    ADD_FAILURE() << "not refused";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("thing"), std::string::npos) << m;
    EXPECT_NE(m.find("1001 bytes (the formula)"), std::string::npos) << m;
    EXPECT_NE(m.find("limit of 1000 bytes"), std::string::npos) << m;
  }
  EXPECT_THROW(require_memory("x", std::numeric_limits<double>::quiet_NaN(), "f"), InvalidInput);
  EXPECT_THROW(require_memory("x", std::numeric_limits<double>::infinity(), "f"), InvalidInput);
}

TEST(MemoryLimitTest, ModelsAndTheExactCalculusAskFirst) {
  LimitGuard g;
  const auto mdp = test::random_tiny_mdp(3, {.S = 3, .A = 2, .H = 50});
  const tabular::SoftmaxPolicy<double> pi(tabular::SoftmaxParametrization::tabular(3, 2), std::vector<double>(6, 0.0));
  // The builder's rows: 56 S A + 8 S = 360 bytes; the analysis: (H + 1) S + 3 S A + S A^2 doubles.
  set_memory_limit(360);
  EXPECT_NO_THROW(test::random_tiny_mdp(3, {.S = 3, .A = 2, .H = 50}));
  set_memory_limit(359);
  EXPECT_THROW(test::random_tiny_mdp(3, {.S = 3, .A = 2, .H = 50}), InvalidInput);
  const double analysis = (51.0 * 3 + 3 * 6 + 3 * 4) * 8;
  set_memory_limit(static_cast<std::uint64_t>(analysis));
  EXPECT_NO_THROW(tabular::analyze(mdp, pi, {true, true, false}));
  set_memory_limit(static_cast<std::uint64_t>(analysis) - 1);
  EXPECT_THROW(tabular::analyze(mdp, pi, {true, true, false}), InvalidInput);
  set_memory_limit(0);
  const auto F = tabular::fisher_information_horizon_averaged(mdp, pi);
  set_memory_limit(8 * 36);  // the dense Fisher: d^2 = 36 doubles
  EXPECT_NO_THROW(F.to_dense());
  set_memory_limit(8 * 36 - 1);
  EXPECT_THROW(F.to_dense(), InvalidInput);
}

}  // namespace
}  // namespace mdnpg

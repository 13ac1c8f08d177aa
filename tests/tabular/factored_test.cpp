// The factored calculus of collaborative models (factored.hpp) against the joint-space calculus
// (analyze on the joint CollaborativeModel, enumerating prod_j S_j states) up to 3 agents, the
// factored cooperative navigation against the joint builder, and the input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/factored.hpp"
#include "mdnpg/tabular/random.hpp"
#include "support/common.hpp"

namespace mdnpg::tabular {
namespace {
using test::kU;

std::vector<double> factored_theta(int d, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> t(static_cast<std::size_t>(d));
  for (auto& x : t) x = 2.0 * rng.uniform01() - 1.0;
  return t;
}

CoopNavOptions nav_options(int rows, int cols, int n) {
  CoopNavOptions o;
  o.rows = rows;
  o.cols = cols;
  o.num_agents = n;
  o.horizon = 6;
  o.slip = 0.2;
  o.collision = Collision::PerPair;
  o.seed = 3;
  return o;
}

/// Rounding bound of a value computed by the finite-horizon DP of `analyze` on a model with rows of
/// at most `row_terms` products (A * entries per row), |r| <= 1: each of the H backward steps adds
/// at most row_terms * u relative error to numbers of size <= H, so |error| <= 2 H^2 row_terms u
/// (the factor 2 for the two routes compared).
double factored_dp_tolerance(int H, double row_terms) { return 2.0 * H * H * row_terms * kU; }

struct FactoredGap {
  double value = 0, gradient = 0, fisher = 0, cross_blocks = 0;
};

/// max |factored - joint| of V_i, grad V_i (every agent), of the Fisher matrix (local
/// parameters: R^T F_joint R against blockdiag_j F_j, which also compares the occupancies it is
/// weighted by), the largest entry of the joint route's
/// cross-agent blocks, and of the team value.
FactoredGap factored_gap(const FactoredModel& f, const std::vector<double>& theta) {
  const auto joint = joint_model(f);
  const auto jp = joint_parameters(f, theta);
  const SoftmaxPolicy<double> pol(f.parametrization(), theta), jpol(joint.parametrization(), jp);
  FactoredGap c;
  const auto team = team_objective(f, pol);
  for (int i = 0; i < f.num_agents(); ++i) {
    const auto a = analyze_agent(f, i, pol, {true, true, false});
    const auto b = analyze(joint.agent(i), jpol, {true, i == 0, false});
    c.value = std::max(
        {c.value, std::abs(a.value - b.value), std::abs(team.agent_values[static_cast<std::size_t>(i)] - b.value)});
    const auto g = fold_joint_gradient(f, b.gradient);
    for (std::size_t k = 0; k < g.size(); ++k) c.gradient = std::max(c.gradient, std::abs(a.gradient[k] - g[k]));
    if (i != 0) continue;
    // R^T F_joint R on the local parameters: joint parameter (j, s, a) -> local (offset_j + s_j) A + a.
    const int n = f.num_agents(), A = f.num_actions(), d = f.parametrization()->num_params();
    long long S = 1;
    for (int j = 0; j < n; ++j) S *= f.local(j).num_states();
    const auto local_index = [&](int q) {
      const int j = static_cast<int>(q / (S * A));
      long long s = (q % (S * A)) / A;
      for (int k = n - 1; k > j; --k) s /= f.local(k).num_states();
      const int sj = static_cast<int>(s % f.local(j).num_states());
      return (f.state_offset(j) + sj) * A + q % A;
    };
    std::vector<double> Fj(static_cast<std::size_t>(d) * d, 0.0);
    for (const auto& blk : b.fisher.blocks) {
      const std::size_t m = blk.index.size();
      for (std::size_t x = 0; x < m; ++x)
        for (std::size_t y = 0; y < m; ++y)
          Fj[static_cast<std::size_t>(local_index(blk.index[x])) * d + local_index(blk.index[y])] +=
              blk.matrix[x * m + y];
    }
    const auto Ff = a.fisher.to_dense();
    const auto agent_of = [&](int p) {
      int j = 0;
      while (j + 1 < n && p >= f.state_offset(j + 1) * A) ++j;
      return j;
    };
    for (int x = 0; x < d; ++x)
      for (int y = 0; y < d; ++y) {
        const std::size_t k = static_cast<std::size_t>(x) * d + y;
        c.fisher = std::max(c.fisher, std::abs(Ff[k] - Fj[k]));
        if (agent_of(x) != agent_of(y)) c.cross_blocks = std::max(c.cross_blocks, std::abs(Fj[k]));
      }
  }
  c.value = std::max(c.value, std::abs(team.value - analyze(joint.team(), jpol, {false, false, false}).value));
  return c;
}

TEST(FactoredTest, FactoredCalculusEqualsTheJointSpaceUpToThreeAgents) {
  for (int n = 1; n <= 3; ++n) {
    const auto f = cooperative_navigation_factored(nav_options(3, 3, n));
    const auto theta = factored_theta(f.parametrization()->num_params(), 11 + static_cast<std::uint64_t>(n));
    const auto c = factored_gap(f, theta);
    // Joint rows: 5^n actions x 2^n slip outcomes; H = 6 (options).
    const double tol = factored_dp_tolerance(6, std::pow(5.0, n) * std::pow(2.0, n));
    EXPECT_LE(c.value, tol) << "n = " << n;
    EXPECT_LE(c.gradient, tol) << "n = " << n;
    EXPECT_LE(c.fisher, tol) << "n = " << n;
    // The paper's block-diagonal Fisher matrix of collaborative RL: the joint route's cross-agent
    // blocks vanish (they are sums of E[psi_j] E[psi_k]^T terms, each 0 up to rounding).
    EXPECT_LE(c.cross_blocks, tol) << "n = " << n;
  }
}

TEST(FactoredTest, ACorruptedPairTermOrFactoringIsCaught) {
  // Negative controls of the comparison above: a pair term dropped from the factored route, and
  // a model whose rewards are not pairwise (AnyOther with 3 agents) against the factored one.
  const auto o = nav_options(3, 3, 3);
  const auto f = cooperative_navigation_factored(o);
  std::vector<TabularMdp> local;
  for (int j = 0; j < f.num_agents(); ++j) local.push_back(f.local(j));
  auto pairs = f.pairs();
  pairs.pop_back();
  const FactoredModel dropped(local, pairs, "dropped");
  const auto theta = factored_theta(f.parametrization()->num_params(), 5);
  const SoftmaxPolicy<double> pol(f.parametrization(), theta);
  const auto joint = joint_model(f);
  const SoftmaxPolicy<double> jpol(joint.parametrization(), joint_parameters(f, theta));
  const double tol = factored_dp_tolerance(6, 125.0 * 8.0);
  const double v_joint = analyze(joint.agent(2), jpol, {false, false, false}).value;
  EXPECT_GT(std::abs(analyze_agent(dropped, 2, pol, {false, false, false}).value - v_joint), 1e3 * tol);
  auto any = o;
  any.collision = Collision::AnyOther;
  const auto joint_any = cooperative_navigation(any);
  EXPECT_GT(std::abs(analyze(joint_any.agent(0), jpol, {false, false, false}).value -
                     analyze_agent(f, 0, pol, {false, false, false}).value),
            1e3 * tol);
}

TEST(FactoredTest, TheJointBuilderWithPerPairCollisionsIsTheFactoredModel) {
  // The joint cooperative navigation (slip patterns enumerated per joint action) against the
  // joint space of the factored model (products of the agents' rows): rewards and dynamics agree.
  const auto o = nav_options(2, 3, 3);
  const auto f = cooperative_navigation_factored(o);
  const auto built = cooperative_navigation(o);
  const auto theta = factored_theta(f.parametrization()->num_params(), 7);
  const SoftmaxPolicy<double> jpol(built.parametrization(), joint_parameters(f, theta));
  const SoftmaxPolicy<double> pol(f.parametrization(), theta);
  const double tol = factored_dp_tolerance(6, 125.0 * 8.0);
  for (int i = 0; i < 3; ++i) {
    const auto a = analyze(built.agent(i), jpol, {true, false, false});
    const auto b = analyze_agent(f, i, pol, {true, false, false});
    EXPECT_NEAR(a.value, b.value, tol) << "agent " << i;
    const auto g = fold_joint_gradient(f, a.gradient);
    for (std::size_t k = 0; k < g.size(); ++k) ASSERT_NEAR(g[k], b.gradient[k], tol) << "agent " << i << " k " << k;
  }
  // For n = 2 the two collision rules are one.
  auto two = nav_options(2, 3, 2);
  const auto f2 = cooperative_navigation_factored(two);
  two.collision = Collision::AnyOther;
  const auto b2 = cooperative_navigation(two);
  const auto t2 = factored_theta(f2.parametrization()->num_params(), 9);
  EXPECT_NEAR(
      analyze(b2.agent(1), SoftmaxPolicy<double>(b2.parametrization(), joint_parameters(f2, t2)), {false, false, false})
          .value,
      analyze_agent(f2, 1, SoftmaxPolicy<double>(f2.parametrization(), t2), {false, false, false}).value,
      factored_dp_tolerance(6, 25.0 * 4.0));
}

TEST(FactoredTest, SixteenAgentsNeedNoJointSpace) {
  // 5x5 grid, 16 agents: the joint space (25^16 states) is refused, the factored calculus runs.
  auto o = nav_options(5, 5, 16);
  o.horizon = 10;
  const auto f = cooperative_navigation_factored(o);
  EXPECT_EQ(f.pairs().size(), 120u);
  EXPECT_THROW(joint_model(f), InvalidInput);
  const SoftmaxPolicy<double> pol(f.parametrization(), factored_theta(f.parametrization()->num_params(), 1));
  const auto team = team_objective(f, pol);
  // r_i in [-1, 0] per step (PerPair penalties sum to at most 0.5): V in [-H, 0].
  EXPECT_LE(team.value, 0.0);
  EXPECT_GE(team.value, -10.0);
  ASSERT_EQ(team.gradient.size(), static_cast<std::size_t>(16 * 25 * 5));
  for (double g : team.gradient) ASSERT_TRUE(std::isfinite(g));
}

TEST(FactoredTest, MalformedModelsAreRefusedWithTheirField) {
  const auto f = cooperative_navigation_factored(nav_options(2, 2, 2));
  std::vector<TabularMdp> local{f.local(0), f.local(1)};
  const auto expect_error = [&](std::vector<PairTerm> pairs, const std::string& needle) {
    try {
      FactoredModel m(local, std::move(pairs), "bad");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto p = f.pairs();
  p[0].j = 2;
  expect_error(p, "0 <= i < j < n");
  p = f.pairs();
  p[0].i = p[0].j;  // an agent paired with itself (mutation ef45b635: i <= j)
  expect_error(p, "0 <= i < j < n");
  p = f.pairs();
  p[0].i = -1;
  expect_error(p, "0 <= i < j < n");
  p = f.pairs();
  p[0].reward_i.pop_back();
  expect_error(p, "S_i * S_j");
  p = f.pairs();
  p[0].reward_j[3] = std::nan("");
  expect_error(p, "reward_j[3]");
  p = f.pairs();
  p.push_back(p[0]);
  expect_error(p, "at most one term per pair");
  auto o = nav_options(3, 3, 3);
  o.collision = Collision::AnyOther;
  EXPECT_THROW(cooperative_navigation_factored(o), InvalidInput);
  EXPECT_THROW(FactoredModel({}, {}, "empty"), InvalidInput);
  EXPECT_THROW(FactoredModel({f.local(0), f.local(1).with_horizon(3)}, {}, "h"), InvalidInput);
}

}  // namespace
}  // namespace mdnpg::tabular

// The rate study (verify/include/mdnpg/verify/rate.hpp): the Corollary's schedule against hand
// values, the slope fit on synthetic power laws of known exponent (coverage of the CI and a
// negative control), and the sweep's resume and thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/verify/rate.hpp"
#include "support/common.hpp"

namespace mdnpg::verify {
namespace {
namespace fs = std::filesystem;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// --- schedule ---------------------------------------------------------------------------------

// eta and beta are a product and a quotient of two cube roots (each within 1 ulp in glibc) and a
// constant: at most 4 roundings of relative size eps/2 each, so 4 eps relative is a safe bound.
TEST(CorollarySchedule, HandValues) {
  const ScheduleConstants one{1.0, 1.0, 1.0};
  // n = 8, T = 64: eta = 8^(2/3) / 64^(1/3) = 4/4, beta = 8^(1/3)/64^(2/3) = 2/16, B = ceil(4/4) = 1.
  EXPECT_NEAR(corollary_step_size(one, 8, 64), 1.0, 4 * kEps);
  EXPECT_NEAR(corollary_momentum(one, 8, 64), 0.125, 4 * kEps * 0.125);
  EXPECT_EQ(corollary_batch_size(one, 8, 64), 1);
  // n = 1, T = 1000: eta = 1/10, beta = 1/100, B = 10.
  EXPECT_NEAR(corollary_step_size(one, 1, 1000), 0.1, 4 * kEps * 0.1);
  EXPECT_NEAR(corollary_momentum(one, 1, 1000), 0.01, 4 * kEps * 0.01);
  EXPECT_EQ(corollary_batch_size(one, 1, 1000), 10);
  // T^(1/3) / n^(2/3) an exact integer must not be pushed to the next one by rounding: T = 8, n = 1 -> 2.
  EXPECT_EQ(corollary_batch_size(one, 1, 8), 2);
  // n = 2, T = 10: 10^(1/3)/2^(2/3) = 1.357... -> 2.
  EXPECT_EQ(corollary_batch_size(one, 2, 10), 2);
  // B >= 1 even when T^(1/3) < n^(2/3): n = 64, T = 8 -> 2/16 -> 1.
  EXPECT_EQ(corollary_batch_size(one, 64, 8), 1);
  // beta is clipped to 1: n = 8, T = 1 -> min(1, 2) = 1.
  EXPECT_EQ(corollary_momentum(one, 8, 1), 1.0);
  // Constants scale linearly: c_eta = 0.05, n = 4, T = 125: 0.05 * 4^(2/3) / 5.
  const ScheduleConstants c{0.05, 0.5, 3.0};
  EXPECT_NEAR(corollary_step_size(c, 4, 125), 0.05 * std::pow(4.0, 2.0 / 3.0) / 5.0, 4 * kEps * 0.03);
  EXPECT_NEAR(corollary_momentum(c, 4, 125), 0.5 * std::cbrt(4.0) / 25.0, 4 * kEps * 0.04);
  EXPECT_EQ(corollary_batch_size(c, 4, 125), 6);  // 3 * 5 / 4^(2/3) = 5.95 -> 6
  const auto s = corollary_schedule(one, 8, 64);
  EXPECT_EQ(s.batch_size, 1);
  EXPECT_THROW(corollary_schedule(one, 0, 10), InvalidInput);
  EXPECT_THROW(corollary_schedule(one, 1, 0), InvalidInput);
}

// --- fits -------------------------------------------------------------------------------------

TEST(SlopeFit, ExactPowerLaw) {
  // y = 3 x^(-1/2): the logs carry relative errors of a few eps, the design's log x spread is
  // > 1, so the slope is exact to ~1e-15; 1e-12 leaves room without hiding a wrong formula.
  std::vector<double> x{10, 100, 1000, 1e4}, y;
  for (double v : x) y.push_back(3 * std::pow(v, -0.5));
  const auto f = fit_loglog(x, y);
  EXPECT_NEAR(f.slope, -0.5, 1e-12);
  EXPECT_NEAR(f.intercept, std::log(3.0), 1e-12);
  EXPECT_THROW(fit_loglog({1, 1}, {1, 2}), std::invalid_argument);   // one distinct x
  EXPECT_THROW(fit_loglog({1, 2}, {1, -2}), std::invalid_argument);  // y <= 0
}

/// Synthetic study: S seeds of log y = log 2 + b log x + sigma z (z standard normal, the
/// project's Rng), on the design x = 10, 100, 1000, 10^4.
SlopeEstimate synthetic(double b, double sigma, int S, Rng& rng) {
  std::vector<std::pair<std::vector<double>, std::vector<double>>> per_seed;
  for (int s = 0; s < S; ++s) {
    std::vector<double> x{10, 100, 1000, 1e4}, y;
    for (double v : x) y.push_back(2 * std::pow(v, b) * std::exp(sigma * rng.normal()));
    per_seed.emplace_back(x, y);
  }
  return estimate_slope(per_seed);
}

TEST(SlopeFit, ConfidenceIntervalCoversTheTrueSlope) {
  // Gaussian noise in log y makes each per-seed OLS slope exactly normal, so the Student-t
  // interval has coverage exactly 95%: over R = 400 independent studies the number of covering
  // intervals is Binomial(400, 0.95), sd = sqrt(400 * 0.95 * 0.05) = 4.36; we accept +-3.5 sd
  // (a wrong quantile, e.g. the normal's 1.96 for 4 df, gives ~88% and fails).
  Rng rng(derive_seed(2024, 1));
  const int R = 400;
  int covered = 0, consistent = 0;
  for (int r = 0; r < R; ++r) {
    const auto e = synthetic(kClaimedExponent, 0.3, 5, rng);
    if (e.ci_low <= kClaimedExponent && kClaimedExponent <= e.ci_high) ++covered;
    if (slope_verdict(e) == "consistent") ++consistent;
  }
  const double sd = std::sqrt(R * 0.95 * 0.05);
  EXPECT_GE(covered, R * 0.95 - 3.5 * sd);
  EXPECT_LE(covered, R * 0.95 + 3.5 * sd);
  // The verdict is one-sided (ci_low <= -2/3): at the claimed slope it holds with probability 97.5%.
  EXPECT_GE(consistent, R * 0.975 - 3.5 * std::sqrt(R * 0.975 * 0.025));
}

TEST(SlopeFit, NegativeControlDetectsASlowerRate) {
  // True slope -1/3 (half the claimed rate). The per-seed slope sd is sigma / sqrt(Sxx) = 0.3 /
  // 5.14 = 0.058, the CI half-width about t_4 * 0.058 / sqrt(5) = 0.072, far below the gap 1/3:
  // each study is "slower than claimed" unless its sample sd is ~4x too large (probability
  // < 1e-3); we require 99% of 400 studies.
  Rng rng(derive_seed(2024, 2));
  const int R = 400;
  int slower = 0;
  for (int r = 0; r < R; ++r)
    if (slope_verdict(synthetic(-1.0 / 3.0, 0.3, 5, rng)) == "slower than claimed") ++slower;
  EXPECT_GE(slower, 0.99 * R);
  // A faster rate is consistent with the bound.
  Rng rng2(derive_seed(2024, 3));
  const auto fast = synthetic(-1.0, 0.3, 5, rng2);
  EXPECT_EQ(slope_verdict(fast), "consistent");
  EXPECT_LT(fast.ci_high, kClaimedExponent);
  // One seed: no interval.
  EXPECT_EQ(slope_verdict(synthetic(-1.0, 0.3, 1, rng2)), "undetermined");
}

// Every branch of slope_verdict on hand-made intervals (no fit involved), with the boundaries
// (ci_low exactly -2/3, ci_high exactly 0) on the side the documented rule puts them.
TEST(SlopeVerdict, EveryBranch) {
  const auto est = [](double lo, double hi, int seeds = 4) {
    SlopeEstimate e;
    e.slope = (lo + hi) / 2;
    e.ci_low = lo;
    e.ci_high = hi;
    e.seeds = seeds;
    return e;
  };
  EXPECT_EQ(slope_verdict(est(-1.0, -0.5)), "consistent");
  EXPECT_EQ(slope_verdict(est(kClaimedExponent, -1e-3)), "consistent");  // ci_low = claimed is within
  EXPECT_EQ(slope_verdict(est(-1.0, 0.2)), "inconclusive");              // contains -2/3 and 0
  EXPECT_EQ(slope_verdict(est(-1.0, 0.0)), "inconclusive");              // ci_high = 0: no decay within
  EXPECT_EQ(slope_verdict(est(-0.6, -0.1)), "slower than claimed");
  EXPECT_EQ(slope_verdict(est(-0.5, 0.3)), "slower than claimed");  // above -2/3 even though it reaches 0
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(slope_verdict(est(nan, nan, 1)), "undetermined");
  // Negative control: a wide interval that the old two-way rule called "consistent" is not.
  EXPECT_NE(slope_verdict(est(-3.0, 2.0)), "consistent");
}

// Noise so large that one study's CI spans both -2/3 and 0 is reported inconclusive, not
// consistent: true slope -2/3, sigma = 3 in log y, S = 3 seeds: per-seed slope sd = 3/5.14 = 0.58,
// CI half-width ~ t_2 (4.30) * 0.58 / sqrt(3) = 1.45 > 2/3, so both ends are reached in most studies.
TEST(SlopeVerdict, HugeNoiseIsInconclusive) {
  Rng rng(derive_seed(2024, 4));
  int inconclusive = 0;
  const int R = 200;
  for (int r = 0; r < R; ++r)
    if (slope_verdict(synthetic(kClaimedExponent, 3.0, 3, rng)) == "inconclusive") ++inconclusive;
  // The CI covers both points when ci_high >= 0 and ci_low <= -2/3: with the half-width ~1.45 and
  // the centre within ~0.58 of -2/3, well over half of the studies; require half.
  EXPECT_GE(inconclusive, R / 2);
}

// --- the sweep --------------------------------------------------------------------------------

RateStudyOptions tiny() {
  RateStudyOptions o;
  o.algorithms = {RateAlgorithm::Mdnpg, RateAlgorithm::DecentralizedPg};
  o.agents = {1, 3};
  o.iterations = {4, 16};
  o.topologies = {"ring"};
  o.seeds = 2;
  o.root_seed = 11;
  return o;
}

fs::path fresh_rate_dir(const std::string& name) {
  const auto p = fs::temp_directory_path() / ("mdnpg-rate-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

using test::slurp;

TEST(RateStudy, CellsAndFits) {
  const auto o = tiny();
  const auto cells = enumerate_cells(o);
  ASSERT_EQ(cells.size(), 16u);            // 2 algorithms x 2 (n) x 2 (T) x 2 seeds
  EXPECT_EQ(cells[0].topology, "single");  // n = 1: W = [1], shared by all topologies
  const auto dir = fresh_rate_dir("fits");
  const auto res = run_rate_study(o, dir.string());
  ASSERT_EQ(res.cells.size(), cells.size());
  for (const auto& c : res.cells) {
    EXPECT_GT(c.measured, 0);
    EXPECT_TRUE(std::isfinite(c.measured));
    EXPECT_EQ(c.schedule.batch_size, corollary_batch_size(o.constants, c.cell.agents, c.cell.iterations));
    if (c.cell.agents == 1) {
      EXPECT_EQ(c.rho, 0.0);
    }
    // ring on 3 agents with uniform weights is the complete W = 11^T/3: rho = 0 up to rounding.
    EXPECT_LT(c.rho, 1e-12);
    EXPECT_TRUE(fs::exists(dir / "cells" / (c.cell.id() + ".json")));
  }
  // The Fisher snapshots (first algorithm, smallest n, largest T, seed 0) are the tabular-softmax
  // F = blockdiag_s c_s (diag pi_s - pi_s pi_s^T): symmetric, zero off the state blocks, rows
  // summing to 0 (pi_s sums to 1). Entries are O(1); sums of A = 3 of them carry a few eps of
  // rounding: 1e-14 absolute.
  EXPECT_EQ(res.fisher.cell.id(), "mdnpg_single_n1_T16_s0");
  const int d = o.num_states * o.num_actions;
  for (const auto* M : {&res.fisher.matrix, &res.fisher.matrix_final}) {
    ASSERT_EQ(M->size(), static_cast<std::size_t>(d));
    double trace = 0, max_abs = 0;
    for (int a = 0; a < d; ++a) {
      double row = 0;
      for (int b = 0; b < d; ++b) {
        const double v = (*M)[a][b];
        row += v;
        max_abs = std::max(max_abs, std::abs(v));
        EXPECT_EQ(v, (*M)[b][a]);
        if (a / o.num_actions != b / o.num_actions) {
          EXPECT_EQ(v, 0.0) << a << "," << b;
        }
      }
      EXPECT_NEAR(row, 0.0, 1e-14);
      trace += (*M)[a][a];
    }
    EXPECT_GT(trace, 0.0);
    EXPECT_EQ(max_abs, M == &res.fisher.matrix ? res.fisher.max_abs : res.fisher.max_abs_final);
  }
  // At theta^0 = 0 the policy is uniform: the diagonal of block s is c_s (1/A)(1 - 1/A), the
  // off-diagonal -c_s/A^2 (c_s the averaged visitation of s), so F(theta^0) differs from the
  // final matrix of a learning run (negative control: the two snapshots are not the same).
  for (int s0 = 0; s0 < o.num_states; ++s0) {
    const double diag = res.fisher.matrix[s0 * 3][s0 * 3], off = res.fisher.matrix[s0 * 3][s0 * 3 + 1];
    EXPECT_NEAR(off, -diag / 2, 1e-15) << s0;  // -c/9 = -(c * 2/9)/2 for A = 3
    EXPECT_NEAR(res.fisher.matrix[s0 * 3 + 1][s0 * 3 + 1], diag, 1e-15);
  }
  EXPECT_NE(res.fisher.matrix, res.fisher.matrix_final);
  // Per algorithm: one nT fit, a T fit per n, an n fit per T.
  EXPECT_EQ(res.fits.size(), 2u * (1 + 2 + 2));
  for (const auto& f : res.fits) {
    EXPECT_EQ(f.estimate.seeds, 2);
    if (f.algorithm == RateAlgorithm::Mdnpg) {
      EXPECT_TRUE(f.verdict == "consistent" || f.verdict == "inconclusive" || f.verdict == "slower than claimed")
          << f.describe();
    } else {
      EXPECT_EQ(f.verdict, kNoVerdict) << f.describe();  // the claim is MDNPG's
    }
    EXPECT_LE(f.estimate.ci_low, f.estimate.slope);
  }
  fs::remove_all(dir);
}

TEST(RateStudy, ResumeAfterInterruptionGivesIdenticalBytes) {
  const auto o = tiny();
  const auto dir = fresh_rate_dir("resume");
  const auto full = run_rate_study(o, dir.string());
  const std::string expected = to_json(o, full).dump(1) + to_csv(full);
  EXPECT_EQ(full.cells_from_disk, 0);
  // Simulate an interruption: some cells missing, a stale temporary file, one cell file cut short.
  const auto cells = enumerate_cells(o);
  fs::remove(dir / "cells" / (cells[1].id() + ".json"));
  fs::remove(dir / "cells" / (cells[6].id() + ".json"));
  fs::remove(dir / "cells" / (cells[13].id() + ".json"));
  { std::ofstream(dir / "cells" / (cells[1].id() + ".json.tmp.999.0")) << "{\"study\":"; }
  const auto cut = dir / "cells" / (cells[9].id() + ".json");
  const std::string text = slurp(cut);
  { std::ofstream(cut, std::ios::trunc) << text.substr(0, text.size() / 2); }
  auto o2 = o;
  o2.threads = 2;
  const auto resumed = run_rate_study(o2, dir.string());
  EXPECT_EQ(resumed.cells_from_disk, 16 - 4);
  EXPECT_EQ(resumed.cells_recomputed_invalid, 1);
  EXPECT_EQ(to_json(o, resumed).dump(1) + to_csv(resumed), expected);
  EXPECT_EQ(slurp(cut), text);  // the cut cell was rewritten with the same bytes
  // A study with other constants in the same folder recomputes every cell (the fingerprint differs).
  auto other = o;
  other.constants.c_eta *= 2;
  const auto re = run_rate_study(other, dir.string());
  EXPECT_EQ(re.cells_from_disk, 0);
  EXPECT_EQ(re.cells_recomputed_invalid, 16);
  fs::remove_all(dir);
}

TEST(RateStudy, ACellOfAnotherCodeVersionIsRecomputed) {
  const auto o = tiny();
  const auto dir = fresh_rate_dir("version");
  const auto full = run_rate_study(o, dir.string());
  const std::string expected = to_json(o, full).dump(1) + to_csv(full);
  const auto cells = enumerate_cells(o);
  // Rewrite two cell files as if written by other code: another format version, another mdnpg
  // version; their results are otherwise untouched (a stale cell would be read back silently).
  const auto edit = [&](const RateCell& c, const char* key, const nlohmann::json& value) {
    const auto p = dir / "cells" / (c.id() + ".json");
    auto j = nlohmann::json::parse(slurp(p));
    ASSERT_EQ(j.at("code"), cell_code_version());
    j["code"][key] = value;
    j["result"]["measured"] = 12345.0;  // what a stale cell would contribute if it were read back
    std::ofstream(p, std::ios::trunc) << j.dump(1);
  };
  edit(cells[2], "cell_format", kCellFormatVersion - 1);
  edit(cells[7], "mdnpg", "0.0.0-other");
  const auto resumed = run_rate_study(o, dir.string());
  EXPECT_EQ(resumed.cells_recomputed_invalid, 2);
  EXPECT_EQ(resumed.cells_from_disk, 16 - 2);
  EXPECT_EQ(to_json(o, resumed).dump(1) + to_csv(resumed), expected);
  // Negative control: the same edit of the result with the current version is read back as is.
  {
    const auto p = dir / "cells" / (cells[2].id() + ".json");
    auto j = nlohmann::json::parse(slurp(p));
    j["result"]["measured"] = 12345.0;
    std::ofstream(p, std::ios::trunc) << j.dump(1);
  }
  const auto again = run_rate_study(o, dir.string());
  EXPECT_EQ(again.cells_recomputed_invalid, 0);
  EXPECT_EQ(again.cells[2].measured, 12345.0);
  fs::remove_all(dir);
}

TEST(RateStudy, ThreadCountDoesNotChangeResults) {
  auto o = tiny();
  const auto a = fresh_rate_dir("threads1"), b = fresh_rate_dir("threads3");
  o.threads = 1;
  const auto r1 = run_rate_study(o, a.string());
  o.threads = 3;
  const auto r3 = run_rate_study(o, b.string());
  o.threads = 1;  // the options record is the same apart from the thread count
  EXPECT_EQ(to_json(o, r1).dump(), to_json(o, r3).dump());
  for (const auto& c : enumerate_cells(o))
    EXPECT_EQ(slurp(a / "cells" / (c.id() + ".json")), slurp(b / "cells" / (c.id() + ".json")));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(RateStudy, SameModelMakesTheObjectiveIndependentOfN) {
  // With eta ~ 1e-12 the iterates stay at theta^0 up to ~1e-12 (gradients are O(1)), so the
  // measured quantity is ||grad V(theta^0)||^2 up to a relative 1e-9. With every agent on agent
  // 0's Garnet, V = V_0 for every n; with distinct Garnets V (and so the value) changes with n.
  auto o = tiny();
  o.algorithms = {RateAlgorithm::Mdnpg};
  o.constants.c_eta = 1e-12;
  o.iterations = {1};
  o.seeds = 1;
  const auto at = [&](int n) {
    return run_cell(o, {RateAlgorithm::Mdnpg, n == 1 ? "single" : "ring", n, 1, 0}).measured;
  };
  const double distinct1 = at(1), distinct3 = at(3);
  EXPECT_GT(std::abs(distinct3 - distinct1), 1e-3 * distinct1);
  o.same_model = true;
  EXPECT_NEAR(at(3), at(1), 1e-9 * at(1));
  EXPECT_EQ(at(1), distinct1);  // n = 1: agent 0's Garnet in both designs, the same computation
  auto shared = tiny();
  shared.same_model = true;
  EXPECT_NE(study_fingerprint(shared), study_fingerprint(tiny()));  // cells of the two designs never mix
}

TEST(RateStudy, InvalidOptionsNameTheOption) {
  const auto expect_field = [](RateStudyOptions o, const std::string& field) {
    try {
      validate(o);
      ADD_FAILURE() << "accepted invalid " << field;
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  auto o = tiny();
  o.agents = {0};
  expect_field(o, "--agents");
  o = tiny();
  o.agents = {3, 3};
  expect_field(o, "--agents");
  o = tiny();
  o.seeds = 0;
  expect_field(o, "--seeds");
  o = tiny();
  o.constants.c_eta = -1;
  expect_field(o, "--c-eta");
  o = tiny();
  o.constants.c_beta = std::numeric_limits<double>::infinity();
  expect_field(o, "--c-beta");
  o = tiny();
  o.topologies = {"hypercube"};  // needs n = 2^k: n = 3 is impossible
  expect_field(o, "--topologies");
  o = tiny();
  o.topologies = {"no-such-graph"};
  expect_field(o, "--topologies");
  EXPECT_THROW(parse_rate_algorithm("nosuch"), InvalidInput);
  EXPECT_EQ(parse_rate_algorithm("decentralized-pg"), RateAlgorithm::DecentralizedPg);
}

// --- the theorem schedule -------------------------------------------------------------------

/// The Theorem's constants by hand (the paper's formulas, not proofs_checks): tabular softmax
/// G = 2, M = 1/2, R = max |r| over the agents' Garnets, baseline 0, mu_F = eps, W_omega = 0.
struct HandConstants {
  double L, Phi2, kappa, mu, g;
};
HandConstants hand_constants(const RateStudyOptions& o, int n, double rho) {
  double R = 0;
  for (int i = 0; i < n; ++i) {
    const auto m = tabular::garnet({.num_states = o.num_states,
                                    .num_actions = o.num_actions,
                                    .branching = o.branching,
                                    .gamma = o.gamma,
                                    .horizon = o.horizon,
                                    .seed = derive_seed(o.root_seed, static_cast<std::uint64_t>(i))});
    R = std::max({R, std::abs(m.reward_range().min), std::abs(m.reward_range().max)});
  }
  const double G = 2, M = 0.5, H = o.horizon, omg = 1 - o.gamma;
  const double L = R * H * (M + H * G) / omg, Lg = H * M * R / omg, Cg = H * std::sqrt(G) * R / omg;
  const double Comega2 = H * (2 * H * G + M) * (0 + 1);
  return {L, Lg * Lg + Cg * Cg * Comega2, G / o.damping, o.damping, 1 - rho * rho};
}

TEST(TheoremSchedule, EqualsTheCorollarysChoiceOfHandComputedConstants) {
  auto o = tiny();
  o.algorithms = {RateAlgorithm::Mdnpg};
  o.schedule = RateScheduleKind::Theorem;
  // n = 4 on the ring with weights 1/3: W = (I + A)/3, eigenvalues (1 + 2 cos(pi k/2))/3, rho = 1/3.
  const int n = 4, T = 100;
  TheoremConditions cond;
  const auto s = theorem_schedule(o, {RateAlgorithm::Mdnpg, "ring", n, T, 0}, &cond);
  const auto h = hand_constants(o, n, 1.0 / 3.0);
  // eta: about 15 roundings on each side (products, quotients, sqrt, cbrt, pow(n, 2/3)) plus
  // rho from an SVD (relative error ~1e-15, entering eta_max through (1-rho^2)^3 with gain ~1):
  // 1e-13 relative is ~400 eps, generous for rounding yet far below any formula error (a factor).
  const double eta = h.mu * std::pow(n, 2.0 / 3) / (h.kappa * std::sqrt(h.L * h.L + h.Phi2) * std::cbrt(T));
  EXPECT_NEAR(s.step_size, eta, 1e-13 * eta);
  const double beta = std::cbrt(n) / std::pow(T, 2.0 / 3);  // 0.0736: not clipped
  EXPECT_NEAR(s.momentum, beta, 8 * kEps * beta);
  EXPECT_EQ(s.batch_size, 2);    // ceil(100^(1/3) / 4^(2/3)) = ceil(1.842) = 2
  EXPECT_LT(s.step_size, 1e-5);  // the Theorem's step: mu_F / (kappa_F sqrt(L^2 + Phi^2)) ~ 5.6e-6 before n, T
  ASSERT_TRUE(cond.computed);
  const double eta_max = h.mu * std::pow(h.g, 3) / (h.kappa * std::sqrt(1632000.0 * (h.L * h.L + h.Phi2)));
  EXPECT_NEAR(cond.eta_max, eta_max, 1e-13 * eta_max);
  const double beta_min =
      1632000.0 * (h.L * h.L + h.Phi2) * h.kappa * h.kappa * eta * eta / (n * h.mu * h.mu * std::pow(h.g, 6));
  EXPECT_NEAR(cond.beta_min, beta_min,
              1e-12 * beta_min);  // eta^2 doubles eta's relative error, (1-rho^2)^6 gives 6x rho's
  EXPECT_EQ(cond.beta_max, 0.25);
  const double T_min = std::pow(1632000.0, 1.5) * n * n / std::pow(h.g, 9);
  EXPECT_NEAR(cond.corollary_T_min, T_min, 1e-12 * T_min);
  // The conditions fail at this T: eta < eta_max iff T > T_min (~1e11 here), and the Corollary's
  // beta is 1632000/(1-rho^2)^6 times below beta_min(eta) whatever T.
  EXPECT_FALSE(cond.eta_below_max);
  EXPECT_FALSE(cond.beta_in_range);
  EXPECT_FALSE(cond.T_at_least_min);
  EXPECT_FALSE(cond.holds());
  EXPECT_NEAR(cond.beta_min / s.momentum, 1632000.0 / std::pow(h.g, 6), 1e-12 * 1632000.0 / std::pow(h.g, 6));
  // Clipping: beta = n^(1/3)/T^(2/3) > 1 for T < sqrt(n): n = 4, T = 1 gives 1.587 -> 1.
  TheoremConditions c1;
  EXPECT_EQ(theorem_schedule(o, {RateAlgorithm::Mdnpg, "ring", 4, 1, 0}, &c1).momentum, 1.0);
  EXPECT_GT(c1.corollary_beta, 1.0);
  // Only MDNPG has the Theorem.
  EXPECT_THROW(theorem_schedule(o, {RateAlgorithm::Mdpgt, "ring", 4, 1, 0}, nullptr), InvalidInput);
}

TEST(TheoremSchedule, NegativeControlTheStepConditionFlipsAtTheCorollarysThreshold) {
  // n = 1 (W = [1], rho = 0): T_min = 1632000^(3/2) = 2.085e9 < INT_MAX, and eta < eta_max iff
  // T > T_min (the two differ by (T_min/T)^(1/3)). Just below, the flags are false; just above,
  // the step and T flags are true, so they can report a holding condition. beta stays out of its
  // range (beta_min = 1632000 beta), so the Theorem's conditions as a whole still fail.
  auto o = tiny();
  o.algorithms = {RateAlgorithm::Mdnpg};
  const double T_min = std::pow(1632000.0, 1.5);
  TheoremConditions below, above;
  theorem_schedule(o, {RateAlgorithm::Mdnpg, "single", 1, static_cast<int>(T_min * 0.99), 0}, &below);
  theorem_schedule(o, {RateAlgorithm::Mdnpg, "single", 1, static_cast<int>(T_min * 1.02), 0}, &above);
  EXPECT_FALSE(below.eta_below_max);
  EXPECT_FALSE(below.T_at_least_min);
  EXPECT_TRUE(above.eta_below_max);
  EXPECT_TRUE(above.T_at_least_min);
  EXPECT_FALSE(above.beta_in_range);
  EXPECT_FALSE(above.holds());
}

TEST(TheoremSchedule, StudyRecordsTheConditionsAndResumes) {
  auto o = tiny();
  o.algorithms = {RateAlgorithm::Mdnpg};
  o.schedule = RateScheduleKind::Theorem;
  const auto dir = fresh_rate_dir("theorem");
  const auto res = run_rate_study(o, dir.string());
  ASSERT_EQ(res.cells.size(), 8u);
  for (const auto& c : res.cells) {
    EXPECT_TRUE(c.theorem.computed);
    EXPECT_FALSE(c.theorem.holds());
    TheoremConditions again;
    const auto s = theorem_schedule(o, c.cell, &again);
    EXPECT_EQ(c.schedule.step_size, s.step_size);
    EXPECT_EQ(c.theorem.eta_max, again.eta_max);
  }
  EXPECT_NE(theorem_summary(res.cells).find("hold in 0 of 8 cells"), std::string::npos) << theorem_summary(res.cells);
  const auto j = to_json(o, res);
  EXPECT_EQ(j.at("theorem").at("conditions_hold"), 0);
  EXPECT_EQ(j.at("theorem").at("cells"), 8);
  const std::string expected = j.dump(1) + to_csv(res);
  const auto again = run_rate_study(o, dir.string());  // every cell read back, theorem fields included
  EXPECT_EQ(again.cells_from_disk, 8);
  EXPECT_EQ(to_json(o, again).dump(1) + to_csv(again), expected);
  // The practical schedule's cells are another study (fingerprint), and its cells carry no theorem record.
  auto p = o;
  p.schedule = RateScheduleKind::Practical;
  EXPECT_NE(study_fingerprint(p), study_fingerprint(o));
  EXPECT_FALSE(run_cell(p, res.cells[0].cell).theorem.computed);
  EXPECT_EQ(theorem_summary({run_cell(p, res.cells[0].cell)}), "");
  // Other algorithms are rejected with this schedule, naming --algorithms.
  auto bad = o;
  bad.algorithms = {RateAlgorithm::Mdnpg, RateAlgorithm::Mdpgt};
  try {
    validate(bad);
    ADD_FAILURE() << "accepted mdpgt with the theorem schedule";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "--algorithms");
  }
  EXPECT_THROW(parse_rate_schedule("nosuch"), InvalidInput);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mdnpg::verify

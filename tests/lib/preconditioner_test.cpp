// The structured preconditioners against dense routes and against their defining equations:
// (F + eps I) x = y for the damped inverse, and the Penrose conditions for F^+.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "mdnpg/core/preconditioner.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/models.hpp"

namespace mdnpg::core {
namespace {
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Case {
  tabular::TabularMdp m;
  tabular::SoftmaxPolicy<double> p;
};
Case make(std::uint64_t seed, double theta_scale) {
  auto m = test::random_tiny_mdp(seed, {.S = 5, .A = 4, .H = 6});
  return {m, tabular::tabular_softmax(5, 4, test::random_theta(seed, 20, theta_scale))};
}

TEST(PreconditionerTest, ClosedFormDampedInverseSolvesTheDampedSystem) {
  for (double scale : {0.5, 3.0}) {
    const auto c = make(3, scale);
    const auto an = tabular::analyze(c.m, c.p);
    const auto y = test::random_theta(77, 20, 1.0);
    const PreconditionerOptions o{.kind = PreconditionerKind::FisherDamped, .damping = 1e-3};
    const auto x = apply_preconditioner_tabular(tabular::policy_table(c.p), an.average_occupancy, y, o);
    // Residual of (F + eps I) x = y: a backward-stable solve leaves ||r|| <~ A u cond ||y||, with
    // cond <= (||F|| + eps)/eps <= (1/2 + 1e-3)/1e-3 ~ 500: 4 * 500 * u * ||y|| ~ 1e-12.
    const auto Fx = an.fisher.apply(x);
    double r = 0, ny = 0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      r = std::max(r, std::abs(Fx[i] + o.damping * x[i] - y[i]));
      ny = std::max(ny, std::abs(y[i]));
    }
    EXPECT_LT(r, 4 * 501 * tol::kUnitRoundoff * ny * 20);
    // And equal to the dense LDLT route and the per-block route.
    EXPECT_LT(test::max_mollified_error(x, apply_preconditioner_dense(an.fisher, y, o)), 1e-9);
    EXPECT_LT(test::max_mollified_error(x, apply_preconditioner(an.fisher, y, o)), 1e-9);
  }
}

TEST(PreconditionerTest, ClosedFormPseudoInverseSatisfiesThePenroseConditions) {
  const auto c = make(4, 1.0);
  const auto an = tabular::analyze(c.m, c.p);
  const auto tab = tabular::policy_table(c.p);
  const PreconditionerOptions o{.kind = PreconditionerKind::FisherPseudoInverse};
  const int d = 20;
  // Columns of F^+ by applying the closed form to unit vectors.
  Mat Fp(d, d);
  for (int k = 0; k < d; ++k) {
    std::vector<double> e(d, 0.0);
    e[static_cast<std::size_t>(k)] = 1.0;
    const auto x = apply_preconditioner_tabular(tab, an.average_occupancy, e, o);
    for (int i = 0; i < d; ++i) Fp(i, k) = x[static_cast<std::size_t>(i)];
  }
  const auto Fd = an.fisher.to_dense();
  const Mat F = Eigen::Map<const Mat>(Fd.data(), d, d);
  // F F^+ F = F and F^+ F F^+ = F^+, both symmetric products; the errors scale with
  // cond(F restricted to its range) = lambda_max / lambda_min+ times u.
  const double cond = F.norm() * Fp.norm();  // Frobenius norms bound the 2-norm condition number
  const double tol = 100 * cond * tol::kUnitRoundoff;
  EXPECT_LT((F * Fp * F - F).norm() / F.norm(), tol);
  EXPECT_LT((Fp * F * Fp - Fp).norm() / Fp.norm(), tol);
  EXPECT_LT((F * Fp - (F * Fp).transpose()).norm(), tol);
  // Equal to the eigen-decomposition pseudo-inverse.
  std::vector<double> y = test::random_theta(5, 20);
  EXPECT_LT(test::max_mollified_error(apply_preconditioner_tabular(tab, an.average_occupancy, y, o),
                                      apply_preconditioner_dense(an.fisher, y, o)),
            tol);
  // Negative control: the damped inverse is not a pseudo-inverse (F H F != F by about eps ||H||).
  const PreconditionerOptions od{.kind = PreconditionerKind::FisherDamped, .damping = 0.05};
  Mat Hd(d, d);
  for (int k = 0; k < d; ++k) {
    std::vector<double> e(d, 0.0);
    e[static_cast<std::size_t>(k)] = 1.0;
    const auto x = apply_preconditioner_tabular(tab, an.average_occupancy, e, od);
    for (int i = 0; i < d; ++i) Hd(i, k) = x[static_cast<std::size_t>(i)];
  }
  EXPECT_GT((F * Hd * F - F).norm() / F.norm(), 1e-3);
}

TEST(PreconditionerTest, ProductPolicyPerAgentClosedFormEqualsTheJointFisherSolve) {
  // Collaborative RL: the per-agent closed form (which uses Lemma `lemma: FIM`) against the
  // per-state dense solve of the Fisher computed from the concatenated score (which does not).
  const auto par = tabular::SoftmaxParametrization::product(3, {2, 3});
  Rng rng(11);
  tabular::MdpBuilder b(3, 6, "joint");
  for (int s = 0; s < 3; ++s)
    for (int a = 0; a < 6; ++a) {
      const double p0 = rng.uniform(0.1, 0.5), p1 = rng.uniform(0.1, 0.4);
      b.add(s, a, 0, p0, rng.uniform(-1, 1))
          .add(s, a, 1, p1, rng.uniform(-1, 1))
          .add(s, a, 2, 1 - p0 - p1, rng.uniform(-1, 1));
    }
  const auto m = b.initial_distribution({0.2, 0.3, 0.5}).gamma(0.9).horizon(4).build();
  const tabular::SoftmaxPolicy<double> p(par, test::random_theta(12, 15, 1.5));
  const auto an = tabular::analyze(m, p);
  const auto y = test::random_theta(13, 15);
  for (auto kind : {PreconditionerKind::FisherDamped, PreconditionerKind::FisherPseudoInverse}) {
    const PreconditionerOptions o{.kind = kind, .damping = 0.05};
    const auto fast = apply_preconditioner_product(p, an.average_occupancy, y, o);
    const auto ref = kind == PreconditionerKind::FisherDamped ? apply_preconditioner(an.fisher, y, o)
                                                              : apply_preconditioner_dense(an.fisher, y, o);
    // Cross-agent Fisher entries are ~A u (rounding of a zero); their effect on the solve is
    // bounded by cond * A u ~ (0.5 / 0.05) * 6 u for the damped case, more for the pseudo-inverse
    // (its conditioning 1/(c min pi)): 1e-10 covers both here.
    EXPECT_LT(test::max_mollified_error(fast, ref), 1e-10);
  }
  // A tabular (non-product) policy is refused: the per-agent form needs the product structure.
  EXPECT_THROW(apply_preconditioner_product(tabular::tabular_softmax(3, 6, std::vector<double>(18, 0.0)),
                                            an.average_occupancy, std::vector<double>(18, 0.0), {}),
               InvalidInput);
}

TEST(PreconditionerTest, IdentityIsMdpgtAndOptionsAreValidated) {
  const auto c = make(5, 1.0);
  const auto an = tabular::analyze(c.m, c.p);
  const auto y = test::random_theta(6, 20);
  EXPECT_EQ(apply_preconditioner(an.fisher, y, {.kind = PreconditionerKind::Identity}), y);
  EXPECT_THROW(apply_preconditioner(an.fisher, y, {.kind = PreconditionerKind::FisherDamped, .damping = 0.0}),
               InvalidInput);
  EXPECT_THROW(apply_preconditioner(an.fisher, y, {.kind = PreconditionerKind::FisherDamped, .damping = NAN}),
               InvalidInput);
}

// The pseudo-inverse's relative cutoff is refused outside (0, 1), its ends included: a cutoff of 1
// would drop every eigenvalue but the largest (mutation 182b6e87 accepted it).
TEST(PreconditionerTest, PseudoInverseCutoffMustLieStrictlyInsideZeroOne) {
  PreconditionerOptions o;
  o.kind = PreconditionerKind::FisherPseudoInverse;
  for (double c : {0.0, 1.0, -1e-3, 1.5, std::nan("")}) {
    o.pinv_cutoff = c;
    EXPECT_THROW(validate(o), InvalidInput) << c;
  }
  for (double c : {1e-12, 0.5, 1 - 1e-12}) {
    o.pinv_cutoff = c;
    EXPECT_NO_THROW(validate(o)) << c;
  }
}

}  // namespace
}  // namespace mdnpg::core

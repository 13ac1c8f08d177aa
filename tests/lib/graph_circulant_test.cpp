// The circulant engine (analysis.hpp, CirculantSymbol; lib/src/graph/circulant.cpp) against the
// dense engine (Eigen's eigensolvers and SVD on the n x n matrix, sharing no code with the
// symbol) and the closed forms of the ring and the torus; its detection, with the one-ulp
// perturbation that must defeat it; and the auto engine's choice.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "mdnpg/core/graph.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/common.hpp"

namespace mdnpg::graph {
namespace {

using test::kU;

/// W = sum_t c_t S1^{d1_t} (x) S2^{d2_t} on levels m1 x m2 (S the cyclic shift), from triplets.
SparseMatrix circulant_from(Eigen::Index m1, Eigen::Index m2, const std::vector<CirculantSymbol::Term>& terms) {
  const Eigen::Index n = m1 * m2;
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < n; ++i)
    for (const auto& term : terms) {
      const Eigen::Index j = ((i / m2 + term.d1) % m1) * m2 + (i % m2 + term.d2) % m2;
      t.emplace_back(i, j, term.c);
    }
  SparseMatrix W(n, n);
  W.setFromTriplets(t.begin(), t.end());
  return W;
}

struct CirculantCase {
  std::string name;
  SparseMatrix W;
  bool symmetric;
};

std::vector<CirculantCase> circulant_cases() {
  return {
      {"ring 12, uniform", mixing_matrix(ring_graph(12), WeightScheme::Uniform), true},
      {"ring 7, metropolis", mixing_matrix(ring_graph(7), WeightScheme::Metropolis), true},
      {"torus 4 x 5, uniform", mixing_matrix(torus_graph(4, 5), WeightScheme::Uniform), true},
      {"torus 3 x 4, max-degree", mixing_matrix(torus_graph(3, 4), WeightScheme::MaxDegree), true},
      {"directed ring 9: 0.6 I + 0.4 S", circulant_from(1, 9, {{0, 0, 0.6}, {0, 1, 0.4}}), false},
      {"directed torus 3 x 4: 0.5 I + 0.3 right + 0.2 down",
       circulant_from(3, 4, {{0, 0, 0.5}, {0, 1, 0.3}, {1, 0, 0.2}}), false},
      {"signed, not stochastic: ring 10, 0.7 I - 0.2 S + 0.4 S^3",
       circulant_from(1, 10, {{0, 0, 0.7}, {0, 1, -0.2}, {0, 3, 0.4}}), false},
  };
}

/// The circulant engine's residual bound: the Fourier mode is computed within 60 u of the exact
/// one per entry (circulant.cpp, header), so B u and lambda u move by <= 60 u (||B||_2 + |lambda|)
/// ||u|| <= 120 u max(1, sum|c|) ||u||, plus the rounding of B u itself
/// (tol::consensus_residual_error); twice that for B^T (B u).
double residual_bound(const SparseMatrix& W, const SpectralReport& r, bool symmetric) {
  const StructureReport st = check_structure(W);
  const double scale = std::max(1.0, st.norm_inf);
  const double one = 120 * kU * scale + tol::consensus_residual_error(static_cast<std::size_t>(st.max_row_entries),
                                                                      st.norm_inf, static_cast<std::size_t>(W.rows()));
  return (symmetric ? 1.0 : 2.0 * (1.0 + r.rho.value)) * one;
}

TEST(CirculantEngine, AgreesWithTheDenseEngine) {
  for (const auto& c : circulant_cases()) {
    SCOPED_TRACE(c.name);
    ASSERT_EQ(check_structure(c.W).exactly_symmetric, c.symmetric);
    const SpectralReport s = spectral_analysis(c.W, {.engine = Engine::Circulant});
    const SpectralReport d = spectral_analysis(c.W, {.engine = Engine::Dense});
    ASSERT_EQ(s.engine, Engine::Circulant);
    EXPECT_EQ(s.rho.status, SolveStatus::Direct);
    ASSERT_TRUE(s.rho.error_bound && d.rho.error_bound);
    // Both are forward bounds on rho (the dense one: backward error of the SVD / symmetric
    // eigensolver, Weyl), so the two values differ by at most their sum.
    EXPECT_NEAR(s.rho.value, d.rho.value, *s.rho.error_bound + *d.rho.error_bound);
    EXPECT_LE(s.rho_lower, d.rho.value + *d.rho.error_bound);
    EXPECT_GE(s.rho_upper, d.rho.value - *d.rho.error_bound);
    EXPECT_LE(s.rho.residual, residual_bound(c.W, s, c.symmetric));
    ASSERT_TRUE(s.slem && d.slem && s.spectral_radius && d.spectral_radius);
    // W is normal, so its eigenvalues are perfectly conditioned and the dense eigensolver's
    // backward error tol::dense_spectral(n, ||W||_F) bounds them too.
    const double dense_w = tol::dense_spectral(static_cast<std::size_t>(c.W.rows()), to_dense(c.W).norm());
    EXPECT_NEAR(s.slem->value, d.slem->value, *s.slem->error_bound + dense_w);
    EXPECT_NEAR(s.spectral_radius->value, d.spectral_radius->value, *s.rho.error_bound + *d.rho.error_bound + dense_w);
  }
}

TEST(CirculantEngine, RingOf4000AndTorusOf300SquaredMatchTheClosedForms) {
  // Auto picks the circulant engine above the dense limit. Ring (I + A)/3: rho = 1/3 + 2/3
  // cos(2 pi / n), 1 - rho = 8.2e-7; torus (I + A)/5: rho = (3 + 2 cos(2 pi / 300)) / 5.
  struct Big {
    std::string name;
    SparseMatrix W;
    double want;
  };
  const std::vector<Big> cases = {
      {"ring 4000", mixing_matrix(ring_graph(4000), WeightScheme::Uniform),
       1.0 / 3 + 2.0 / 3 * std::cos(2 * std::numbers::pi / 4000)},
      {"torus 300 x 300", mixing_matrix(torus_graph(300, 300), WeightScheme::Uniform),
       (3 + 2 * std::cos(2 * std::numbers::pi / 300)) / 5},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const SpectralReport s = spectral_analysis(c.W);
    ASSERT_EQ(s.engine, Engine::Circulant);
    ASSERT_TRUE(s.rho.error_bound);
    // The stored W differs from the exact (I + A)/k by the rounding of 1/k (u per entry, a
    // circulant perturbation of norm <= k u), and the closed form rounds in 4 flops and a cos.
    const double k = check_structure(c.W).max_row_entries;
    EXPECT_NEAR(s.rho.value, c.want, *s.rho.error_bound + k * kU + 8 * kU);
    EXPECT_LE(s.rho.residual, 1e-10);  // the target of lib/GRAPHS.md; the derived bound is below:
    EXPECT_LE(s.rho.residual, residual_bound(c.W, s, true));
    // The bracket decides rho < 1 although 1 - rho is 8.2e-7 for the ring.
    EXPECT_LT(s.rho_upper, 1.0);
    EXPECT_LE(s.rho_lower, c.want + k * kU + 8 * kU);
    EXPECT_GE(s.rho_upper, c.want - k * kU - 8 * kU);
    EXPECT_LT(s.rho_upper - s.rho_lower, 1e-12);
  }
}

TEST(CirculantEngine, DetectionFindsTheLevelsAndRefusesAPerturbedEntry) {
  const SparseMatrix ring = mixing_matrix(ring_graph(12), WeightScheme::Uniform);
  const auto a = circulant_symbol(ring);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->m1, 1);
  EXPECT_EQ(a->m2, 12);
  ASSERT_EQ(a->terms.size(), 3u);
  EXPECT_EQ(a->terms[0].d2, 0);
  EXPECT_EQ(a->terms[1].d2, 1);
  EXPECT_EQ(a->terms[2].d2, 11);

  const SparseMatrix torus = mixing_matrix(torus_graph(4, 5), WeightScheme::Uniform);
  const auto b = circulant_symbol(torus);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->m1, 4);
  EXPECT_EQ(b->m2, 5);
  EXPECT_EQ(b->terms.size(), 5u);

  // Negative controls: one entry one ulp off, a missing entry, a non-circulant graph.
  SparseMatrix bad = torus;
  bad.coeffRef(7, 7) = std::nextafter(bad.coeffRef(7, 7), 1.0);
  EXPECT_FALSE(circulant_symbol(bad));
  SparseMatrix gap = ring;
  gap.coeffRef(5, 6) = 0.0;  // a stored zero counts as absent
  EXPECT_FALSE(circulant_symbol(gap));
  const SparseMatrix path = mixing_matrix(path_graph(12), WeightScheme::Metropolis);
  EXPECT_FALSE(circulant_symbol(path));
  EXPECT_THROW(spectral_analysis(bad, {.engine = Engine::Circulant}), InvalidInput);
  // One agent, W = [1]: a circulant of order 1 (c(0) = 1), so the circulant engine takes it
  // (mutation fdea3e94 refused n = 1).
  SparseMatrix one(1, 1);
  one.insert(0, 0) = 1.0;
  const auto c1 = circulant_symbol(one);
  ASSERT_TRUE(c1);
  EXPECT_EQ(c1->m1 * c1->m2, 1);
  EXPECT_EQ(spectral_analysis(one, {.engine = Engine::Circulant}).rho.value, 0.0);
  // Auto falls back to the sparse engine above the dense limit.
  EXPECT_EQ(spectral_analysis(bad, {.engine = Engine::Auto, .dense_limit = 10}).engine, Engine::Sparse);
}

TEST(CirculantEngine, AutoKeepsTheDenseEngineUpToTheDenseLimit) {
  const SparseMatrix ring = mixing_matrix(ring_graph(12), WeightScheme::Uniform);
  EXPECT_EQ(spectral_analysis(ring).engine, Engine::Dense);
  EXPECT_EQ(spectral_analysis(ring, {.engine = Engine::Auto, .dense_limit = 11}).engine, Engine::Circulant);
  EXPECT_EQ(parse_engine("circulant"), Engine::Circulant);
  EXPECT_EQ(engine_name(Engine::Circulant), "circulant");
}

}  // namespace
}  // namespace mdnpg::graph

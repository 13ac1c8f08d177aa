// Analysis of W (lib/include/mdnpg/core/graph/analysis.hpp): every structural flag shown true
// and false, rho against closed forms (ring, complete, path, hypercube, star, best-constant, the
// paper's topologies), the dense and sparse engines against each other (symmetric and not), the
// three spectral quantities where they differ, rho = 1 and its explanations, the consensus
// contraction, and honest reporting of an unconverged Lanczos run.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "mdnpg/core/graph.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"
#include "support/common.hpp"

namespace mdnpg::graph {
namespace {

using test::kU;
const double kPi = std::acos(-1.0);

SparseMatrix sparse(std::initializer_list<std::initializer_list<double>> rows) {
  const auto n = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd W(n, n);
  Eigen::Index i = 0;
  for (const auto& r : rows) {
    Eigen::Index j = 0;
    for (double x : r) W(i, j++) = x;
    ++i;
  }
  return to_sparse(W);
}

SpectralOptions dense() { return {.engine = Engine::Dense}; }
SpectralOptions sparse_engine() { return {.engine = Engine::Sparse}; }

/// ||W - J/n||_F, the scale of the dense engine's error bound (tol::dense_spectral).
double centred_frobenius(const SparseMatrix& W) {
  const Eigen::MatrixXd D = to_dense(W);
  return (D.array() - 1.0 / static_cast<double>(D.rows())).matrix().norm();
}

/// The dense engine's bound (its backward error plus forming W - J/n, u (||B||_F + 1)), plus the
/// distance of the stored W from the exact one the closed form describes (each of the k entries
/// of a row, diagonal 1 - sum included, within k u: ||dW||_2 <= ||dW||_inf <= k^2 u), plus the
/// closed form's own rounding (a cos and two flops: 4u).
double closed_form_tol(const SparseMatrix& W) {
  const double f = centred_frobenius(W);
  const double k = check_structure(W).max_row_entries;
  return tol::dense_spectral(static_cast<std::size_t>(W.rows()), f) + kU * (f + 1) + k * k * kU + 4 * kU;
}

// The de Bruijn-type W: rows 0, 2 average agents 0, 1; rows 1, 3 average agents 2, 3. Doubly
// stochastic, primitive, not symmetric; W^2 = J/4, so W - J/n is nilpotent (spectral radius 0,
// SLEM 0), yet ||W - J/n||_2 = 1: W^T W has two classes {0,1}, {2,3}.
SparseMatrix de_bruijn() { return sparse({{0.5, 0.5, 0, 0}, {0, 0, 0.5, 0.5}, {0.5, 0.5, 0, 0}, {0, 0, 0.5, 0.5}}); }

// ------------------------------------------------------------------------------------------
// Structure: every flag both ways.

TEST(GraphStructure, NonnegativeFlag) {
  EXPECT_TRUE(check_structure(mixing_matrix(star_graph(5), WeightScheme::Metropolis)).nonnegative);
  // Best constant on a star K_{1,4}: alpha = 2/(5 + 1), centre keeps 1 - 4/3 < 0.
  const StructureReport s = check_structure(mixing_matrix(star_graph(5), WeightScheme::BestConstant));
  EXPECT_FALSE(s.nonnegative);
  EXPECT_TRUE(s.doubly_stochastic);  // the sums alone, as the paper's "i.e." defines it
  // The centre's 1 - 4 alpha with alpha = 1/3 from a dense eigen-solve of L (||L||_F = sqrt 20):
  // alpha carries a relative tol::dense_spectral(5, sqrt 20) / 6, so 1 - 4 alpha is within 4x that.
  EXPECT_NEAR(s.min_entry, -1.0 / 3.0, tol::dense_spectral(5, std::sqrt(20.0)) + 4 * kU);
}

// The reported largest row-sum error is the largest (mutation 25161833 kept the smallest, 0):
// the ring of 4 with one row off by 3e-3 (a weight 1/3 -> 1/3 + 3e-3).
TEST(GraphStructure, MaxRowSumErrorIsTheLargestRowsError) {
  SparseMatrix W = mixing_matrix(ring_graph(4), WeightScheme::Uniform);
  EXPECT_LE(check_structure(W).max_row_sum_error, 4 * kU);  // 1/3 + 1/3 + 1/3: a few ulps
  W.coeffRef(2, 2) += 3e-3;
  const StructureReport s = check_structure(W);
  EXPECT_NEAR(s.max_row_sum_error, 3e-3, 8 * kU);
  EXPECT_FALSE(s.row_stochastic);
}

TEST(GraphStructure, RowColumnAndDoublyStochasticFlags) {
  const SparseMatrix U = mixing_matrix(star_graph(5), WeightScheme::Uniform);
  const StructureReport u = check_structure(U);
  EXPECT_TRUE(u.row_stochastic);
  EXPECT_FALSE(u.column_stochastic);  // column 0 sums to 1/5 + 4 * 1/2
  EXPECT_FALSE(u.doubly_stochastic);
  EXPECT_FALSE(u.symmetric);
  // |column 0 sum - 1| = |0.2 + 2 - 1| = 1.2, rounded sums: within 8u.
  EXPECT_NEAR(u.max_column_sum_error, 1.2, 8 * kU);

  const SparseMatrix Ut = U.transpose();
  const StructureReport ut = check_structure(Ut);
  EXPECT_FALSE(ut.row_stochastic);
  EXPECT_TRUE(ut.column_stochastic);

  const StructureReport m = check_structure(mixing_matrix(star_graph(5), WeightScheme::Metropolis));
  EXPECT_TRUE(m.row_stochastic);
  EXPECT_TRUE(m.column_stochastic);
  EXPECT_TRUE(m.doubly_stochastic);
}

TEST(GraphStructure, StochasticToleranceAdmitsRoundingAndNothingMore) {
  // A row written as 0.1 + 0.2 + 0.7 in decimal sums to 1 + 1.1e-16 in double: stochastic.
  const StructureReport a = check_structure(sparse({{0.1, 0.2, 0.7}, {0.7, 0.1, 0.2}, {0.2, 0.7, 0.1}}));
  EXPECT_TRUE(a.doubly_stochastic);
  // Off by 1e-12 = ~4500 u, beyond 8 k u = 24 u for k = 3 entries: not stochastic.
  const StructureReport b = check_structure(sparse({{0.1, 0.2, 0.7 + 1e-12}, {0.7, 0.1, 0.2}, {0.2, 0.7, 0.1}}));
  EXPECT_FALSE(b.row_stochastic);
  EXPECT_FALSE(b.column_stochastic);
}

TEST(GraphStructure, SymmetricFlag) {
  EXPECT_TRUE(check_structure(mixing_matrix(path_graph(6), WeightScheme::Metropolis)).symmetric);
  EXPECT_TRUE(check_structure(mixing_matrix(path_graph(6), WeightScheme::Metropolis)).exactly_symmetric);
  const StructureReport d = check_structure(de_bruijn());
  EXPECT_FALSE(d.symmetric);
  EXPECT_EQ(d.max_asymmetry, 0.5);
  // One ulp of asymmetry is symmetric within tolerance but not exactly.
  const double a = 0.3, b = std::nextafter(0.3, 1.0);
  const StructureReport e = check_structure(sparse({{0.7, a}, {b, 1 - b}}));
  EXPECT_TRUE(e.symmetric);
  EXPECT_FALSE(e.exactly_symmetric);
}

TEST(GraphStructure, SupportInGraphFlag) {
  const Graph ring = ring_graph(6);
  const SparseMatrix W = mixing_matrix(ring, WeightScheme::Metropolis);
  EXPECT_FALSE(check_structure(W).support_in_graph.has_value());  // no graph given
  EXPECT_EQ(check_structure(W, &ring).support_in_graph, std::optional<bool>(true));
  const StructureReport s = check_structure(mixing_matrix(complete_graph(6), WeightScheme::Metropolis), &ring);
  EXPECT_EQ(s.support_in_graph, std::optional<bool>(false));
  EXPECT_EQ(s.entries_outside_graph, 6 * 5 - 12);  // K_6 off-diagonal minus the ring's 2 x 6
  const Graph small = ring_graph(5);
  EXPECT_THROW(check_structure(W, &small), InvalidInput);  // wrong n
}

TEST(GraphStructure, ConnectedStronglyConnectedPrimitiveAndGramFlags) {
  const StructureReport ring = check_structure(mixing_matrix(ring_graph(6), WeightScheme::Metropolis));
  EXPECT_TRUE(ring.connected);
  EXPECT_TRUE(ring.strongly_connected);
  EXPECT_TRUE(ring.primitive);
  EXPECT_EQ(ring.period, 1);
  EXPECT_TRUE(ring.gram_irreducible);
  EXPECT_TRUE(ring.positive_diagonal);

  const StructureReport id = check_structure(sparse({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
  EXPECT_FALSE(id.connected);
  EXPECT_EQ(id.num_components, 3);
  EXPECT_FALSE(id.strongly_connected);
  EXPECT_FALSE(id.primitive);
  EXPECT_FALSE(id.gram_irreducible);

  // Upper triangular: the undirected support is connected, the directed one is not strong.
  const StructureReport up = check_structure(sparse({{0.5, 0.5}, {0, 1}}));
  EXPECT_TRUE(up.connected);
  EXPECT_FALSE(up.strongly_connected);
  EXPECT_FALSE(up.primitive);

  // K_2 with a zero diagonal: irreducible with period 2, no positive diagonal.
  const StructureReport swap = check_structure(sparse({{0, 1}, {1, 0}}));
  EXPECT_TRUE(swap.strongly_connected);
  EXPECT_EQ(swap.period, 2);
  EXPECT_FALSE(swap.primitive);
  EXPECT_FALSE(swap.positive_diagonal);
  EXPECT_FALSE(swap.gram_irreducible);  // W^T W = I

  // The directed 3-cycle: period 3.
  EXPECT_EQ(check_structure(sparse({{0, 1, 0}, {0, 0, 1}, {1, 0, 0}})).period, 3);

  const StructureReport db = check_structure(de_bruijn());
  EXPECT_TRUE(db.connected);
  EXPECT_TRUE(db.primitive);
  EXPECT_FALSE(db.gram_irreducible);
  EXPECT_EQ(db.gram_components, 2);
}

// ------------------------------------------------------------------------------------------
// rho against closed forms (dense engine).

TEST(GraphSpectrum, RingEigenvaluesAreOneThirdPlusTwoThirdsCosine) {
  for (int n : {3, 4, 5, 8, 11}) {
    SCOPED_TRACE(n);
    const SparseMatrix W = mixing_matrix(ring_graph(n), WeightScheme::Uniform);  // (I + A)/3
    const SpectralReport r = spectral_analysis(W, dense());
    std::vector<double> want, got;
    double rho = 0.0;
    for (int k = 0; k < n; ++k) {
      want.push_back(1.0 / 3.0 + 2.0 / 3.0 * std::cos(2 * kPi * k / n));
      if (k > 0) rho = std::max(rho, std::abs(want.back()));
    }
    for (const auto& z : r.eigenvalues) got.push_back(z.real());
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    // Symmetric dense eigenvalues: Weyl with the backward error tol::dense_spectral(n, ||W||_F).
    const double te = tol::dense_spectral(static_cast<std::size_t>(n), to_dense(W).norm()) + 4 * kU;
    for (int k = 0; k < n; ++k) EXPECT_NEAR(got[static_cast<std::size_t>(k)], want[static_cast<std::size_t>(k)], te);
    EXPECT_NEAR(r.rho.value, rho, closed_form_tol(W));
    // The certified bracket is about the stored W: widen it by the representation and cos errors.
    EXPECT_LE(r.rho_lower, rho + closed_form_tol(W));
    EXPECT_GE(r.rho_upper + closed_form_tol(W), rho);
  }
}

TEST(GraphSpectrum, CompleteGraphMixesInOneStep) {
  for (auto s :
       {WeightScheme::Metropolis, WeightScheme::MaxDegree, WeightScheme::Uniform, WeightScheme::BestConstant}) {
    const SparseMatrix W = mixing_matrix(complete_graph(7), s);
    // W = J/n up to the rounding of its entries (1/7, and 1 - 6/7 on the diagonal): the
    // representation term of closed_form_tol (k^2 u, k = 7 entries a row) covers it.
    EXPECT_LE(spectral_analysis(W, dense()).rho.value, closed_form_tol(W));
  }
  // Lazy: (I + J/n)/2 has eigenvalues 1 and 1/2 (n - 1 times).
  const SparseMatrix L = mixing_matrix(complete_graph(7), WeightScheme::LazyMetropolis);
  EXPECT_NEAR(spectral_analysis(L, dense()).rho.value, 0.5, closed_form_tol(L));
}

TEST(GraphSpectrum, PathHypercubeStarAndBestConstantClosedForms) {
  for (int n : {3, 6, 10}) {
    // Max-degree on a path: W = I - L/3, L eigenvalues 2 - 2 cos(pi k/n), rho = (1 + 2 cos(pi/n))/3.
    const SparseMatrix W = mixing_matrix(path_graph(n), WeightScheme::MaxDegree);
    EXPECT_NEAR(spectral_analysis(W, dense()).rho.value, (1 + 2 * std::cos(kPi / n)) / 3, closed_form_tol(W)) << n;
  }
  for (int d : {1, 2, 3, 5}) {
    // Q_d with max-degree (= Metropolis, regular): eigenvalues 1 - 2j/(d+1), rho = (d-1)/(d+1).
    const SparseMatrix W = mixing_matrix(hypercube_graph(d), WeightScheme::MaxDegree);
    EXPECT_NEAR(spectral_analysis(W, dense()).rho.value, (d - 1.0) / (d + 1.0), closed_form_tol(W)) << d;
  }
  for (int n : {3, 5, 9}) {
    // Metropolis on a star: W = I - L/n (edge weight 1/(1 + (n-1))), L eigenvalues 0, 1, n:
    // W's are 1, 1 - 1/n, 0, so rho = 1 - 1/n.
    const SparseMatrix W = mixing_matrix(star_graph(n), WeightScheme::Metropolis);
    EXPECT_NEAR(spectral_analysis(W, dense()).rho.value, 1.0 - 1.0 / n, closed_form_tol(W)) << n;
  }
  {
    // Best constant on a ring of 8: L eigenvalues 2 - 2cos(2 pi k/8): lambda_1 = 4,
    // lambda_7 = 2 - sqrt 2, rho = (lambda_1 - lambda_7)/(lambda_1 + lambda_7). alpha comes from a
    // dense solve of L (||L||_F = sqrt(8 * 6)): its relative error adds tol::dense_spectral(8, sqrt 48).
    const SparseMatrix W = mixing_matrix(ring_graph(8), WeightScheme::BestConstant);
    const double l1 = 4.0, l7 = 2.0 - std::sqrt(2.0);
    EXPECT_NEAR(spectral_analysis(W, dense()).rho.value, (l1 - l7) / (l1 + l7),
                closed_form_tol(W) + 2 * tol::dense_spectral(8, std::sqrt(48.0)));
  }
}

TEST(GraphSpectrum, PaperTopologiesRho) {
  const std::string ref = MDNPG_REFERENCE_DATA_DIR;
  // Dense: W = J/5 exactly (0.2 everywhere), so W - J/n = 0 and rho = 0 exactly.
  EXPECT_EQ(spectral_analysis(read_matrix_file(ref + "/connectivity_n5_dense.json").W, dense()).rho.value, 0.0);
  // Ring: rho = 1/3 + 2/3 cos(2 pi / 5) = 0.53934466...
  const SparseMatrix R = read_matrix_file(ref + "/connectivity_n5_ring.json").W;
  EXPECT_NEAR(spectral_analysis(R, dense()).rho.value, 1.0 / 3 + 2.0 / 3 * std::cos(2 * kPi / 5), closed_form_tol(R));
  // Bipartite: max-degree on K_{3,2}, L eigenvalues 0, 2, 2, 3, 5 -> W's 1, 1/2, 1/2, 1/4, -1/4.
  const SparseMatrix B = read_matrix_file(ref + "/connectivity_n5_bipartite.json").W;
  EXPECT_NEAR(spectral_analysis(B, dense()).rho.value, 0.5, closed_form_tol(B));
}

// ------------------------------------------------------------------------------------------
// Non-symmetric W: rho, the spectral radius of W - J/n and the SLEM differ.

TEST(GraphSpectrum, DeBruijnHasRhoOneButSpectralRadiusZero) {
  const SparseMatrix W = de_bruijn();
  const SpectralReport r = spectral_analysis(W, dense());
  const double te = closed_form_tol(W);
  EXPECT_NEAR(r.rho.value, 1.0, te);  // singular values of W - J/n: 1, 1/2... the top one is 1
  ASSERT_TRUE(r.spectral_radius && r.slem);
  // W - J/n is nilpotent with Jordan blocks of size 2: a backward error e moves its eigenvalues by
  // up to sqrt(e ||B||); with e = te and ||B|| <= 1, the computed spectral radius is <= sqrt(te).
  EXPECT_LE(r.spectral_radius->value, std::sqrt(te));
  EXPECT_LE(r.slem->value, std::sqrt(te));
  EXPECT_FALSE(r.spectral_radius->error_bound.has_value());  // non-normal: no forward bound claimed

  const Analysis a = analyze(W, nullptr, {.spectral = dense()});
  EXPECT_EQ(a.rho_below_one, std::optional<bool>(false));
  EXPECT_NE(a.rho_explanation.find("W^T W is reducible"), std::string::npos) << a.rho_explanation;
}

/// A random doubly stochastic, non-symmetric W: a convex combination of permutation matrices
/// (Birkhoff), from the project's generator.
SparseMatrix birkhoff(int n, int terms, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> c(static_cast<std::size_t>(terms));
  double total = 0;
  for (auto& x : c) total += (x = 0.1 + rng.uniform01());
  for (int t = 0; t < terms; ++t) {
    std::vector<int> p(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = i;
    for (int i = n - 1; i > 0; --i)
      std::swap(p[static_cast<std::size_t>(i)], p[rng.uniform_int(static_cast<std::uint64_t>(i + 1))]);
    for (int i = 0; i < n; ++i) W(i, p[static_cast<std::size_t>(i)]) += c[static_cast<std::size_t>(t)] / total;
  }
  return to_sparse(W);
}

/// Condition number 1/|y^H x| (unit x, y) of the eigenvalue of largest modulus of A (first-order
/// perturbation theory: |d lambda| <= kappa ||E||), from the dense right and left eigenvectors.
double top_eigenvalue_condition(const Eigen::MatrixXd& A, int which) {
  Eigen::EigenSolver<Eigen::MatrixXd> r(A), l(A.transpose());
  const auto order = [](const Eigen::VectorXcd& ev) {
    std::vector<Eigen::Index> idx(static_cast<std::size_t>(ev.size()));
    for (Eigen::Index i = 0; i < ev.size(); ++i) idx[static_cast<std::size_t>(i)] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](auto a, auto b) { return std::abs(ev(a)) > std::abs(ev(b)); });
    return idx;
  };
  const auto ir = order(r.eigenvalues()), il = order(l.eigenvalues());
  const Eigen::VectorXcd x = r.eigenvectors().col(ir[static_cast<std::size_t>(which)]).normalized();
  // The left eigenvector of lambda is the right one of A^T for lambda itself (not its conjugate).
  const std::complex<double> lam = r.eigenvalues()(ir[static_cast<std::size_t>(which)]);
  Eigen::Index best = il[0];
  for (auto k : il)
    if (std::abs(l.eigenvalues()(k) - lam) < std::abs(l.eigenvalues()(best) - lam)) best = k;
  const Eigen::VectorXcd y = l.eigenvectors().col(best).normalized();
  return 1.0 / std::abs((y.array() * x.array()).sum());  // y^T x: A^T y = lambda y, so y^T A = lambda y^T
}

TEST(GraphSpectrum, NonSymmetricDoublyStochasticRhoExceedsSpectralRadius) {
  const SparseMatrix W = birkhoff(12, 3, 42);
  const StructureReport s = check_structure(W);
  ASSERT_TRUE(s.doubly_stochastic);
  ASSERT_FALSE(s.symmetric);
  const SpectralReport r = spectral_analysis(W, dense());
  ASSERT_TRUE(r.spectral_radius && r.slem);
  const Eigen::MatrixXd B = to_dense(W).array() - 1.0 / 12;
  const double kappa = top_eigenvalue_condition(B, 0);
  const double te = closed_form_tol(W);
  // Doubly stochastic => spec(B) = spec(W) with 1 -> 0, so spectral radius of B = SLEM of W, each
  // to kappa times the backward error.
  EXPECT_NEAR(r.spectral_radius->value, r.slem->value, 2 * kappa * te);
  // ||B||_2 >= rho(B) always; here strictly, by far more than the errors.
  EXPECT_GT(r.rho.value - r.spectral_radius->value, te + kappa * te);
}

TEST(GraphSpectrum, SpectralRadiusAndSlemDifferWhenWIsNotStochastic) {
  // W = diag(1/2, 1/5): B = W - J/2 = [[0, -1/2], [-1/2, -3/10]], eigenvalues
  // (-3/10 -+ sqrt(0.09 + 1))/2, so rho = spectral radius = (0.3 + sqrt 1.09)/2; SLEM(W) = 1/5.
  const SparseMatrix W = sparse({{0.5, 0}, {0, 0.2}});
  const SpectralReport r = spectral_analysis(W, dense());
  const double want = (0.3 + std::sqrt(1.09)) / 2;
  const double te = closed_form_tol(W);
  EXPECT_NEAR(r.rho.value, want, te);
  EXPECT_NEAR(r.spectral_radius->value, want, te);  // symmetric: normal, spectral radius = norm
  EXPECT_NEAR(r.slem->value, 0.2, te);
}

// ------------------------------------------------------------------------------------------
// The two engines agree where both run.

struct EngineCase {
  std::string name;
  SparseMatrix W;
};

std::vector<EngineCase> engine_cases() {
  std::vector<EngineCase> c;
  c.push_back({"ring 64 uniform", mixing_matrix(ring_graph(64), WeightScheme::Uniform)});
  c.push_back({"torus 10x12 metropolis", mixing_matrix(torus_graph(10, 12), WeightScheme::Metropolis)});
  c.push_back({"hypercube 7 max-degree", mixing_matrix(hypercube_graph(7), WeightScheme::MaxDegree)});
  c.push_back({"geometric 200 metropolis",
               mixing_matrix(random_geometric_graph(200, 0.15, 4, {.require_connected = true}).graph,
                             WeightScheme::Metropolis)});
  c.push_back({"erdos-renyi 150 lazy", mixing_matrix(erdos_renyi_graph(150, 0.05, 9, {.require_connected = true}).graph,
                                                     WeightScheme::LazyMetropolis)});
  c.push_back({"star 40 uniform (non-symmetric)", mixing_matrix(star_graph(40), WeightScheme::Uniform)});
  c.push_back({"birkhoff 80 (non-symmetric)", birkhoff(80, 3, 5)});
  c.push_back({"bipartite 9 max-degree", mixing_matrix(complete_bipartite_graph(5, 4), WeightScheme::MaxDegree)});
  return c;
}

TEST(GraphEngines, SparseAgreesWithDense) {
  for (const auto& c : engine_cases()) {
    SCOPED_TRACE(c.name);
    const SpectralReport d = spectral_analysis(c.W, dense());
    const SpectralReport s = spectral_analysis(c.W, sparse_engine());
    ASSERT_EQ(s.engine, Engine::Sparse);
    ASSERT_EQ(s.rho.status, SolveStatus::Converged);
    ASSERT_TRUE(s.rho.error_bound && d.rho.error_bound);
    // |rho_s - rho| <= the Lanczos residual bound (valid: it converged to the top eigenvalue, which
    // this comparison checks) and |rho_d - rho| <= the dense backward-error bound.
    EXPECT_NEAR(s.rho.value, d.rho.value, *s.rho.error_bound + *d.rho.error_bound);
    // The certified bracket contains the dense value (to the dense error).
    EXPECT_LE(s.rho_lower, d.rho.value + *d.rho.error_bound);
    EXPECT_GE(s.rho_upper, d.rho.value - *d.rho.error_bound);
    ASSERT_TRUE(s.spectral_radius && d.spectral_radius && s.slem && d.slem);
    const bool sym = check_structure(c.W).exactly_symmetric;
    if (sym) {
      EXPECT_NEAR(s.spectral_radius->value, d.spectral_radius->value, *s.rho.error_bound + *d.rho.error_bound);
      EXPECT_NEAR(s.slem->value, d.slem->value, *s.slem->error_bound + *d.slem->error_bound);
    } else {
      // Arnoldi's Ritz pair is an exact eigenpair of A + E with ||E|| = residual: the eigenvalue
      // moves by <= kappa ||E|| (first order; a factor 2 for the second-order term), and the
      // dense one by <= kappa times its backward error.
      const Eigen::MatrixXd Wd = to_dense(c.W);
      const Eigen::MatrixXd B = Wd.array() - 1.0 / static_cast<double>(Wd.rows());
      const double kb = top_eigenvalue_condition(B, 0), kw = top_eigenvalue_condition(Wd, 1);
      const double tb = closed_form_tol(c.W), tw = tol::dense_spectral(static_cast<std::size_t>(Wd.rows()), Wd.norm());
      EXPECT_NEAR(s.spectral_radius->value, d.spectral_radius->value, 2 * kb * (s.spectral_radius->residual + tb));
      EXPECT_NEAR(s.slem->value, d.slem->value, 2 * kw * (s.slem->residual + tw));
    }
  }
}

TEST(GraphEngines, SparseTorusAtTenThousandAgentsMatchesTheClosedForm) {
  // Uniform on a 100 x 100 torus: eigenvalues (1 + 2cos(2 pi a/100) + 2cos(2 pi b/100))/5, the
  // largest non-trivial (3 + 2 cos(2 pi/100))/5 (the most negative, -3/5, is smaller in modulus).
  const SparseMatrix W = mixing_matrix(torus_graph(100, 100), WeightScheme::Uniform);
  const SpectralReport s = spectral_analysis(W, {.engine = Engine::Sparse, .compute_extras = false});
  ASSERT_EQ(s.rho.status, SolveStatus::Converged);
  const double want = (3 + 2 * std::cos(2 * kPi / 100)) / 5;
  // Residual bound, plus the rounding of the closed form (4u) and of the Rayleigh quotient (a dot
  // product of n terms after two matrix-free products: <= (n + 2 tol::consensus_residual_error) u).
  const double rq_rounding = 10000 * kU + 2 * tol::consensus_residual_error(5, 1.0, 10000);
  EXPECT_NEAR(s.rho.value, want, *s.rho.error_bound + 4 * kU + rq_rounding);
  // The bracket is certified (its own rounding is already allowed for): only the closed form's 4u.
  EXPECT_LE(s.rho_lower, want + 4 * kU);
  EXPECT_GE(s.rho_upper, want - 4 * kU);
}

// The certified upper bound in O(nnz) (spectral.cpp rho_upper_bound) on W = J/8, the complete
// graph of 8 with uniform weights 1/8 (exact in binary): B = W - J/n = 0 entry by entry, so
// sqrt(||B||_1 ||B||_inf) = 0 exactly (every entry of W is stored: no implicit -1/n). A wrong
// count of the stored entries (mutation 41de07c6) adds implicit -1/n entries and gives 1. On the
// ring of 5 (weights 1/3): each row of |B| sums to 3 (1/3 - 1/5) + 2/5 = 4/5, so the bound is 4/5
// up to its (n + 2) u rounding-up.
TEST(GraphEngines, TheNormBoundIsExactWhereItCanBe) {
  const SpectralReport j = spectral_analysis(mixing_matrix(complete_graph(8), WeightScheme::Uniform),
                                             {.engine = Engine::Sparse, .compute_extras = false});
  EXPECT_EQ(j.rho_upper, 0.0);
  const SpectralReport r = spectral_analysis(mixing_matrix(ring_graph(5), WeightScheme::Uniform),
                                             {.engine = Engine::Sparse, .compute_extras = false});
  // 0.8 and its rounding: the O(n)-term sums (n u) and the rounding-up (n + 2) u, n = 5.
  EXPECT_NEAR(r.rho_upper, 0.8, 0.8 * 16 * kU);
  EXPECT_GE(r.rho_upper, 1.0 / 3 + 2.0 / 3 * std::cos(2 * kPi / 5));  // it bounds rho
}

TEST(GraphEngines, UnconvergedLanczosStillReportsItsValueResidualAndBracket) {
  // Ring of 2000: 1 - rho ~ 6.6e-6 sits in a cluster; two restarts cannot converge.
  const SparseMatrix W = mixing_matrix(ring_graph(2000), WeightScheme::Uniform);
  const SpectralReport s =
      spectral_analysis(W, {.engine = Engine::Sparse, .tolerance = 1e-14, .max_restarts = 2, .compute_extras = false});
  EXPECT_EQ(s.rho.status, SolveStatus::NotConverged);
  EXPECT_EQ(s.rho.restarts, 3);                    // Spectra counts the initial factorisation plus 2 restarts
  EXPECT_GT(s.rho.residual, 1e-14 * s.rho.value);  // the reason it did not converge
  const double want = 1.0 / 3 + 2.0 / 3 * std::cos(2 * kPi / 2000);
  // The certified bracket holds regardless of convergence (lower: ||B u|| / ||u|| less its
  // rounding; upper: the norm bound of analysis.hpp, rounded up); the closed form adds 4u.
  EXPECT_LE(s.rho_lower, want + 4 * kU);
  EXPECT_GE(s.rho_upper, want - 4 * kU);
  // The estimate itself is a Rayleigh quotient, below rho up to its rounding (n-term dot product).
  EXPECT_LT(s.rho.value, want + 4 * kU + 2000 * kU + 2 * tol::consensus_residual_error(3, 1.0, 2000));
}

// ------------------------------------------------------------------------------------------
// rho < 1, its explanations, and the contraction.

TEST(GraphAnalysis, RhoBelowOneTrueFalseAndUndecided) {
  const Analysis ok = analyze(mixing_matrix(ring_graph(6), WeightScheme::Metropolis), nullptr);
  EXPECT_EQ(ok.rho_below_one, std::optional<bool>(true));
  EXPECT_TRUE(ok.rho_explanation.empty());

  const Analysis half = analyze(sparse({{0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5}}), nullptr);  // rho = 1/2, not DS
  EXPECT_EQ(half.rho_below_one, std::optional<bool>(true));

  const Analysis twice = analyze(sparse({{2, 0}, {0, 2}}), nullptr);  // rho = 2
  EXPECT_EQ(twice.rho_below_one, std::optional<bool>(false));
  EXPECT_NE(twice.rho_explanation.find("not doubly stochastic"), std::string::npos);

  // c W_ring with c = 1 + 1e-6 (not DS, rho = c rho_ring ~ 1 + 3e-7) from 1 restart of Lanczos:
  // the bracket straddles 1, so the answer is "undecided", with the reason.
  SparseMatrix W = mixing_matrix(ring_graph(3000), WeightScheme::Uniform);
  W *= 1.0 + 1e-6;
  const Analysis und =
      analyze(W, nullptr, {.spectral = {.engine = Engine::Sparse, .max_restarts = 1, .compute_extras = false}});
  EXPECT_FALSE(und.rho_below_one.has_value());
  EXPECT_NE(und.rho_explanation.find("not separated from 1"), std::string::npos) << und.rho_explanation;
}

TEST(GraphAnalysis, ExplanationsOfRhoOne) {
  const Analysis id = analyze(sparse({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}), nullptr);
  EXPECT_EQ(id.rho_below_one, std::optional<bool>(false));
  EXPECT_NE(id.rho_explanation.find("disconnected (3 components)"), std::string::npos) << id.rho_explanation;

  const Analysis swap = analyze(sparse({{0, 1}, {1, 0}}), nullptr);
  EXPECT_NE(swap.rho_explanation.find("periodic with period 2"), std::string::npos) << swap.rho_explanation;

  const Analysis cyc = analyze(sparse({{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}), nullptr);
  EXPECT_NE(cyc.rho_explanation.find("period 3"), std::string::npos) << cyc.rho_explanation;

  // Signed and doubly stochastic with rho > 1: I - alpha L with alpha = 1, too large for a star.
  const Graph star = star_graph(5);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 5; ++i) {
    L(i, i) = star.degree(i);
    for (int j : star.neighbours(i)) L(i, j) = -1;
  }
  const Analysis neg = analyze(to_sparse(Eigen::MatrixXd::Identity(5, 5) - L), nullptr);  // eigenvalues 1, 0, 0, 0, -4
  EXPECT_EQ(neg.rho_below_one, std::optional<bool>(false));
  EXPECT_NE(neg.rho_explanation.find("negative entries"), std::string::npos) << neg.rho_explanation;
  // rho = 4: the eigenvalue -4 of W (W - J/n is symmetric); dense error bound.
  EXPECT_NEAR(neg.spectral.rho.value, 4.0, *neg.spectral.rho.error_bound);
}

TEST(GraphAnalysis, ContractionWithinRhoTrueAndFalse) {
  // Row-stochastic W: ||W x - mean(x) 1|| = ||(W - J/n)(x - mean(x) 1)|| <= rho ||x - mean(x) 1||.
  for (const auto& W : {mixing_matrix(ring_graph(30), WeightScheme::Metropolis),
                        mixing_matrix(star_graph(30), WeightScheme::Uniform), de_bruijn()}) {
    const Analysis a = analyze(W, nullptr);
    EXPECT_TRUE(a.contraction.within_rho) << a.contraction.worst_ratio << " vs " << a.spectral.rho.value;
    EXPECT_GT(a.contraction.steps, 0);
  }
  // W = 2I: ||2x - mean 1||^2 = 4 d^2 + n mean^2 > (2 d)^2 = (rho d)^2, since rho(2I - J/n) = 2.
  const Analysis a = analyze(sparse({{2, 0, 0}, {0, 2, 0}, {0, 0, 2}}), nullptr);
  EXPECT_FALSE(a.contraction.within_rho);
  EXPECT_GT(a.contraction.worst_ratio, 2.0);
  // Symmetric ring: the ratios approach rho = spectral radius from below.
  const Analysis ring =
      analyze(mixing_matrix(ring_graph(30), WeightScheme::Metropolis), nullptr, {.contraction_steps = 400});
  EXPECT_LE(ring.contraction.geometric_mean_ratio, ring.spectral.rho.value + ring.contraction.tolerance);
  // W = J/n: consensus after one step; ratio 0, geometric mean 0.
  const Analysis j = analyze(mixing_matrix(complete_graph(6), WeightScheme::MaxDegree), nullptr);
  EXPECT_EQ(j.contraction.geometric_mean_ratio, 0.0);
}

TEST(GraphAnalysis, OptionsAreValidated) {
  const SparseMatrix W = mixing_matrix(ring_graph(5), WeightScheme::Uniform);
  EXPECT_THROW(spectral_analysis(W, {.tolerance = 0.0}), InvalidInput);
  EXPECT_THROW(spectral_analysis(W, {.max_restarts = -1}), InvalidInput);
  EXPECT_THROW(parse_engine("gpu"), InvalidInput);
  EXPECT_EQ(parse_engine("auto"), Engine::Auto);
  EXPECT_EQ(spectral_analysis(W).engine, Engine::Dense);  // auto, n <= kDenseLimit
  EXPECT_THROW(consensus_contraction(W, {}, -1, 0), InvalidInput);
}

TEST(GraphAnalysis, SingleAgent) {
  // n = 1, W = [1]: the paper's single-agent reduction, rho = 0; no second eigenvalue: SLEM 0.
  const Analysis a = analyze(sparse({{1}}), nullptr);
  EXPECT_EQ(a.spectral.rho.value, 0.0);
  EXPECT_EQ(a.spectral.slem->value, 0.0);
  EXPECT_TRUE(a.structure.doubly_stochastic);
  EXPECT_TRUE(a.structure.primitive);
  EXPECT_EQ(a.rho_below_one, std::optional<bool>(true));
  // Sparse requested: n < 3 falls back to the dense formulas, and says so.
  const SpectralReport s = spectral_analysis(sparse({{1}}), sparse_engine());
  EXPECT_NE(s.rho.method.find("below Lanczos"), std::string::npos);
}

}  // namespace
}  // namespace mdnpg::graph

// Properties of the graph module (lib/include/mdnpg/core/graph.hpp) over random small graphs and
// mixing matrices (n <= 12), with shrinking. Generators are domain generators (graphs, schemes,
// permutation mixtures, weights k/8), never raw doubles; hypotheses are RC_PRE.
//
// Reproducing a failure: RapidCheck prints the seed and the shrunk case; rerun only that
// property with it, e.g.
//   RC_PARAMS="seed=1234567890" ./build/bin/property_tests --gtest_filter='GraphProperties.*'
// (add "max_success=1000" to search harder, "noshrink=1" to see the original case).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "mdnpg/core/graph.hpp"
#include "mdnpg/testing/generators.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/common.hpp"

namespace mdnpg::graph {

// How RapidCheck prints a shrunk counterexample (found by ADL, so outside the unnamed namespace).
void showValue(const Graph& g, std::ostream& os) {
  os << "Graph(n = " << g.num_vertices() << ", edges = {";
  for (auto [i, j] : g.edges()) os << "(" << i << "," << j << ")";
  os << "})";
}
void showValue(WeightScheme s, std::ostream& os) { os << scheme_name(s); }
void showValue(SolveStatus s, std::ostream& os) { os << status_name(s); }

namespace {

using test::kU;

// ------------------------------------------------------------------------------------------
// Generators.

/// The installed generator (mdnpg/testing/generators.hpp), in this file's argument order.
rc::Gen<Graph> gen_graph(int max_n, bool connected, int min_n = 1) {
  return testing::gen_graph({.min_agents = min_n, .max_agents = max_n, .connected = connected});
}

rc::Gen<WeightScheme> gen_scheme(bool allow_best_constant) {
  std::vector<WeightScheme> s = {WeightScheme::Metropolis, WeightScheme::LazyMetropolis, WeightScheme::MaxDegree,
                                 WeightScheme::Uniform};
  if (allow_best_constant) s.push_back(WeightScheme::BestConstant);
  return rc::gen::elementOf(s);
}

/// A generated W with the graph it was built on (if any) and how it was built.
struct Case {
  Eigen::MatrixXd W;
  std::optional<Graph> graph;
  std::string kind;
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.kind << "\n" << c.W << "\n"; }

Eigen::MatrixXd permutation_mixture(int n, int terms) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
  int total = 0;
  std::vector<int> weight;
  for (int t = 0; t < terms; ++t) total += weight.emplace_back(*rc::gen::inRange(1, 5));
  for (int t = 0; t < terms; ++t) {
    std::vector<int> p(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = i;
    for (int i = n - 1; i > 0; --i)
      std::swap(p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(*rc::gen::inRange(0, i + 1))]);
    for (int i = 0; i < n; ++i)
      W(i, p[static_cast<std::size_t>(i)]) += static_cast<double>(weight[static_cast<std::size_t>(t)]) / total;
  }
  return W;
}

/// Any W: schemes on (possibly disconnected) graphs, given the graph or a different one;
/// permutation mixtures (doubly stochastic, mostly non-symmetric; one permutation is degenerate);
/// weights k/8 on a random pattern, raw, row-normalised, transposed or symmetrised; signed
/// (I - L); and the classic degenerate matrices.
rc::Gen<Case> gen_any_matrix() {
  return rc::gen::exec([] {
    Case c;
    const int kind = *rc::gen::inRange(0, 6);
    if (kind == 0) {
      const bool connected = *rc::gen::arbitrary<bool>();
      const Graph g = *gen_graph(10, connected);
      const WeightScheme s = *gen_scheme(connected && is_connected(g));
      c.W = to_dense(mixing_matrix(g, s));
      c.kind = scheme_name(s) + " on a graph";
      // Half of the time the support is checked against another graph on the same agents.
      if (*rc::gen::arbitrary<bool>()) {
        c.graph = g;
      } else {
        std::vector<std::pair<int, int>> e;
        for (auto [i, j] : g.edges())
          if (*rc::gen::inRange(0, 4) > 0) e.emplace_back(i, j);
        c.graph = Graph::from_edges(g.num_vertices(), e);
        c.kind += " (checked against a subgraph)";
      }
    } else if (kind == 1) {
      const int n = *rc::gen::inRange(1, 11);
      c.W = permutation_mixture(n, *rc::gen::inRange(1, 4));
      c.kind = "permutation mixture";
    } else if (kind == 2) {
      const int n = *rc::gen::inRange(1, 9);
      c.W = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if (*rc::gen::inRange(0, 3) == 0) c.W(i, j) = *rc::gen::inRange(1, 9) / 8.0;
      const int shape = *rc::gen::inRange(0, 4);
      if (shape >= 1)
        for (int i = 0; i < n; ++i)
          if (c.W.row(i).sum() > 0) c.W.row(i) /= c.W.row(i).sum();
      if (shape == 2) c.W.transposeInPlace();
      if (shape == 3) c.W = (c.W + c.W.transpose()).eval() / 2;
      c.kind = std::string("weights k/8, ") + (shape == 0   ? "raw"
                                               : shape == 1 ? "rows normalised"
                                               : shape == 2 ? "columns normalised"
                                                            : "symmetrised");
    } else if (kind == 3) {
      const Graph g = *gen_graph(8, true);
      const int n = g.num_vertices();
      c.W = Eigen::MatrixXd::Identity(n, n);
      const double a =
          *rc::gen::inRange(1, 5) / 4.0;  // alpha in {1/4, ..., 1}: I - alpha L, signed when alpha d_max > 1
      for (int i = 0; i < n; ++i) {
        c.W(i, i) -= a * g.degree(i);
        for (int j : g.neighbours(i)) c.W(i, j) = a;
      }
      c.graph = g;
      c.kind = "I - alpha L";
    } else {
      const int n = *rc::gen::inRange(2, 9);
      const int which = *rc::gen::inRange(0, 4);
      c.W = Eigen::MatrixXd::Zero(n, n);
      if (which == 0) c.W.setIdentity();
      for (int i = 0; i < n; ++i) {
        if (which == 1) c.W(i, (i + 1) % n) = 1;  // directed cycle
        if (which == 2) {                         // de Bruijn-like: row i averages agents 2i and 2i + 1 (mod n)
          c.W(i, (2 * i) % n) += 0.5;
          c.W(i, (2 * i + 1) % n) += 0.5;
        }
        if (which == 3) c.W(i, i) = 0.5;  // contracting, not stochastic
      }
      c.kind = std::vector<std::string>{"identity", "directed cycle", "de Bruijn-like",
                                        "I/2"}[static_cast<std::size_t>(which)];
    }
    return c;
  });
}

// ------------------------------------------------------------------------------------------
// Independent oracles: dense loops and boolean closures written for the test.

using Pattern = std::vector<std::vector<bool>>;

Pattern pattern(const Eigen::MatrixXd& W) {
  const auto n = static_cast<std::size_t>(W.rows());
  Pattern p(n, std::vector<bool>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) p[i][j] = W(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) != 0.0;
  return p;
}

/// Warshall transitive closure with the diagonal (reflexive).
Pattern closure(Pattern p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) p[i][i] = true;
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      if (p[i][k])
        for (std::size_t j = 0; j < n; ++j) p[i][j] = p[i][j] || p[k][j];
  return p;
}

bool all_true(const Pattern& p) {
  return std::all_of(p.begin(), p.end(),
                     [](const auto& r) { return std::all_of(r.begin(), r.end(), [](bool b) { return b; }); });
}

Pattern product(const Pattern& a, const Pattern& b) {
  const std::size_t n = a.size();
  Pattern c(n, std::vector<bool>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < n; ++k)
      if (a[i][k])
        for (std::size_t j = 0; j < n; ++j) c[i][j] = c[i][j] || b[k][j];
  return c;
}

/// Primitive: some power of the pattern is all-true; by Wielandt it suffices to look at
/// P^((n-1)^2 + 1).
bool primitive_oracle(const Pattern& p) {
  const std::size_t n = p.size();
  Pattern q = p;
  for (std::size_t k = 1; k < (n - 1) * (n - 1) + 1; ++k) q = product(q, p);
  return all_true(q);
}

/// sigma_max(W - J/n) by one-sided Jacobi SVD (a different algorithm from the engine's BDCSVD
/// and symmetric QR), on J formed explicitly.
double rho_oracle(const Eigen::MatrixXd& W) {
  const auto n = W.rows();
  const Eigen::MatrixXd B = W - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(B).singularValues()(0);
}

struct Flags {
  bool nonnegative, row, column, symmetric, connected, strong, primitive, gram;
};

Flags flags_oracle(const Eigen::MatrixXd& W) {
  const auto n = W.rows();
  Flags f{};
  f.nonnegative = (W.array() >= 0).all();
  f.row = f.column = f.symmetric = true;
  for (Eigen::Index i = 0; i < n; ++i) {
    // The definitions with the documented tolerances (tol::unit_sum, tol::symmetric_pair).
    const auto k_row = static_cast<std::size_t>((W.row(i).array() != 0).count());
    const auto k_col = static_cast<std::size_t>((W.col(i).array() != 0).count());
    f.row = f.row && std::abs(W.row(i).sum() - 1) <= tol::unit_sum(k_row, W.row(i).cwiseAbs().sum());
    f.column = f.column && std::abs(W.col(i).sum() - 1) <= tol::unit_sum(k_col, W.col(i).cwiseAbs().sum());
    for (Eigen::Index j = 0; j < n; ++j)
      f.symmetric = f.symmetric && std::abs(W(i, j) - W(j, i)) <= tol::symmetric_pair(W(i, j), W(j, i));
  }
  const Pattern p = pattern(W);
  const auto un = static_cast<std::size_t>(n);
  Pattern u(un, std::vector<bool>(un));
  for (std::size_t i = 0; i < un; ++i)
    for (std::size_t j = 0; j < un; ++j) u[i][j] = p[i][j] || p[j][i];
  f.connected = all_true(closure(u));
  f.strong = all_true(closure(p));
  f.primitive = f.strong && primitive_oracle(p);
  Pattern pt(un, std::vector<bool>(un));
  for (std::size_t i = 0; i < un; ++i)
    for (std::size_t j = 0; j < un; ++j) pt[i][j] = p[j][i];
  f.gram = all_true(closure(product(pt, p)));  // pattern of W^T W (exact for W >= 0)
  return f;
}

/// The dense engine's bound for this W (solver + forming W - J/n), as spectral_analysis uses it.
double dense_tol(const Eigen::MatrixXd& W) {
  const auto n = W.rows();
  const double f = (W.array() - 1.0 / static_cast<double>(n)).matrix().norm();
  return tol::dense_spectral(static_cast<std::size_t>(n), f) + kU * (f + 1);
}

// ------------------------------------------------------------------------------------------
// Properties.

RC_GTEST_PROP(GraphProperties, EveryFlagMatchesItsDefinition, ()) {
  const Case c = *gen_any_matrix();
  const SparseMatrix W = to_sparse(c.W);
  const StructureReport s = check_structure(W, c.graph ? &*c.graph : nullptr);
  const Flags f = flags_oracle(c.W);
  RC_ASSERT(s.nonnegative == f.nonnegative);
  RC_ASSERT(s.row_stochastic == f.row);
  RC_ASSERT(s.column_stochastic == f.column);
  RC_ASSERT(s.doubly_stochastic == (f.row && f.column));
  RC_ASSERT(s.symmetric == f.symmetric);
  RC_ASSERT(s.connected == f.connected);
  RC_ASSERT(s.strongly_connected == f.strong);
  RC_ASSERT(s.primitive == f.primitive);
  if (f.nonnegative) RC_ASSERT(s.gram_irreducible == f.gram);  // the pattern is W^T W's only for W >= 0
  if (c.graph) {
    bool inside = true;
    for (Eigen::Index i = 0; i < c.W.rows(); ++i)
      for (Eigen::Index j = 0; j < c.W.cols(); ++j)
        if (i != j && c.W(i, j) != 0 && !c.graph->has_edge(static_cast<int>(i), static_cast<int>(j))) inside = false;
    RC_ASSERT(s.support_in_graph == std::optional<bool>(inside));
    RC_CLASSIFY(inside, "support in graph");
  }
  RC_CLASSIFY(f.nonnegative, "nonnegative");
  RC_CLASSIFY(f.row && f.column, "doubly stochastic");
  RC_CLASSIFY(f.symmetric, "symmetric");
  RC_CLASSIFY(f.connected, "connected");
  RC_CLASSIFY(f.primitive, "primitive");
}

RC_GTEST_PROP(GraphProperties, DenseRhoMatchesAnIndependentSvd, ()) {
  const Case c = *gen_any_matrix();
  const SpectralReport r = spectral_analysis(to_sparse(c.W), {.engine = Engine::Dense});
  const double want = rho_oracle(c.W);
  // Both sides are backward stable for the same B: each within dense_tol of the exact rho.
  RC_ASSERT(std::abs(r.rho.value - want) <= 2 * dense_tol(c.W));
  RC_ASSERT(r.rho_lower <= want + dense_tol(c.W));
  RC_ASSERT(r.rho_upper >= want - dense_tol(c.W));
  // 1 - rho^2 as reported.
  RC_ASSERT(r.one_minus_rho_squared == (1 - r.rho.value) * (1 + r.rho.value));
  // For symmetric W, W - J/n is normal: spectral radius = spectral norm (same dense solve).
  if (check_structure(to_sparse(c.W)).exactly_symmetric) RC_ASSERT(r.spectral_radius->value == r.rho.value);
}

RC_GTEST_PROP(GraphProperties, ConsensusSchemesOnConnectedGraphsSatisfyAssumptionSixWithRhoBelowOne, ()) {
  const Graph g = *gen_graph(12, true);
  const WeightScheme s = *rc::gen::elementOf(
      std::vector<WeightScheme>{WeightScheme::Metropolis, WeightScheme::LazyMetropolis, WeightScheme::MaxDegree});
  const SparseMatrix W = mixing_matrix(g, s);
  const Analysis a = analyze(W, &g, {.spectral = {.engine = Engine::Dense}});
  RC_ASSERT(a.structure.doubly_stochastic);
  RC_ASSERT(a.structure.symmetric);
  RC_ASSERT(a.structure.nonnegative);
  RC_ASSERT(a.structure.positive_diagonal);
  RC_ASSERT(a.structure.support_in_graph == std::optional<bool>(true));
  RC_ASSERT(a.structure.connected);
  RC_ASSERT(a.structure.primitive);  // positive diagonal + connected
  RC_ASSERT(a.rho_below_one == std::optional<bool>(true));
  RC_ASSERT(a.spectral.rho_upper < 1.0);  // numerically too, not just structurally (n <= 12)
  RC_ASSERT(a.contraction.within_rho);
}

RC_GTEST_PROP(GraphProperties, DoublyStochasticNonnegativeRhoBelowOneIffGramIrreducible, ()) {
  const Case c = *gen_any_matrix();
  const SparseMatrix W = to_sparse(c.W);
  const StructureReport s = check_structure(W);
  RC_PRE(s.doubly_stochastic && s.nonnegative);
  const double rho = rho_oracle(c.W);
  const double t = dense_tol(c.W);
  // B^T B = W^T W - J/n; W^T W is symmetric, stochastic and PSD: eigenvalue 1 has the
  // multiplicity of its classes. Reducible => rho = 1 (to rounding); irreducible => rho < 1,
  // by at least the rounding (the generated entries are multiples of 1/48 or 1/(d+1) with
  // n <= 12, whose gaps are far above it).
  if (s.gram_irreducible)
    RC_ASSERT(rho < 1 - t);
  else
    RC_ASSERT(std::abs(rho - 1) <= t);
  RC_CLASSIFY(s.gram_irreducible, "W^T W irreducible");
}

RC_GTEST_PROP(GraphProperties, RowStochasticWContractsByRho, ()) {
  const Case c = *gen_any_matrix();
  const SparseMatrix W = to_sparse(c.W);
  RC_PRE(check_structure(W).row_stochastic);
  // W 1 = 1 => W x - mean(x) 1 = (W - J/n)(x - mean(x) 1): each step contracts by <= rho.
  const Analysis a = analyze(W, nullptr, {.spectral = {.engine = Engine::Dense}});
  RC_ASSERT(a.contraction.within_rho);
}

RC_GTEST_PROP(GraphProperties, SymmetricRowStochasticSlemEqualsSpectralRadius, ()) {
  const Case c = *gen_any_matrix();
  const SparseMatrix W = to_sparse(c.W);
  const StructureReport s = check_structure(W);
  RC_PRE(s.row_stochastic && s.exactly_symmetric && s.nonnegative && c.W.rows() >= 2);
  // spec(W - J/n) = spec(W) with one 1 replaced by 0 (W 1 = 1), and 1 is W's largest modulus
  // (Perron, W >= 0), so the second modulus of W is the largest of W - J/n. Both symmetric: each
  // eigenvalue list is within its Weyl bound, and the row-sum defect ||W 1 - 1||/sqrt(n) more.
  // (Signed W break it: I - (3/4) L on a 3-path has eigenvalues 1, 1/4, -5/4, SLEM 1, radius 5/4.)
  const SpectralReport r = spectral_analysis(W, {.engine = Engine::Dense});
  const double tw = tol::dense_spectral(static_cast<std::size_t>(c.W.rows()), c.W.norm());
  RC_ASSERT(std::abs(r.slem->value - r.spectral_radius->value) <= dense_tol(c.W) + tw + s.row_error_norm);
}

RC_GTEST_PROP(GraphProperties, SparseEngineAgreesWithDense, ()) {
  const Graph g = *gen_graph(12, true, 3);  // Lanczos needs n >= 3 (below, the engine is dense)
  const WeightScheme s = *gen_scheme(true);
  const SparseMatrix W = mixing_matrix(g, s);
  const SpectralReport d = spectral_analysis(W, {.engine = Engine::Dense});
  const SpectralReport sp = spectral_analysis(W, {.engine = Engine::Sparse, .compute_extras = false});
  // ncv = min(n, 30) = n: the Krylov space is the whole space, so Lanczos is exact here --
  // unless W - J/n vanishes to rounding (W = J/n on a complete graph), reported as a norm bound.
  RC_ASSERT(sp.rho.status == SolveStatus::Converged || sp.rho.status == SolveStatus::Direct);
  RC_ASSERT(std::abs(sp.rho.value - d.rho.value) <= *sp.rho.error_bound + *d.rho.error_bound);
  RC_ASSERT(sp.rho_lower <= d.rho.value + *d.rho.error_bound);
  RC_ASSERT(sp.rho_upper >= d.rho.value - *d.rho.error_bound);
  RC_CLASSIFY(s == WeightScheme::Uniform && !check_structure(W).symmetric, "non-symmetric");
}

RC_GTEST_PROP(GraphProperties, UniformWeightsAreColumnStochasticIffRegular, ()) {
  const Graph g = *gen_graph(12, true);
  const StructureReport s = check_structure(mixing_matrix(g, WeightScheme::Uniform));
  RC_ASSERT(s.row_stochastic);
  // Connected: the stationary law of W = (D + I)^{-1}(A + I) is proportional to d + 1, uniform
  // iff the graph is regular; and W_ij = W_ji iff d_i = d_j on every edge.
  const bool regular = g.min_degree() == g.max_degree();
  RC_ASSERT(s.column_stochastic == regular);
  RC_ASSERT(s.symmetric == regular);
  RC_CLASSIFY(regular, "regular");
}

// The generator covers every flag both ways (a deterministic sample, not a property: the
// properties above would still pass if a generator silently stopped producing one side).
TEST(GraphProperties, GeneratorShowsEveryFlagTrueAndFalse) {
  std::map<std::string, std::set<bool>> seen;
  rc::Random random(20240601);
  for (int k = 0; k < 600; ++k) {
    const Case c = gen_any_matrix()(random.split(), 50).value();
    const SparseMatrix W = to_sparse(c.W);
    const StructureReport s = check_structure(W, c.graph ? &*c.graph : nullptr);
    const Analysis a = analyze(W, c.graph ? &*c.graph : nullptr, {.spectral = {.engine = Engine::Dense}});
    seen["nonnegative"].insert(s.nonnegative);
    seen["row_stochastic"].insert(s.row_stochastic);
    seen["column_stochastic"].insert(s.column_stochastic);
    seen["doubly_stochastic"].insert(s.doubly_stochastic);
    seen["symmetric"].insert(s.symmetric);
    if (s.support_in_graph) seen["support_in_graph"].insert(*s.support_in_graph);
    seen["connected"].insert(s.connected);
    seen["strongly_connected"].insert(s.strongly_connected);
    seen["primitive"].insert(s.primitive);
    seen["gram_irreducible"].insert(s.gram_irreducible);
    seen["positive_diagonal"].insert(s.positive_diagonal);
    if (a.rho_below_one) seen["rho_below_one"].insert(*a.rho_below_one);
    seen["within_rho"].insert(a.contraction.within_rho);
    seen["rho == spectral radius"].insert(std::abs(a.spectral.rho.value - a.spectral.spectral_radius->value) <=
                                          2 * dense_tol(c.W));
  }
  for (const auto& [flag, values] : seen) EXPECT_EQ(values.size(), 2u) << flag << " seen only as " << *values.begin();
  EXPECT_EQ(seen.size(), 14u);
}

}  // namespace
}  // namespace mdnpg::graph

// Weight schemes (lib/include/mdnpg/core/graph/weights.hpp) against their definitions, and the
// paper's three topologies against the released code's matrices
// (tests/data/reference/connectivity_n5_*.json), entry for entry.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/core/graph.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/common.hpp"

namespace mdnpg::graph {
namespace {

const std::string kRef = MDNPG_REFERENCE_DATA_DIR;
using test::kU;

TEST(GraphWeights, MetropolisMatchesItsDefinition) {
  const Graph g = star_graph(5);  // centre degree 4, leaves degree 1
  const Eigen::MatrixXd W = to_dense(mixing_matrix(g, WeightScheme::Metropolis));
  EXPECT_EQ(W(0, 1), 1.0 / 5.0);  // 1 / (1 + max(4, 1)): one correctly rounded division
  EXPECT_EQ(W(1, 2), 0.0);        // not an edge
  // Diagonal = 1 - sum of four 1/5's: within the rounding of that sum, 4 u (<= tol::unit_sum).
  EXPECT_NEAR(W(0, 0), 1.0 / 5.0, 4 * kU);
  EXPECT_NEAR(W(1, 1), 4.0 / 5.0, 2 * kU);  // 1 - 1/5, one subtraction
}

TEST(GraphWeights, MaxDegreeUniformLazyAndBestConstantMatchTheirDefinitions) {
  const Graph g = path_graph(4);  // degrees 1 2 2 1, d_max = 2
  const Eigen::MatrixXd M = to_dense(mixing_matrix(g, WeightScheme::MaxDegree));
  EXPECT_EQ(M(0, 1), 1.0 / 3.0);
  EXPECT_EQ(M(0, 0), 2.0 / 3.0);  // (d_max + 1 - d_i) / (d_max + 1), one division
  EXPECT_EQ(M(1, 1), 1.0 / 3.0);

  const Eigen::MatrixXd U = to_dense(mixing_matrix(g, WeightScheme::Uniform));
  EXPECT_EQ(U(0, 0), 0.5);  // 1 / (d_0 + 1)
  EXPECT_EQ(U(0, 1), 0.5);
  EXPECT_EQ(U(1, 0), 1.0 / 3.0);  // row 1 has degree 2: not symmetric
  EXPECT_EQ(U(1, 1), 1.0 / 3.0);

  const Eigen::MatrixXd L = to_dense(mixing_matrix(g, WeightScheme::LazyMetropolis));
  const Eigen::MatrixXd H = to_dense(mixing_matrix(g, WeightScheme::Metropolis));
  // (I + W_MH)/2 entrywise: off-diagonal 0.5/(1+max) is exact halving; the diagonal is
  // 1 - (sum of halves), within 4 u of (1 + W_MH_ii)/2.
  EXPECT_LE(((L - 0.5 * (Eigen::MatrixXd::Identity(4, 4) + H)).cwiseAbs().maxCoeff()), 4 * kU);

  // Best constant on a path of 4: L eigenvalues 2 - 2 cos(pi k / 4), so lambda_1 = 2 + sqrt 2,
  // lambda_3 = 2 - sqrt 2 and alpha = 2 / 4 = 1/2.
  const BestConstantWeights b = best_constant_weights(g);
  // Dense symmetric eigenvalues of L (||L||_F = sqrt(16) = 4): tol::dense_spectral(4, 4).
  const double te = tol::dense_spectral(4, 4.0);
  EXPECT_NEAR(b.lambda_max, 2 + std::sqrt(2.0), te + 2 * kU);
  EXPECT_NEAR(b.lambda_second, 2 - std::sqrt(2.0), te + 2 * kU);
  EXPECT_NEAR(b.alpha, 0.5, te);  // alpha = 2 / (l1 + l3): relative error <= te/4, alpha ~ 1/2
  const Eigen::MatrixXd B = to_dense(mixing_matrix(g, WeightScheme::BestConstant));
  EXPECT_EQ(B(0, 1), b.alpha);
  EXPECT_EQ(B(1, 1), 1.0 - 2 * b.alpha);
}

TEST(GraphWeights, BestConstantNeedsAConnectedGraphAndLimitedSize) {
  const std::vector<std::pair<int, int>> e = {{0, 1}};
  EXPECT_THROW(best_constant_weights(Graph::from_edges(3, e)), InvalidInput);
  EXPECT_THROW(best_constant_weights(ring_graph(kBestConstantLimit + 1)), InvalidInput);
  EXPECT_EQ(to_dense(mixing_matrix(complete_graph(1), WeightScheme::BestConstant))(0, 0), 1.0);
}

TEST(GraphWeights, SchemeNamesRoundTripAndPaperIsMaxDegree) {
  for (const auto& name : weight_scheme_names()) {
    const WeightScheme s = parse_weight_scheme(name);
    if (name != "paper") {
      EXPECT_EQ(scheme_name(s), name);
    }
  }
  EXPECT_EQ(parse_weight_scheme("paper"), WeightScheme::MaxDegree);
  EXPECT_THROW(parse_weight_scheme("metropolis-hastings"), InvalidInput);
}

/// The released code's files, read through the library's own reader.
Eigen::MatrixXd reference_pi(const std::string& which) {
  return to_dense(read_matrix_file(kRef + "/connectivity_n5_" + which + ".json").W);
}

TEST(GraphWeights, PaperTopologiesReproduceTheReleasedMatricesExactly) {
  struct Case {
    const char* topology;
    const char* file;
  };
  for (const Case c :
       {Case{"paper-dense", "dense"}, Case{"paper-ring", "ring"}, Case{"paper-bipartite", "bipartite"}}) {
    SCOPED_TRACE(c.topology);
    const Topology t = make_topology({.name = c.topology});
    const Eigen::MatrixXd W = to_dense(mixing_matrix(t.graph, parse_weight_scheme(*t.fixed_scheme)));
    // Bit-identical: 0.2 = 1/5, 0.3333333333333333 = fl(1/3), 0.5 = 2/4, 0.25 = 1/4 are each one
    // correctly rounded division, as the released files' decimals are.
    EXPECT_EQ(W, reference_pi(c.file));
    // And the file's connectivity is exactly the topology's graph.
    const MatrixFile f = read_matrix_file(kRef + "/connectivity_n5_" + std::string(c.file) + ".json");
    ASSERT_TRUE(f.graph.has_value());
    EXPECT_EQ(f.graph->edges(), t.graph.edges());
  }
  // The same three matrices as plain topologies with the scheme of the README's description:
  // (I + A)/3 is `uniform` on the ring; the bipartite rule is max-degree on K_{3,2}.
  EXPECT_EQ(to_dense(mixing_matrix(ring_graph(5), WeightScheme::Uniform)), reference_pi("ring"));
  EXPECT_EQ(to_dense(mixing_matrix(complete_bipartite_graph(3, 2), WeightScheme::MaxDegree)),
            reference_pi("bipartite"));
  EXPECT_EQ(to_dense(mixing_matrix(complete_graph(5), WeightScheme::MaxDegree)), reference_pi("dense"));
}

TEST(GraphWeights, BipartiteGeneralisationKeepsTheReleasedRule) {
  // K_{ceil(n/2), floor(n/2)} with 1/(d_max + 1) on every edge: for n = 7, K_{4,3}, d_max = 4,
  // edge weight 1/5; the first part keeps 1 - 3/5, the second 1 - 4/5.
  const Topology t = make_topology({.name = "paper-bipartite", .num_agents = 7});
  const Eigen::MatrixXd W = to_dense(mixing_matrix(t.graph, WeightScheme::MaxDegree));
  EXPECT_EQ(W(0, 4), 0.2);
  EXPECT_EQ(W(0, 0), 0.4);  // (5 - 3) / 5
  EXPECT_EQ(W(4, 4), 0.2);  // (5 - 4) / 5
  EXPECT_EQ(W(0, 1), 0.0);
}

}  // namespace
}  // namespace mdnpg::graph

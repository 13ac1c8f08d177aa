// Files of the graph module (lib/include/mdnpg/core/graph/io.hpp): the three W layouts, their
// errors (named file, field, index, value, constraint), edge lists, and round trips.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "mdnpg/core/graph.hpp"
#include "mdnpg/tabular/error.hpp"

namespace mdnpg::graph {
namespace {

using json = nlohmann::json;

/// A temporary file removed at scope exit.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& text, const std::string& name) {
    path = ::testing::TempDir() + "/graph_io_" + name;
    std::ofstream(path) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
};

InvalidInput parse_error(const json& doc) {
  try {
    (void)parse_matrix_json(doc, "doc.json");
  } catch (const InvalidInput& e) {
    return e;
  }
  ADD_FAILURE() << "expected InvalidInput for " << doc.dump();
  return InvalidInput("", "");
}

TEST(GraphIo, DenseLayoutReadsAndValidates) {
  const MatrixFile f = parse_matrix_json(json::parse(R"({"W": [[0.5, 0.5], [0.5, 0.5]]})"), "doc.json");
  EXPECT_EQ(f.format, "dense");
  EXPECT_EQ(f.W.rows(), 2);
  EXPECT_TRUE(f.validation.nonnegative);
  EXPECT_FALSE(f.graph.has_value());

  const InvalidInput ns = parse_error(json::parse(R"({"W": [[1, 0, 0], [0, 1, 0]]})"));
  EXPECT_EQ(ns.source(), "doc.json");
  EXPECT_EQ(ns.field(), "W");
  EXPECT_EQ(ns.value(), "2 x 3 (rows x columns)");
  EXPECT_EQ(ns.constraint(), "a square n x n matrix");

  const InvalidInput rag = parse_error(json::parse(R"({"W": [[1, 0], [0]]})"));
  EXPECT_EQ(rag.field(), "W[1]");

  const InvalidInput nan = parse_error(json::parse(R"({"W": [[1, 0], [null, 1]]})"));
  EXPECT_EQ(nan.index(), "[1][0]");
  EXPECT_EQ(nan.value(), "null");

  const InvalidInput str = parse_error(json::parse(R"({"W": [[1, "NaN"], [0, 1]]})"));
  EXPECT_EQ(str.index(), "[0][1]");

  const MatrixFile neg = parse_matrix_json(json::parse(R"({"W": [[1.5, -0.5], [-0.5, 1.5]]})"), "doc.json");
  EXPECT_FALSE(neg.validation.nonnegative);  // read; the caller decides (require_valid)
  EXPECT_THROW(require_valid(neg.validation, "doc.json", false), InvalidInput);
  EXPECT_NO_THROW(require_valid(neg.validation, "doc.json", true));
  try {
    require_valid(neg.validation, "doc.json", false);
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.index(), "[0][1]");
    EXPECT_EQ(e.value(), "-0.5");
  }

  EXPECT_THROW(parse_matrix_json(json::parse(R"({"W": [[1]], "W_sparse": []})"), "d"), InvalidInput);
  EXPECT_THROW(parse_matrix_json(json::parse(R"([[1]])"), "d"), InvalidInput);
  EXPECT_THROW(parse_matrix_json(json::parse(R"({"W": [[1]], "num_agents": 2})"), "d"), InvalidInput);
}

TEST(GraphIo, ValidateMatrixReportsSquareFiniteAndSignBothWays) {
  Eigen::MatrixXd ok = Eigen::MatrixXd::Identity(3, 3);
  MatrixValidation v = validate_matrix(ok);
  EXPECT_TRUE(v.square && v.finite && v.nonnegative);
  EXPECT_FALSE(v.first_violation.has_value());

  v = validate_matrix(Eigen::MatrixXd::Zero(2, 3));
  EXPECT_FALSE(v.square);

  ok(1, 2) = std::numeric_limits<double>::quiet_NaN();
  ok(2, 0) = -1;
  v = validate_matrix(ok);
  EXPECT_FALSE(v.finite);
  EXPECT_FALSE(v.nonnegative);
  ASSERT_TRUE(v.first_violation.has_value());
  EXPECT_EQ(v.first_violation->index, "[1][2]");
  EXPECT_EQ(v.first_violation->value, "NaN");
  EXPECT_EQ(v.first_negative->index, "[2][0]");
}

TEST(GraphIo, SparseLayout) {
  const MatrixFile f =
      parse_matrix_json(json::parse(R"({"num_agents": 3, "W_sparse": [[0,0,1],[1,2,1],[2,1,1]]})"), "s");
  EXPECT_EQ(f.format, "sparse");
  EXPECT_EQ(f.W.nonZeros(), 3);
  EXPECT_EQ(f.W.coeff(1, 2), 1.0);
  EXPECT_TRUE(f.validation.nonnegative);
  // An explicit zero weight is nonnegative (mutation 25b266bc flagged w <= 0): accepted, not stored.
  const MatrixFile z =
      parse_matrix_json(json::parse(R"({"num_agents": 2, "W_sparse": [[0,0,1],[0,1,0],[1,1,1]]})"), "z");
  EXPECT_TRUE(z.validation.nonnegative);
  EXPECT_FALSE(z.validation.first_negative.has_value());
  EXPECT_EQ(z.W.nonZeros(), 2);
  const MatrixFile neg =
      parse_matrix_json(json::parse(R"({"num_agents": 2, "W_sparse": [[0,0,1.5],[0,1,-0.5],[1,1,1]]})"), "n");
  EXPECT_FALSE(neg.validation.nonnegative);  // the control: a negative weight is flagged
  EXPECT_EQ(parse_error(json::parse(R"({"num_agents": 2, "W_sparse": [[0,0,1],[0,0,1]]})")).constraint(),
            "each (i, j) at most once");
  EXPECT_EQ(parse_error(json::parse(R"({"num_agents": 2, "W_sparse": [[0,2,1]]})")).index(), "[0]");
  EXPECT_EQ(parse_error(json::parse(R"({"W_sparse": [[0,0,1]]})")).field(), "num_agents");
}

TEST(GraphIo, ConnectivityLayout) {
  const std::string doc = R"({"graph_type": "Ring", "num_agents": 3,
      "connectivity": [[1,1,0],[1,1,1],[0,1,1]], "pi": [[0.5,0.5,0],[0.5,0,0.5],[0,0.5,0.5]]})";
  const MatrixFile f = parse_matrix_json(json::parse(doc), "c");
  EXPECT_EQ(f.format, "connectivity");
  EXPECT_EQ(f.graph_type, "Ring");
  ASSERT_TRUE(f.graph.has_value());
  EXPECT_EQ(f.graph->num_edges(), 2);  // the diagonal of "connectivity" is not an edge
  EXPECT_EQ(parse_error(json::parse(R"({"connectivity": [[1,1],[0,1]], "pi": [[1,0],[0,1]]})")).index(), "[0][1]");
  EXPECT_EQ(parse_error(json::parse(R"({"connectivity": [[1,2],[2,1]], "pi": [[1,0],[0,1]]})")).value(), "2");
  EXPECT_EQ(parse_error(json::parse(R"({"connectivity": [[1]], "pi": [[1,0],[0,1]]})")).field(), "pi");
  EXPECT_EQ(parse_error(json::parse(R"({"connectivity": [[1]]})")).field(), "pi");
  EXPECT_EQ(parse_error(json::parse(R"({"connectivity": [[1]], "pi": [[1]], "num_agents": 5})")).field(), "num_agents");
}

TEST(GraphIo, FileErrorsNameTheFile) {
  const TempFile bad("{\"W\": [[NaN]]}", "nan.json");
  try {
    (void)read_matrix_file(bad.path);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.source(), bad.path);
    EXPECT_NE(std::string(e.what()).find("NaN and Infinity are not JSON numbers"), std::string::npos) << e.what();
  }
  const TempFile big("{\"W\": [[1e999]]}", "big.json");
  try {
    (void)read_matrix_file(big.path);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.source(), big.path);
    EXPECT_EQ(e.constraint(), "a finite number (a weight must be finite)");
  }
  const TempFile neg("{\"W\": [[1, 0], [0, 1], [1]]}", "ragged.json");
  try {
    (void)read_matrix_file(neg.path);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.source(), neg.path);  // re-attributed from the parser to the file
  }
  EXPECT_THROW(read_matrix_file("/nonexistent/w.json"), InvalidInput);
}

TEST(GraphIo, EdgeLists) {
  const TempFile f("# a path\n0 1\n1 2  # middle\n\n2 3\n", "path.edges");
  const Graph g = read_edge_list(f.path);
  EXPECT_EQ(g.num_vertices(), 4);
  EXPECT_EQ(g.num_edges(), 3);
  EXPECT_EQ(read_edge_list(f.path, 6).num_vertices(), 6);  // isolated agents 4, 5
  EXPECT_THROW(read_edge_list(f.path, 3), InvalidInput);   // end 3 >= n = 3
  const TempFile bad("0 1\n1 x\n", "bad.edges");
  try {
    (void)read_edge_list(bad.path);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.index(), "[2]");  // line 2
  }
  const TempFile three("0 1 2\n", "three.edges");
  EXPECT_THROW(read_edge_list(three.path), InvalidInput);
  const TempFile empty("# nothing\n", "empty.edges");
  EXPECT_THROW(read_edge_list(empty.path), InvalidInput);
}

TEST(GraphIo, MatrixJsonRoundTripsInBothLayouts) {
  const SparseMatrix W = mixing_matrix(ring_graph(7), WeightScheme::Metropolis);
  const json dense = matrix_to_json(W, 10);
  ASSERT_TRUE(dense.contains("W"));
  const json sp = matrix_to_json(W, 5);  // n = 7 > 5: sparse layout
  ASSERT_TRUE(sp.contains("W_sparse"));
  // Doubles are written to round-trip, so the matrices come back bit for bit.
  EXPECT_EQ(to_dense(parse_matrix_json(json::parse(dense.dump()), "d").W), to_dense(W));
  EXPECT_EQ(to_dense(parse_matrix_json(json::parse(sp.dump()), "s").W), to_dense(W));
}

TEST(GraphIo, AnalysisJsonHasThePinnedKeys) {
  const json j = analysis_to_json(analyze(mixing_matrix(ring_graph(5), WeightScheme::Uniform), nullptr));
  for (const char* k : {"rho", "row_stochastic", "column_stochastic", "doubly_stochastic", "symmetric", "connected"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["support_in_graph"].is_null());
  EXPECT_TRUE(j["rho_explanation"].is_null());
  EXPECT_EQ(j["solver"]["rho"]["status"], "direct");
}

}  // namespace
}  // namespace mdnpg::graph

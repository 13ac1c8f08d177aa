// mdnpg.rho and mdnpg.graph: the named topologies and weight schemes of lib/graph, and the paper's
//   rho = ||W - (1/n) 1 1^T||_2   (eq. `def rho`, Assumption `assumption 6`, NOTATION.md B11)
// by graph::rho_dense, and the full analysis of `mdnpg graph --json` (graph::analyze with the same
// seeds), returned as its JSON text (mdnpg/graph.py parses it into a dict).
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "mdnpg/tabular/detail/index.hpp"
#include "mdnpg/core/graph.hpp"
#include "mdnpg/core/graph/weights.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::python {
namespace {

using namespace mdnpg::graph;
using tabular::detail::uz;

/// W as an Eigen matrix, refused (InvalidInput naming `source`) unless it is a square n x n
/// (n >= 1) array of finite numbers: the checks of a W file (graph::validate_matrix).
Eigen::MatrixXd matrix_of(const NumArray& W, const std::string& source) {
  if (W.ndim() != 2)
    throw InvalidInput(source, "W", "", "an array of shape " + W.shape_text(), "a square n x n matrix");
  if (W.shape[0] < 1 || W.shape[1] < 1)
    throw InvalidInput(source, "W", "", std::to_string(W.shape[0]) + " x " + std::to_string(W.shape[1]), "n >= 1");
  const auto rows = static_cast<Eigen::Index>(W.shape[0]), cols = static_cast<Eigen::Index>(W.shape[1]);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) M(i, j) = W.data[uz(i) * W.shape[1] + uz(j)];
  require_valid(validate_matrix(M), source, /*allow_negative=*/true);
  return M;
}

NumArray dense_array(const SparseMatrix& W) {
  const Eigen::MatrixXd D = to_dense(W);
  const auto n = uz(D.rows());
  std::vector<double> out(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) out[i * n + j] = D(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  return matrix_array(std::move(out), n, n);
}

struct TopologyArgs {
  int rows = 0, cols = 0, left = 0;
  double edge_probability = -1, radius = -1;
  std::uint64_t seed = 0;
  bool connected = false;
  int max_attempts = 100;
};

/// W of a named topology (the graph of `mdnpg graph --topology NAME --agents n`) with a scheme.
NumArray topology(const std::string& name, int n, const std::optional<std::string>& weights, const TopologyArgs& a) {
  if (n < 0) throw InvalidInput("topology()", "n", "", std::to_string(n), "n >= 1");
  TopologySpec spec;
  spec.name = name;
  spec.num_agents = n;
  spec.rows = a.rows;
  spec.cols = a.cols;
  spec.left = a.left;
  spec.edge_probability = a.edge_probability;
  spec.radius = a.radius;
  spec.seed = a.seed;
  spec.random.require_connected = a.connected;
  spec.random.max_attempts = a.max_attempts;
  const Topology t = make_topology(spec);
  std::string scheme = weights.value_or(t.fixed_scheme.value_or("uniform"));
  if (t.fixed_scheme && parse_weight_scheme(scheme, "topology()") != parse_weight_scheme(*t.fixed_scheme))
    throw InvalidInput("topology()", "weights", "", scheme,
                       "the weights of " + name + " (" + *t.fixed_scheme +
                           "; it reproduces the released code) or None; use the plain topology name for other schemes");
  return dense_array(mixing_matrix(t.graph, parse_weight_scheme(scheme, "topology()")));
}

/// `mdnpg graph --matrix W.json --json [--seed s] [--engine e]`: the analysis keys and "W".
std::string analyze_json(const NumArray& Wa, const std::string& engine, std::uint64_t seed, int contraction_steps,
                         double tol) {
  const Eigen::MatrixXd M = matrix_of(Wa, "analyze()");
  AnalysisOptions ao;
  ao.spectral.engine = parse_engine(engine, "analyze()");
  ao.spectral.tolerance = tol;
  ao.spectral.seed = derive_seed(seed, 1);
  ao.seed = derive_seed(seed, 2);
  ao.contraction_steps = contraction_steps;
  const SparseMatrix W = to_sparse(M);
  nlohmann::json j = analysis_to_json(analyze(W, nullptr, ao));
  if (W.rows() <= kDenseLimit) j["W"] = matrix_to_json(W, kDenseLimit)["W"];
  return j.dump();
}

using Guard = py::call_guard<py::gil_scoped_release>;

constexpr const char* kRhoDoc =
    "rho(W) = ||W - (1/n) 1 1^T||_2, the paper's spectral quantity (eq. `def rho`, Assumption\n"
    "`assumption 6`), by a Jacobi SVD of W - J/n (graph::rho_dense, the route of the proof checks).\n"
    "W: a square n x n array of finite numbers (else ValueError). rho < 1 is what the consensus and\n"
    "tracking lemmas need; for a doubly stochastic W it is the second singular value of W.";

}  // namespace

void register_graph(py::module_& m) {
  m.def(
      "rho", [](const NumArray& W) { return rho_dense(matrix_of(W, "rho()")); }, py::arg("W"), Guard(), kRhoDoc);
  py::module_ g = m.def_submodule("graph", "Communication graphs, mixing matrices W and rho (lib/graph).");
  g.def(
      "rho", [](const NumArray& W) { return rho_dense(matrix_of(W, "rho()")); }, py::arg("W"), Guard(), kRhoDoc);
  g.def(
      "topology",
      [](const std::string& name, int n, const std::optional<std::string>& weights, int rows, int cols, int left,
         double p, double radius, std::uint64_t seed, bool connected, int max_attempts) {
        return topology(name, n, weights, TopologyArgs{rows, cols, left, p, radius, seed, connected, max_attempts});
      },
      py::arg("name"), py::arg("n") = 0, py::arg("weights") = py::none(), py::kw_only(), py::arg("rows") = 0,
      py::arg("cols") = 0, py::arg("left") = 0, py::arg("edge_probability") = -1.0, py::arg("radius") = -1.0,
      py::arg("seed") = 0, py::arg("connected") = false, py::arg("max_attempts") = 100, Guard(),
      "The mixing matrix W (numpy, n x n) of a named topology on n agents (the graph of\n"
      "`mdnpg graph --topology NAME --agents n`; names: topology_names()) with a weight scheme\n"
      "(weight_schemes()): None means 'uniform', W_ij = 1/(d_i + 1) on the closed neighbourhood N(i)\n"
      "(the paper's ring W = (I + A)/3), except for the paper-* topologies, whose default is the\n"
      "released code's scheme (max-degree). rows/cols (grid, torus), left (bipartite),\n"
      "edge_probability (erdos-renyi), radius (random-geometric), seed, connected (resample until\n"
      "connected, at most max_attempts) as in `mdnpg graph`.");
  g.def(
      "mixing_matrix",
      [](int n, const std::vector<std::pair<int, int>>& edges, const std::string& weights) {
        return dense_array(mixing_matrix(Graph::from_edges(n, edges, "mixing_matrix()"),
                                         parse_weight_scheme(weights, "mixing_matrix()")));
      },
      py::arg("n"), py::arg("edges"), py::arg("weights") = "metropolis", Guard(),
      "The mixing matrix W (numpy, n x n) of the graph on n agents with these undirected edges\n"
      "(pairs (i, j), 0-based; repeats and self-loops ignored) under a weight scheme\n"
      "(weight_schemes(); default 'metropolis': symmetric and doubly stochastic on any graph).");
  g.def("topology_names", &topology_names, "The names topology() accepts.");
  g.def("weight_schemes", &weight_scheme_names, "The weight schemes topology() accepts.");
  g.def("_analyze_json", &analyze_json, py::arg("W"), py::arg("engine") = "auto", py::arg("seed") = 0,
        py::arg("contraction_steps") = 50, py::arg("tol") = 1e-10, Guard(),
        "The analysis of W as the JSON text of `mdnpg graph --matrix W.json --json` (see graph.analyze).");
}

}  // namespace mdnpg::python

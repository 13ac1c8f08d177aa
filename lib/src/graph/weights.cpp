// Weight schemes (weights.hpp).
#include "mdnpg/core/graph/weights.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/memory.hpp"

namespace mdnpg::graph {

const std::vector<std::string>& weight_scheme_names() {
  static const std::vector<std::string> names = {"metropolis", "lazy-metropolis", "max-degree",
                                                 "uniform",    "best-constant",   "paper"};
  return names;
}

WeightScheme parse_weight_scheme(const std::string& name, const std::string& source) {
  if (name == "metropolis") return WeightScheme::Metropolis;
  if (name == "lazy-metropolis") return WeightScheme::LazyMetropolis;
  if (name == "max-degree" || name == "paper") return WeightScheme::MaxDegree;
  if (name == "uniform") return WeightScheme::Uniform;
  if (name == "best-constant") return WeightScheme::BestConstant;
  std::string all;
  for (const auto& n : weight_scheme_names()) all += (all.empty() ? "" : ", ") + n;
  throw InvalidInput(source, "weights", "", name, "one of " + all + " (paper = max-degree)");
}

std::string scheme_name(WeightScheme s) {
  switch (s) {
    case WeightScheme::Metropolis: return "metropolis";
    case WeightScheme::LazyMetropolis: return "lazy-metropolis";
    case WeightScheme::MaxDegree: return "max-degree";
    case WeightScheme::Uniform: return "uniform";
    case WeightScheme::BestConstant: return "best-constant";
  }
  return "?";
}

BestConstantWeights best_constant_weights(const Graph& g) {
  const int n = g.num_vertices();
  if (n > kBestConstantLimit)
    throw InvalidInput("weights best-constant", "n", "", std::to_string(n),
                       "n <= " + std::to_string(kBestConstantLimit) + " (needs the dense Laplacian spectrum)");
  if (!is_connected(g))
    throw InvalidInput("weights best-constant", "graph", "", "disconnected",
                       "a connected graph (alpha = 2 / (lambda_1 + lambda_{n-1}) needs lambda_{n-1}(L) > 0)");
  BestConstantWeights b;
  if (n == 1) return b;  // W = [1] for any alpha
  require_memory("weights best-constant", 8.0 * n * n, "the dense n^2 Laplacian, n = " + std::to_string(n));
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    L(i, i) = g.degree(i);
    for (int j : g.neighbours(i)) L(i, j) = -1.0;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(L, Eigen::EigenvaluesOnly);
  b.lambda_max = es.eigenvalues()(n - 1);
  b.lambda_second = es.eigenvalues()(1);
  b.alpha = 2.0 / (b.lambda_max + b.lambda_second);
  return b;
}

SparseMatrix mixing_matrix(const Graph& g, WeightScheme scheme) {
  const int n = g.num_vertices();
  const int dmax = g.max_degree();
  const double alpha = scheme == WeightScheme::BestConstant ? best_constant_weights(g).alpha : 0.0;
  SparseMatrix W(n, n);
  W.reserve(Eigen::VectorXi::NullaryExpr(n, [&](Eigen::Index i) { return g.degree(static_cast<int>(i)) + 1; }));
  for (int i = 0; i < n; ++i) {
    const int di = g.degree(i);
    double offsum = 0.0;  // sum of the off-diagonal weights of row i, in neighbour order
    double diag = 0.0;
    const auto off = [&](int j) -> double {
      const int dj = g.degree(j);
      switch (scheme) {
        case WeightScheme::Metropolis: return 1.0 / (1.0 + std::max(di, dj));
        case WeightScheme::LazyMetropolis: return 0.5 / (1.0 + std::max(di, dj));
        case WeightScheme::MaxDegree: return 1.0 / (dmax + 1.0);
        case WeightScheme::Uniform: return 1.0 / (di + 1.0);
        case WeightScheme::BestConstant: return alpha;
      }
      return 0.0;
    };
    for (int j : g.neighbours(i)) offsum += off(j);
    switch (scheme) {
      case WeightScheme::Metropolis: diag = 1.0 - offsum; break;
      case WeightScheme::LazyMetropolis:
        diag = 1.0 - offsum;
        break;  // = (1 + W^MH_ii)/2
      // One correctly rounded division: reproduces the released code's 0.2, 0.5, 0.25 exactly.
      case WeightScheme::MaxDegree: diag = (dmax + 1.0 - di) / (dmax + 1.0); break;
      case WeightScheme::Uniform: diag = 1.0 / (di + 1.0); break;
      case WeightScheme::BestConstant: diag = 1.0 - alpha * di; break;
    }
    bool diag_done = false;
    for (int j : g.neighbours(i)) {
      if (!diag_done && j > i) {
        if (diag != 0.0) W.insert(i, i) = diag;
        diag_done = true;
      }
      W.insert(i, j) = off(j);
    }
    if (!diag_done && diag != 0.0) W.insert(i, i) = diag;
  }
  W.makeCompressed();
  return W;
}

}  // namespace mdnpg::graph

// Consensus contraction and the full analysis with its explanation of rho >= 1 (analysis.hpp).
#include "mdnpg/core/graph/analysis.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "mdnpg/core/graph/tolerance.hpp"
#include "pairwise_sum.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/text.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::graph {
namespace {

using detail::pairwise_sum;

std::string num(double x) { return format_general(x, 6); }

}  // namespace

ContractionReport consensus_contraction(const SparseMatrix& W, const Estimate& rho, int steps, std::uint64_t seed) {
  if (steps < 0) throw InvalidInput("--contraction-steps", "steps", "", std::to_string(steps), ">= 0");
  ContractionReport c;
  const Eigen::Index n = W.rows();
  Rng rng(seed);
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i) x(i) = rng.uniform01();
  int max_row = 0;
  double w_inf = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    int k = 0;
    double a = 0.0;
    for (SparseMatrix::InnerIterator it(W, i); it; ++it, ++k) a += std::abs(it.value());
    max_row = std::max(max_row, k);
    w_inf = std::max(w_inf, a);
  }
  const double floor_rel =
      tol::consensus_residual_error(static_cast<std::size_t>(max_row), w_inf, static_cast<std::size_t>(n)) /
      std::sqrt(tol::kUnitRoundoff);
  double log_sum = 0.0;
  bool zero_ratio = false;  // W x_t at consensus exactly (e.g. W = J/n): the geometric mean is 0
  for (int t = 0; t < steps; ++t) {
    const double xn = x.norm();
    if (!(xn > 0.0) || !std::isfinite(xn)) break;  // W x = 0 (or overflow): nothing left to measure
    x /= xn;                                       // ratios are scale-free; keeps x in range
    const double mean = pairwise_sum(x.data(), n) / static_cast<double>(n);
    const double d = (x.array() - mean).matrix().norm();
    if (!(d > floor_rel)) break;  // at consensus to rounding: further ratios would measure noise
    Eigen::VectorXd y = W * x;
    const double ratio = (y.array() - mean).matrix().norm() / d;
    c.worst_ratio = std::max(c.worst_ratio, ratio);
    if (ratio == 0.0)
      zero_ratio = true;
    else
      log_sum += std::log(ratio);
    ++c.steps;
    x.swap(y);
  }
  c.geometric_mean_ratio = c.steps > 0 && !zero_ratio ? std::exp(log_sum / c.steps) : 0.0;
  c.tolerance = tol::consensus_ratio(c.worst_ratio);
  c.within_rho = c.worst_ratio <= rho.value + rho.error_bound.value_or(0.0) + c.tolerance;
  return c;
}

double rho_dense(const Eigen::MatrixXd& W) {
  const auto n = W.rows();
  const Eigen::MatrixXd Wc = W - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Wc).singularValues()(0);
}

Analysis analyze(const SparseMatrix& W, const Graph* graph, const AnalysisOptions& o) {
  Analysis a;
  a.structure = check_structure(W, graph);
  a.spectral = spectral_analysis(W, o.spectral);
  a.contraction = consensus_contraction(W, a.spectral.rho, o.contraction_steps, o.seed);
  const StructureReport& s = a.structure;
  const SpectralReport& p = a.spectral;
  const bool ds_nonneg = s.nonnegative && s.doubly_stochastic;
  if (ds_nonneg) {
    a.rho_below_one = s.gram_irreducible;  // exact for W >= 0 doubly stochastic (analysis.hpp)
    a.rho_below_one_basis = "structural";
  } else if (p.rho_upper < 1.0) {
    a.rho_below_one = true;
    a.rho_below_one_basis = "numerical";
  } else if (p.rho_lower >= 1.0) {
    a.rho_below_one = false;
    a.rho_below_one_basis = "numerical";
  }
  if (a.rho_below_one == true) return a;

  std::string why;
  const auto add = [&](const std::string& t) { why += (why.empty() ? "" : "; ") + t; };
  if (!s.doubly_stochastic)
    add("W is not doubly stochastic (max |row sum - 1| = " + num(s.max_row_sum_error) +
        ", max |column sum - 1| = " + num(s.max_column_sum_error) +
        "): Assumption `assumption 6` fails and the paper's rho in [0, 1) does not apply");
  if (!s.nonnegative)
    add("W has negative entries (min " + num(s.min_entry) +
        "): Perron-Frobenius does not apply, so rho is decided "
        "numerically only");
  if (ds_nonneg) {
    if (!s.connected) {
      add("the support graph of W is disconnected (" + std::to_string(s.num_components) +
          " components): a centred vector constant on each component is fixed by W, so rho = 1");
    } else if (s.strongly_connected && s.period > 1) {
      add("W is periodic with period " + std::to_string(s.period) +
          " (e.g. a bipartite support with a zero diagonal): W has an eigenvalue e^(2 pi i/" +
          std::to_string(s.period) + ") of modulus 1, so rho = 1; a positive diagonal (lazy weights) removes it");
    } else {
      add("W^T W is reducible (" + std::to_string(s.gram_components) +
          " classes) although the graph is connected: W maps some centred vector isometrically, so rho = "
          "||W - J/n||_2 = 1 even though the spectral radius of W - J/n is " +
          (p.spectral_radius ? num(p.spectral_radius->value) : std::string("not computed")));
    }
  } else if (a.rho_below_one == false) {
    add("rho = " + num(p.rho.value) + " >= 1 (certified lower bound " + num(p.rho_lower) + ")");
  } else {
    add("rho = " + num(p.rho.value) + " is not separated from 1 at this accuracy (bracket [" + num(p.rho_lower) + ", " +
        num(p.rho_upper) + "])");
  }
  a.rho_explanation = why;
  return a;
}

}  // namespace mdnpg::graph

// Private helper of the graph analysis (analysis.cpp, spectral.cpp, circulant.cpp): the pairwise
// sum behind every mean of a vector, whose error bound tol::consensus_residual_error uses.
#pragma once

#include <Eigen/Core>

namespace mdnpg::graph::detail {

/// Pairwise sum of x[0..n) (error <= (log2 n + 1) u sum|x|, see tol::consensus_residual_error).
inline double pairwise_sum(const double* x, Eigen::Index n) {
  if (n <= 64) {
    double s = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) s += x[i];
    return s;
  }
  const Eigen::Index h = n / 2;
  return pairwise_sum(x, h) + pairwise_sum(x + h, n - h);
}

}  // namespace mdnpg::graph::detail

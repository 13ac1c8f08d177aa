// Validation and conversions of W (matrix.hpp).
#include "mdnpg/core/graph/matrix.hpp"

#include <cmath>
#include <vector>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/memory.hpp"

namespace mdnpg::graph {

MatrixValidation validate_matrix(const Eigen::MatrixXd& W) {
  MatrixValidation v;
  if (W.rows() != W.cols()) {
    v.square = false;
    v.first_violation = {"W", "", std::to_string(W.rows()) + " x " + std::to_string(W.cols()), "a square n x n matrix"};
  }
  for (Eigen::Index i = 0; i < W.rows(); ++i)
    for (Eigen::Index j = 0; j < W.cols(); ++j) {
      const double w = W(i, j);
      if (!std::isfinite(w)) {
        if (v.finite && !v.first_violation)
          v.first_violation = {"W", format_index({i, j}), format_value(w), "a finite number"};
        v.finite = false;
      } else if (w < 0) {
        if (v.nonnegative) v.first_negative = {"W", format_index({i, j}), format_value(w), "W_ij >= 0"};
        v.nonnegative = false;
      }
    }
  return v;
}

void require_valid(const MatrixValidation& v, const std::string& source, bool allow_negative) {
  if (v.first_violation) {
    const auto& x = *v.first_violation;
    throw InvalidInput(source, x.field, x.index, x.value, x.constraint);
  }
  if (!allow_negative && v.first_negative) {
    const auto& x = *v.first_negative;
    throw InvalidInput(
        source, x.field, x.index, x.value,
        x.constraint + " (the paper's weights are non-negative; pass --allow-negative to analyse a signed W)");
  }
}

SparseMatrix to_sparse(const Eigen::MatrixXd& W) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < W.rows(); ++i)
    for (Eigen::Index j = 0; j < W.cols(); ++j)
      if (W(i, j) != 0.0) t.emplace_back(static_cast<int>(i), static_cast<int>(j), W(i, j));
  SparseMatrix S(W.rows(), W.cols());
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

Eigen::MatrixXd to_dense(const SparseMatrix& W) {
  require_memory("dense W", 8.0 * static_cast<double>(W.rows()) * static_cast<double>(W.cols()),
                 "n^2 doubles, n = " + std::to_string(W.rows()));
  return Eigen::MatrixXd(W);
}

}  // namespace mdnpg::graph

// The two facts the MPI backend's bit-identity rests on (communicator.hpp, lib/MPI.md):
// agent_block partitions the agents into contiguous blocks, and mix_local_columns computes a
// column's mix from W's row alone, in one summation order, so that a process computing only
// rows [begin, end) gets the bits the one-process run gets. The reference is a long double sum
// by index loops (no Eigen product, no shared code); the negative control is an input on which
// another summation order gives other bits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mdnpg/core/communicator.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/common.hpp"

namespace mdnpg::core {
namespace {

using SparseRows = Eigen::SparseMatrix<double, Eigen::RowMajor>;

TEST(AgentBlock, ContiguousBlocksCoverTheAgentsWithSizesDifferingByAtMostOne) {
  for (int n = 0; n <= 13; ++n)
    for (int k = 1; k <= 6; ++k) {
      int next = 0, smallest = n, largest = 0;
      for (int r = 0; r < k; ++r) {
        const auto b = agent_block(n, k, r);
        EXPECT_EQ(b.begin, next) << "n " << n << " ranks " << k << " rank " << r;
        EXPECT_LE(b.begin, b.end);
        next = b.end;
        smallest = std::min(smallest, b.size());
        largest = std::max(largest, b.size());
      }
      EXPECT_EQ(next, n) << "n " << n << " ranks " << k;
      EXPECT_LE(largest - smallest, 1) << "n " << n << " ranks " << k;
    }
}

TEST(AgentBlock, RejectsARankOutsideTheGroup) {
  EXPECT_THROW(agent_block(5, 2, 2), InvalidInput);
  EXPECT_THROW(agent_block(5, 0, 0), InvalidInput);
  EXPECT_THROW(agent_block(5, 2, -1), InvalidInput);
}

/// A random sparse row-stochastic-like W (n x n, about `per_row` entries a row, the diagonal kept).
SparseRows random_w(int n, int per_row, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, u(gen));
    for (int k = 0; k < per_row; ++k) t.emplace_back(i, static_cast<int>(gen() % static_cast<unsigned>(n)), u(gen));
  }
  SparseRows W(n, n);
  W.setFromTriplets(t.begin(), t.end());  // duplicates summed
  return W;
}

TEST(MixLocalColumns, AgreesWithAnIndependentSumToItsRoundingBound) {
  const int n = 17, d = 6;
  const auto W = random_w(n, 4, 1);
  std::mt19937 gen(2);
  std::normal_distribution<double> z;
  Eigen::MatrixXd X(d, n);
  for (int r = 0; r < d; ++r)
    for (int j = 0; j < n; ++j) X(r, j) = z(gen);
  const Eigen::MatrixXd Y = mix_local_columns(W, X);
  ASSERT_EQ(Y.rows(), d);
  ASSERT_EQ(Y.cols(), n);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < d; ++r) {
      long double ref = 0, mag = 0;
      int terms = 0;
      for (int j = 0; j < n; ++j) {
        const double w = W.coeff(i, j);
        if (w == 0) continue;
        ref += static_cast<long double>(w) * X(r, j);
        mag += std::fabs(static_cast<long double>(w) * X(r, j));
        ++terms;
      }
      // A recursive sum of k products: |error| <= (k + 1) u sum |w x| (Higham, Thm 3.1 / eq. 3.4).
      const double tol = (terms + 1) * test::kU * static_cast<double>(mag);
      EXPECT_NEAR(Y(r, i), static_cast<double>(ref), tol) << "column " << i << " row " << r;
    }
}

TEST(MixLocalColumns, ARowBlockGivesTheFullMixsBitsForItsColumns) {
  const int n = 23, d = 5;
  const auto W = random_w(n, 5, 3);
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  Eigen::MatrixXd X(d, n);
  for (int r = 0; r < d; ++r)
    for (int j = 0; j < n; ++j) X(r, j) = u(gen);
  const Eigen::MatrixXd full = mix_local_columns(W, X);
  InProcessCommunicator comm(W);
  Eigen::MatrixXd Xc = X;
  comm.mix(Xc);
  EXPECT_EQ(Xc, full);  // the in-process backend is this function
  for (int k : {2, 3, 4, 7}) {
    Eigen::MatrixXd assembled(d, n);
    for (int r = 0; r < k; ++r) {
      const auto b = agent_block(n, k, r);
      const SparseRows rows = W.middleRows(b.begin, b.size());
      // Only the columns this block's rows touch are needed: every other column is poisoned.
      Eigen::MatrixXd Xr = Eigen::MatrixXd::Constant(d, n, std::nan(""));
      for (int i = b.begin; i < b.end; ++i)
        for (SparseRows::InnerIterator it(W, i); it; ++it) Xr.col(it.col()) = X.col(it.col());
      assembled.middleCols(b.begin, b.size()) = mix_local_columns(rows, Xr);
    }
    EXPECT_EQ(assembled, full) << k << " blocks";  // bitwise: the MPI backend's invariant
  }
}

TEST(MixLocalColumns, NegativeControlAnotherSummationOrderGivesOtherBits) {
  // Row 0 = (1, 1, 1) on x = (1e16, 1, -1e16): ascending j gives (1e16 + 1) - 1e16 = 0 in
  // double, the descending order (-1e16 + 1) + 1e16 = 0 too, but the order (1e16 - 1e16) + 1 = 1.
  // A backend that grouped its neighbours' terms first (j = 0 and 2, then 1) would differ.
  SparseRows W(1, 3);
  std::vector<Eigen::Triplet<double>> t{{0, 0, 1.0}, {0, 1, 1.0}, {0, 2, 1.0}};
  W.setFromTriplets(t.begin(), t.end());
  Eigen::MatrixXd X(1, 3);
  X << 1e16, 1.0, -1e16;
  const double ascending = mix_local_columns(W, X)(0, 0);
  const double grouped = (X(0, 0) + X(0, 2)) + X(0, 1);
  EXPECT_EQ(ascending, 0.0);
  EXPECT_EQ(grouped, 1.0);
  EXPECT_NE(ascending, grouped);
}

}  // namespace
}  // namespace mdnpg::core

// Test support: small mixing matrices written out by hand (independent of lib/graph).
#pragma once

#include <Eigen/Dense>

namespace mdnpg::test {

/// The paper's ring W = (I + A)/3 on n >= 3 agents (doubly stochastic, symmetric).
inline Eigen::MatrixXd ring_W(int n) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    W(i, i) += 1.0 / 3;
    W(i, (i + 1) % n) += 1.0 / 3;
    W(i, (i + n - 1) % n) += 1.0 / 3;
  }
  return W;
}

}  // namespace mdnpg::test

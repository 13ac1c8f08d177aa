// Private helpers of the algorithms (mdnpg.cpp, baselines.cpp, value_propagation.cpp): agent-stacked
// columns as vectors, the score accumulation, and the per-agent parallel loop. One definition each:
// the release and sanitizer builds compile a library's sources together (CMAKE_UNITY_BUILD).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cstddef>
#include <limits>
#include <thread>
#include <vector>

#include "mdnpg/core/communicator.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::core::detail {

/// The NaN of a record field that does not apply to an algorithm (JSON null).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A non-negative index or size as std::size_t.
inline std::size_t uz(long long i) { return static_cast<std::size_t>(i); }

inline Eigen::VectorXd as_vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

/// out[I(s)] += scale * psi(s, a), the score of the softmax policy on the support I(s) of state s;
/// `buf` is scratch space.
inline void add_score(const tabular::SoftmaxPolicy<double>& p, const double* pi_row, int s, int a, double scale,
                      std::vector<double>& out, std::vector<double>& buf) {
  const auto sup = p.parametrization().support(s);
  buf.resize(sup.size());
  p.local_score(s, a, pi_row, buf.data());
  for (std::size_t j = 0; j < sup.size(); ++j) out[uz(sup[j])] += scale * buf[j];
}

/// Column i of an agent-stacked d x n matrix (agent i's vector).
inline std::vector<double> col(const Eigen::MatrixXd& X, int i) {
  return std::vector<double>(X.col(i).data(), X.col(i).data() + X.rows());
}
inline void set_col(Eigen::MatrixXd& X, int i, const std::vector<double>& v) {
  X.col(i) = Eigen::Map<const Eigen::VectorXd>(v.data(), X.rows());
}

/// f(i) for i = 0..n-1 on up to `threads` threads, agent i always on the same data: each agent
/// owns its column, its RNG stream and its trajectories, so results do not depend on the count.
template <class F>
void parallel_for(int n, int threads, F f) {
  if (threads <= 1 || n <= 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  std::vector<std::thread> pool;
  const int k = std::min(threads, n);
  for (int w = 0; w < k; ++w)
    pool.emplace_back([&, w] {
      for (int i = w; i < n; i += k) f(i);
    });
  for (auto& th : pool) th.join();
}

/// f(i) for the agents i of `agents` (the process's own, Communicator::local_agents()), as above.
template <class F>
void parallel_for(AgentRange agents, int threads, F f) {
  parallel_for(agents.size(), threads, [&](int k) { f(agents.begin + k); });
}

}  // namespace mdnpg::core::detail

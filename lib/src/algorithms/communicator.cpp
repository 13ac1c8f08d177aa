// The summation order of the mixing step and the block partition of agents over processes
// (communicator.hpp): one definition each, shared by the in-process and the MPI backends.
#include "mdnpg/core/communicator.hpp"
#include "mdnpg/core/processes.hpp"

#include <string>

#include "mdnpg/tabular/error.hpp"

namespace mdnpg::core {

const ProcessGroup& one_process() {
  static const ProcessGroup one;
  return one;
}

AgentRange agent_block(int num_agents, int ranks, int rank) {
  if (num_agents < 0 || ranks < 1 || rank < 0 || rank >= ranks)
    throw InvalidInput("communicator", "rank", "", std::to_string(rank) + " of " + std::to_string(ranks),
                       "0 <= rank < ranks, ranks >= 1, num_agents >= 0");
  const auto at = [&](int r) {
    return static_cast<int>(static_cast<long long>(r) * num_agents / ranks);  // floor(r n / ranks)
  };
  return {at(rank), at(rank + 1)};
}

Eigen::MatrixXd mix_local_columns(const Eigen::SparseMatrix<double, Eigen::RowMajor>& W_rows,
                                  const Eigen::MatrixXd& X) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(X.rows(), W_rows.rows());
  for (Eigen::Index i = 0; i < W_rows.outerSize(); ++i)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(W_rows, i); it; ++it)
      out.col(i) += it.value() * X.col(it.col());  // ascending j: the inner indices are sorted
  return out;
}

}  // namespace mdnpg::core

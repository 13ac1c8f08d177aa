// The mixing step of Algorithm `alg: moentum pg` behind an interface, so that the algorithm code
// does not change when agents become processes. Agent-stacked quantities (the paper's theta in
// R^{nd}) are d x n matrices, one agent per column, and (W (x) I_d) X is X W^T.
//
// Agents may be spread over processes (the MPI backend of `mdnpg run` under mpirun, lib/MPI.md):
// each process computes the agents of its `local_agents()` range and keeps d x n matrices whose
// other columns it does not own. `mix` reads only the local columns (and the neighbours' ones it
// is sent) and leaves every column of the result current in every process; `share` does the same
// for a matrix a per-agent step filled (the records need every agent, and every process must
// decide divergence alike). In one process every column is local and `share` does nothing.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

namespace mdnpg::core {

/// The agents [begin, end) one process computes.
struct AgentRange {
  int begin = 0, end = 0;
  int size() const { return end - begin; }
  bool contains(int i) const { return begin <= i && i < end; }
};

/// Agents [begin_r, end_r) of process r of `ranks`: contiguous blocks, sizes differing by at most
/// one (begin_r = floor(r n / ranks)); a process has no agent when ranks > n.
AgentRange agent_block(int num_agents, int ranks, int rank);

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int num_agents() const = 0;
  /// The agents this process computes (all of them in one process).
  virtual AgentRange local_agents() const { return {0, num_agents()}; }
  /// The number of processes the agents are spread over.
  virtual int ranks() const { return 1; }
  /// X <- (W (x) I_d) X, i.e. column i becomes sum_j W_ij X_j, summed in ascending j
  /// (mix_local_columns), from the local columns of every process; every column of the result
  /// current in every process.
  virtual void mix(Eigen::MatrixXd& X) const = 0;
  /// Every column of X (d x n) current in every process, column i from the process owning agent i.
  virtual void share(Eigen::MatrixXd& X) const { (void)X; }
  /// The same for one number per agent.
  virtual void share(std::vector<double>& per_agent) const { (void)per_agent; }
  /// W itself where this process knows it (for exact conditional moments, NOTATION.md B12), else null.
  virtual const Eigen::SparseMatrix<double, Eigen::RowMajor>* mixing_matrix() const { return nullptr; }
};

/// Columns i = rows.begin .. rows.end-1 of (W (x) I_d) X = X W^T: out.col(i - begin) =
/// sum_j W_ij X.col(j) in ascending j, the one summation order of every backend (so a run
/// spread over processes is bit-identical to the run in one). `W_rows` holds rows
/// [begin, end) of W (all n columns).
Eigen::MatrixXd mix_local_columns(const Eigen::SparseMatrix<double, Eigen::RowMajor>& W_rows, const Eigen::MatrixXd& X);

/// All agents in this process; W stored sparsely (the graph's support).
class InProcessCommunicator final : public Communicator {
 public:
  explicit InProcessCommunicator(Eigen::SparseMatrix<double, Eigen::RowMajor> W) : W_(std::move(W)) {}
  explicit InProcessCommunicator(const Eigen::MatrixXd& W) : W_(W.sparseView()) {}
  int num_agents() const override { return static_cast<int>(W_.rows()); }
  void mix(Eigen::MatrixXd& X) const override { X = mix_local_columns(W_, X); }
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& W() const { return W_; }
  const Eigen::SparseMatrix<double, Eigen::RowMajor>* mixing_matrix() const override { return &W_; }

 private:
  Eigen::SparseMatrix<double, Eigen::RowMajor> W_;
};

}  // namespace mdnpg::core

// The paper's experiments (§`section experiments`) re-run on the built-in EXACT models: every
// curve is the exact value V(thetabar^t) of the policy at iteration t (tabular/), averaged over
// seeds, never a sampled return. Experiments and their paper counterparts (verify/EXPERIMENTS.md):
//   multitask_ring, multitask_dense, multitask_bipartite  Figure `fig: task_ring` / `fig: task_fc` /
//       `fig: task_bi`: MDNPG, MDPGT, decentralized PG with entropy on the five-map GridWorld;
//   multitask_beta      Figure `fig: task_beta`: MDNPG for several beta (ring);
//   single_agent        Figure `fig: gridworld` (of `fig: singleagent1`): momentum NPG / PG, SRVR-NPG, PPO;
//   single_agent_mountaincar  Figure `fig: mountaincar`: the same four on the discretised MountainCar;
//   coop_nav            Figure `fig: navigation_ring`: MDNPG, MDPGT, PG with entropy, product policy;
//   coop_nav_paper      Figures `fig: navigation_ring` / `_fc` / `_bi` at the paper's n = 5: MDNPG and MDPGT
//       on the three topologies, local-observation policies, exact by the factored calculus;
//   generalization      Table `tab: task`: exact V_j of each learned policy on each grid j;
//   consensus_tracking  the consensus and tracking errors (Lemmas `errorX`, `lemma tracking`) of the
//       MDNPG runs of multitask_* against t (no figure in the paper);
//   topologies          rho and 1 - rho^2 (eq. `def rho`) per graph family and n, the paper's three W;
//   conditions          the MDNPG settings above against the conditions of Theorem `main result` and
//       Corollary `corollary` (eta_max, beta_min, 1/n, T_min, the Corollary's B, the exact Fisher).
// Results are the pinned generic figure / table JSON documents that `mdnpg report` renders.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mdnpg/core/processes.hpp"

namespace mdnpg::verify {

enum class ExperimentSize {
  Reduced,  ///< all experiments within about 3 minutes on 2 cores (fewer iterations and seeds)
  Paper     ///< the paper's settings where feasible (deviations in verify/EXPERIMENTS.md)
};

struct ExperimentOptions {
  ExperimentSize size = ExperimentSize::Reduced;
  int seeds = 0;  ///< replicates per curve; 0: the size's default (reduced 3, paper 5 = "five random instances")
  std::uint64_t root_seed = 0;  ///< cell c of experiment setting s uses derive_seed(derive_seed(root, id(s)), c)
  int threads = 1;              ///< cells run in parallel; results are identical for any count
  std::string only;             ///< one name of experiment_names(); empty: all
  int iterations = 0;           ///< T for every run (0: the size's T); small values make quick tests
};

/// Experiment names (= result file stems), in the order `run all` uses.
const std::vector<std::string>& experiment_names();

/// Throws InvalidInput("options", "--seeds" | "--threads" | "--only" | "--iterations", ...) naming
/// the value and the constraint.
void validate(const ExperimentOptions& o);

struct ExperimentResult {
  std::string id;           ///< file stem: DIR/experiments/<id>.json
  nlohmann::json document;  ///< the figure or table document (pinned format)
  std::string summary;      ///< one line for stdout
  /// Learned policies behind a table: row name -> per-seed final thetabar^{T+1} (length d).
  std::map<std::string, std::vector<std::vector<double>>> policies;
};

/// The resolved settings of an experiment size (recorded in every document's notes).
struct ExperimentSettings {
  int seeds = 3;
  int multitask_iterations = 100;  ///< T of the multi-task runs (figures, beta, table)
  int single_agent_iterations = 100;
  int coop_iterations = 100;
  int coop_rows = 2, coop_cols = 2, coop_agents = 3;
  /// coop_nav_paper: the paper's n = 5 on a 3x3 grid (tabular/factored.hpp), T and topologies.
  int coop_paper_agents = 5, coop_paper_iterations = 100;
  std::vector<std::string> coop_paper_topologies;  ///< keys of paper_w
  std::vector<double> betas;                       ///< Figure `fig: task_beta`
};
ExperimentSettings settings_for(const ExperimentOptions& o);

/// Runs experiments; training runs shared between experiments (the ring runs of
/// multitask_ring, multitask_beta at beta = 0.2 and the table) are computed once and reused,
/// and are identical whichever experiments ran before (each run's seed depends only on its own
/// configuration and the root seed).
class ExperimentRunner {
 public:
  /// Validates (throws InvalidInput). Over the processes of `procs` (mpirun -n K) each batch of
  /// runs is spread over the ranks and every process gets every outcome (its bytes), so the
  /// documents are identical in every process (rank 0 writes them) and to one process's.
  explicit ExperimentRunner(ExperimentOptions options, const core::ProcessGroup& procs = core::one_process());
  ~ExperimentRunner();
  ExperimentRunner(const ExperimentRunner&) = delete;
  ExperimentRunner& operator=(const ExperimentRunner&) = delete;

  /// `name` from experiment_names(). Pure: no printing; `progress` (if set) gets (done, total)
  /// after each finished run of this experiment.
  ExperimentResult run(const std::string& name, const std::function<void(int, int)>& progress = {});
  const ExperimentSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mdnpg::verify

// The rate study's design (rate.hpp): the algorithms, the options that determine every result,
// the cells of the sweep and the run of one cell, with the Fisher snapshot of one cell.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <memory>

#include "mdnpg/core/agent_models.hpp"
#include "mdnpg/core/graph/matrix.hpp"
#include "mdnpg/verify/rate_schedule.hpp"

namespace mdnpg::verify {

enum class RateAlgorithm {
  Mdnpg,           ///< Algorithm `alg: moentum pg`, H = (F + eps I)^{-1} (damped exact Fisher)
  Mdpgt,           ///< the same loop with H = I (MDPGT)
  DecentralizedPg  ///< DGD policy gradient (baselines.hpp run_entropy_regularized_pg), B = 1 per iteration
};
std::string to_string(RateAlgorithm a);  ///< mdnpg, mdpgt, decentralized-pg
/// Throws InvalidInput(source, ...) for an unknown name.
RateAlgorithm parse_rate_algorithm(const std::string& name, const std::string& source = "--algorithms");

/// Everything that determines the results. Models: agent i (0-based) is the Garnet with seed
/// derive_seed(root_seed, i), the same in every cell, seed and algorithm, so the study with n
/// agents uses agents 0..n-1 and the n-sweep adds agents to a fixed prefix. The objective
/// V = (1/n) sum_i V_i still changes with n: for independent Garnets ||grad V(theta^0)||^2
/// itself falls like 1/n (averaging n independent gradients), so slopes in n of the multi-task
/// study mix the objective's change with any speedup. With `same_model` every agent gets the
/// Garnet of agent 0 (V independent of n): then a slope in n measures the speedup alone. Runs: replicate s of every
/// cell uses the run seed derive_seed(derive_seed(root_seed, kRunStream), s) (common random numbers across cells of one
/// replicate; agent i of the run then draws from derive_seed(run seed, i) as in run_mdnpg).
/// The user's instance of a rate study (mdnpg rate --mdp ... --matrix ...): every cell runs on
/// these models and this W, n is their number and the one topology is "user" ("single" for n = 1).
/// The fingerprint names the files with their SHA-256 digests, so a rerun after a model file
/// changed recomputes every cell instead of mixing two instances.
struct RateUserInstance {
  core::AgentModels models;
  graph::SparseMatrix W;
  std::string description;  ///< models and graph, with the files' digests
};

struct RateStudyOptions {
  std::vector<RateAlgorithm> algorithms;
  std::vector<int> agents;              ///< n values (1 allowed: W = [1])
  std::vector<int> iterations;          ///< T values
  std::vector<std::string> topologies;  ///< graph::topology_names(); n = 2 on a ring is K_2 (the cycle degenerates)
  std::string weights = "uniform";      ///< 1/(deg + 1), the paper's ring W = (I + A)/3
  int seeds = 4;
  std::uint64_t root_seed = 0;
  ScheduleConstants constants{};
  bool same_model = false;  ///< every agent samples agent 0's Garnet (see above)
  int num_states = 5, num_actions = 3, branching = 2, horizon = 5;
  double gamma = 0.9;
  double damping = 0.1;  ///< eps of MDNPG's (F + eps I)^{-1} (the released code's)
  double entropy_weight =
      0.0;  ///< lambda of decentralized-pg (0: plain decentralized PG, so its stationary points are V's)
  RateScheduleKind schedule = RateScheduleKind::Practical;  ///< `--schedule`; part of the fingerprint
  int threads = 0;  ///< cells in parallel; 0 = hardware concurrency. Results do not depend on it.
  std::shared_ptr<const RateUserInstance> user;  ///< null: the Garnet study described above
};
inline constexpr std::uint64_t kRunStream = 0x7261746573747564ULL;  // "ratestud"

/// The default study (mdnpg, mdpgt, decentralized-pg; ring and complete; n in {1,2,4,8}; T from
/// 10 to 10^4; 4 seeds) and the quick one (the same algorithms and topologies, n in {1,2,4},
/// T in {8,32,128}, 3 seeds: seconds, for tests).
RateStudyOptions default_rate_study();
RateStudyOptions quick_rate_study();

/// Throws InvalidInput naming the option (--agents, --iterations, --seeds, --c-eta, ...) and value;
/// --algorithms other than mdnpg with the theorem schedule.
/// Every (topology, n) pair is built once, so a topology that cannot have n agents is reported here.
void validate(const RateStudyOptions& o);

/// One sweep cell. Cells with n = 1 have topology "single" (W = [1]) and are shared by all topologies.
struct RateCell {
  RateAlgorithm algorithm = RateAlgorithm::Mdnpg;
  std::string topology;
  int agents = 1;
  int iterations = 1;
  int seed_index = 0;
  std::string id() const;  ///< file-name-safe, e.g. mdnpg_ring_n4_T100_s0
};

struct CellResult {
  RateCell cell;
  std::uint64_t run_seed = 0;
  RateSchedule schedule;
  double rho = 0;               ///< ||W - 11^T/n||_2 of the cell's W
  double measured = 0;          ///< (1/(T+1)) sum_t (1/n) sum_i ||grad V(theta_i^t)||^2
  double final_grad_norm2 = 0;  ///< (1/n) sum_i ||grad V(theta_i^T)||^2
  double final_value = 0;       ///< V(thetabar^T)
  TheoremConditions theorem;    ///< computed for theorem-schedule cells
  /// The run stopped at a non-finite quantity: its status text (core/run_status.hpp); measured
  /// and the final values are then NaN. Empty when the run completed.
  std::string diverged;
};

/// The theorem schedule of a cell (RateScheduleKind::Theorem), and its conditions in *conditions
/// (may be null); independent of o.schedule. Throws InvalidInput for an algorithm other than mdnpg.
RateSchedule theorem_schedule(const RateStudyOptions& o, const RateCell& cell, TheoremConditions* conditions);

/// "the Theorem's conditions hold in k of N cells ..." over the theorem-schedule cells ("" if none).
std::string theorem_summary(const std::vector<CellResult>& cells);

/// Cells in a fixed order (algorithm, topology, n, T, seed), n = 1 once per algorithm.
std::vector<RateCell> enumerate_cells(const RateStudyOptions& o);
/// Runs one cell (single-threaded, deterministic).
CellResult run_cell(const RateStudyOptions& o, const RateCell& cell);

/// The exact horizon-averaged Fisher matrix F_0 (`def fim`, dense d x d, index s*A + a) of agent
/// 0's model, at agent 0's theta^0 (theta = 0: the uniform policy, where the block structure by
/// state is visible) and at agent 0's final iterate theta_0^{T+1} of `cell` (the cell is rerun),
/// where long runs make the policy nearly deterministic and F nearly 0 (entries ~1e-15).
struct FisherSnapshot {
  RateCell cell;
  std::vector<std::vector<double>> matrix;        ///< F_0(theta^0)
  double max_abs = 0;                             ///< max |F_ij| of matrix
  std::vector<std::vector<double>> matrix_final;  ///< F_0(theta_0^{T+1})
  double max_abs_final = 0;                       ///< max |F_ij| of matrix_final
};
FisherSnapshot fisher_at_end(const RateStudyOptions& o, const RateCell& cell);

}  // namespace mdnpg::verify

// What a check runs on: a real MDNPG run on exact models, with every iterate and the exact
// quantities of CHECKLIST §11 (RunControl::exact_detail), and the constants of the paper
// computed for it (CHECKLIST B11, B14).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "mdnpg/core/mdnpg.hpp"

namespace mdnpg::proofs_checks {

struct RunInstance {
  core::AgentModels models;
  Eigen::MatrixXd W;             ///< the mixing matrix actually used
  core::MdnpgOptions options;
  std::vector<double> theta0;
  std::vector<core::IterationRecord> records;
  std::vector<core::IterationState> states;  ///< t = 0..T, with exact detail
  Eigen::MatrixXd theta_final;               ///< theta^{T+1}
  std::string description;                   ///< model, graph, parameters and seed: enough to rerun
};

/// Runs MDNPG with exact detail and keeps everything a check needs.
RunInstance make_run_instance(core::AgentModels models, const Eigen::MatrixXd& W, const core::MdnpgOptions& options,
                              std::vector<double> theta0, std::string description);

/// The constants of the paper for an instance (CHECKLIST B11, B14).
struct PaperConstants {
  double rho = 0;   ///< ||W - J/n||_2 (spectral norm, eq. `def rho`)
  double mu_F = 0;  ///< lower eigenvalue bound of the preconditioned Fisher: eps of F + eps I
  double G = 0;     ///< Assumption `assumption 1`: sup ||grad log pi||^2 = 2 (tabular), 2 n_agents_in_policy (product)
};
PaperConstants paper_constants(const RunInstance& r);

/// rho = ||W - J/n||_2 by a dense SVD.
double spectral_gap_rho(const Eigen::MatrixXd& W);

/// ||X - 1 (x) xbar||^2 for a d x n stacked matrix.
double consensus_error(const Eigen::MatrixXd& X);

}  // namespace mdnpg::proofs_checks

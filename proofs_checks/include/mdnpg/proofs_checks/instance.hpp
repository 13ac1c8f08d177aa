// What a check runs on: a real MDNPG run on exact models, with every iterate and the exact
// quantities of the records of NOTATION.md (RunControl::exact_detail), and the constants of the paper
// computed for it (NOTATION.md B11, B14).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "mdnpg/core/agent_models.hpp"
#include "mdnpg/core/mdnpg.hpp"

namespace mdnpg::proofs_checks {

struct RunInstance {
  core::AgentModels models;
  Eigen::MatrixXd W;  ///< the mixing matrix actually used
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

/// The longest chain of rounded operations behind one value of the exact DPs (V_H, a gradient,
/// Fisher or Hessian entry, a moment) of the run's models: H steps, each summing over the S A
/// state-action pairs and at most S successors, H (S A + S + 2), the max over the models. The
/// `m` of rounding_tolerance (check_result.hpp) for a comparison of such values.
double dp_chain(const RunInstance& r);

/// The constants of the paper for an instance (NOTATION.md B11, B14), in their global form (the
/// paper's sup values for tabular softmax) and, where the paper's symbol is a sup over theta that
/// no finite computation attains, its path-local value over the run's iterates.
///
/// The paper assumes rewards in [-1, 1]; with R = max |r| over the agents' models the formulas
/// below carry R (R = 1 gives the paper's expressions exactly): V scales linearly in r, hence so
/// do L, L_g and C_g (Lemma 1, Prop. 5.2 of Xu et al.).
struct PaperConstants {
  double rho = 0;  ///< ||W - J/n||_2 (spectral norm, eq. `def rho`), graph::rho_dense of the W used
  double mu_F =
      0;  ///< Assumption `assumption 4`: lower eigenvalue bound of the preconditioned Fisher, eps of F + eps I
  double G =
      0;  ///< Assumption `assumption 1`: sup ||grad log pi||^2 = 2 per softmax block (B14; 2 n for a product of n)
  double M = 0.5;       ///< Assumption `assumption 1`: sup ||Hess log pi|| = lambda_max(diag p - p p^T) <= 1/2
  int H = 0;            ///< horizon (max over the agents' models)
  double gamma = 0;     ///< discount (max over the agents' models)
  double R = 1;         ///< max |r| over the agents' models (the paper assumes R <= 1)
  double baseline = 0;  ///< b of eq. `eq: grad2`
  int n = 0;            ///< number of agents
  double L = 0;         ///< Lemma 1(i): L = R H (M + H G)/(1 - gamma), smoothness of V
  double L_g = 0;       ///< Lemma 1(ii): L_g = H M (R + |b|)/(1 - gamma)
  double C_g = 0;       ///< Lemma 1(ii): C_g = H G^{1/2} (R + |b|)/(1 - gamma), ||g|| <= C_g
  /// Assumption `assumption 5` (W in the paper; W_omega here): the global sup of Var(omega) is
  /// infinite for softmax policies (it grows without bound as theta~ - theta grows), so the
  /// constants use the path-local value: the max of the exact Var(omega(.|theta_i^t, theta_i^{t+1}))
  /// over agents and iterations of the run (NOTATION.md B14 (i)).
  double W_omega_path = 0;
  double C_omega2 = 0;     ///< Lemma 2: C_omega^2 = H (2 H G + M)(W_omega + 1), with W_omega_path
  double Phi2 = 0;         ///< Phi^2 = L_g^2 + C_g^2 C_omega^2 (before Lemma `tracking`)
  double kappa_F = 0;      ///< kappa_F = G / mu_F
  double nubar2_path = 0;  ///< Assumption `assumption 3`: max over t of (1/n) sum_i Var(g_i(.; theta_i^t)) on the path
  double nubar2_Cg = 0;    ///< the valid global bound nubar^2 <= C_g^2 (Var(g) <= E||g||^2 <= C_g^2)
};
/// Throws InvalidInput unless the preconditioner is F + eps I (mu_F = eps); W_omega_path and
/// nubar2_path need the run's exact detail (0 without it).
PaperConstants paper_constants(const RunInstance& r);

/// The same constants for a configuration that has not been run (no RunInstance): agents'
/// models, the mixing matrix W and MDNPG's options (preconditioner F + eps I). Exactly
/// paper_constants of a RunInstance with these fields and no iterates, so the path-local values
/// W_omega_path and nubar2_path are 0 (C_omega2, Phi2 are those of W_omega = 0); the global
/// values (rho, mu_F, G, M, L, L_g, C_g, kappa_F, nubar2_Cg) do not depend on a run.
PaperConstants paper_constants(const core::AgentModels& models, const Eigen::MatrixXd& W,
                               const core::MdnpgOptions& options);

}  // namespace mdnpg::proofs_checks

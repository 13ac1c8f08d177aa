#include "mdnpg/proofs_checks/instance.hpp"

#include <algorithm>
#include <cmath>

#include "mdnpg/core/graph/analysis.hpp"
#include "mdnpg/tabular/error.hpp"

namespace mdnpg::proofs_checks {

RunInstance make_run_instance(core::AgentModels models, const Eigen::MatrixXd& W, const core::MdnpgOptions& options,
                              std::vector<double> theta0, std::string description) {
  RunInstance r;
  r.models = std::move(models);
  r.W = W;
  r.options = options;
  r.theta0 = std::move(theta0);
  r.description = std::move(description);
  core::RunControl ctl;
  ctl.exact_detail = true;
  ctl.on_iteration = [&r](const core::IterationRecord&, const core::IterationState& st) { r.states.push_back(st); };
  const auto res = core::run_mdnpg(r.models, core::InProcessCommunicator(W), r.theta0, options, ctl);
  r.records = res.records;
  r.theta_final = res.theta_final;
  return r;
}

PaperConstants paper_constants(const RunInstance& r) {
  PaperConstants c;
  c.rho = graph::rho_dense(r.W);
  if (r.options.preconditioner.kind != core::PreconditionerKind::FisherDamped)
    throw InvalidInput("paper_constants", "preconditioner", "", "not damped",
                       "F + eps I (mu_F = eps); the undamped tabular Fisher is singular, so mu_F = 0");
  c.mu_F = r.options.preconditioner.damping;
  const auto& par = *r.models.parametrization;
  // ||e_a - pi||^2 < 2 per softmax block (B14); a product policy has one block per agent.
  c.G = 2.0 * static_cast<double>(par.kind() == tabular::PolicyKind::ProductSoftmax ? par.agent_blocks().size() : 1);
  c.n = static_cast<int>(r.W.rows());
  c.baseline = r.options.baseline;
  c.R = 0;
  for (const auto& m : r.models.mdps) {
    c.H = std::max(c.H, m.horizon());
    c.gamma = std::max(c.gamma, m.gamma());
    const auto range = m.reward_range();
    c.R = std::max({c.R, std::abs(range.min), std::abs(range.max)});
  }
  const double H = c.H, b = std::abs(c.baseline), one_minus_gamma = 1.0 - c.gamma;
  c.L = c.R * H * (c.M + H * c.G) / one_minus_gamma;
  c.L_g = H * c.M * (c.R + b) / one_minus_gamma;
  c.C_g = H * std::sqrt(c.G) * (c.R + b) / one_minus_gamma;
  for (const auto& st : r.states) {
    if (st.exact.agent.size() == 0) continue;
    c.W_omega_path = std::max(c.W_omega_path, st.exact.agent.col(3).maxCoeff());
    c.nubar2_path = std::max(c.nubar2_path, st.exact.agent.col(2).mean());
  }
  c.C_omega2 = H * (2 * H * c.G + c.M) * (c.W_omega_path + 1);
  c.Phi2 = c.L_g * c.L_g + c.C_g * c.C_g * c.C_omega2;
  c.kappa_F = c.G / c.mu_F;
  c.nubar2_Cg = c.C_g * c.C_g;
  return c;
}

PaperConstants paper_constants(const core::AgentModels& models, const Eigen::MatrixXd& W,
                               const core::MdnpgOptions& options) {
  RunInstance shell;  // no iterates: the path-local sups are 0
  shell.models = models;
  shell.W = W;
  shell.options = options;
  return paper_constants(shell);
}

double dp_chain(const RunInstance& r) {
  double m = 0;
  for (const auto& mdp : r.models.mdps) {
    const double S = mdp.num_states(), A = mdp.num_actions();
    m = std::max(m, mdp.horizon() * (S * A + S + 2));
  }
  return m;
}

}  // namespace mdnpg::proofs_checks

#include "mdnpg/proofs_checks/instance.hpp"

#include <Eigen/SVD>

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

double spectral_gap_rho(const Eigen::MatrixXd& W) {
  const auto n = W.rows();
  const Eigen::MatrixXd Wc = W - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Wc).singularValues()(0);
}

double consensus_error(const Eigen::MatrixXd& X) { return (X.colwise() - X.rowwise().mean()).squaredNorm(); }

PaperConstants paper_constants(const RunInstance& r) {
  PaperConstants c;
  c.rho = spectral_gap_rho(r.W);
  if (r.options.preconditioner.kind != core::PreconditionerKind::FisherDamped)
    throw InvalidInput("paper_constants", "preconditioner", "", "not damped",
                       "F + eps I (mu_F = eps); the undamped tabular Fisher is singular, so mu_F = 0");
  c.mu_F = r.options.preconditioner.damping;
  const auto& par = *r.models.parametrization;
  // ||e_a - pi||^2 < 2 per softmax block (B14); a product policy has one block per agent.
  c.G = 2.0 * static_cast<double>(par.kind() == tabular::PolicyKind::ProductSoftmax ? par.agent_blocks().size() : 1);
  return c;
}

}  // namespace mdnpg::proofs_checks

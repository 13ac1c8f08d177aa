// agent_models.hpp.
#include "mdnpg/core/agent_models.hpp"

#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::core {

std::vector<double> initial_parameters(const AgentModels& models) {
  return std::vector<double>(static_cast<std::size_t>(models.parametrization->num_params()), 0.0);
}

double consensus_error(const Eigen::MatrixXd& X) { return (X.colwise() - X.rowwise().mean()).squaredNorm(); }

GlobalObjective global_objective(const AgentModels& models, const std::vector<double>& x) {
  const tabular::SoftmaxPolicy<double> p(models.parametrization, x);
  GlobalObjective out;
  if (models.factored) {
    const auto t = tabular::team_objective(*models.factored, p);
    out.value = t.value;
    out.gradient = Eigen::Map<const Eigen::VectorXd>(t.gradient.data(), static_cast<Eigen::Index>(t.gradient.size()));
    return out;
  }
  const double n = static_cast<double>(models.mdps.size());
  out.gradient = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(x.size()));
  for (const auto& mdp : models.mdps) {
    const auto an = tabular::analyze(mdp, p, {true, false, false});
    out.value += an.value / n;
    for (Eigen::Index k = 0; k < out.gradient.size(); ++k)
      out.gradient[k] += an.gradient[static_cast<std::size_t>(k)] / n;
  }
  return out;
}

GlobalObjective global_objective(const AgentModels& models, const Eigen::VectorXd& x) {
  return global_objective(models, std::vector<double>(x.data(), x.data() + x.size()));
}

}  // namespace mdnpg::core

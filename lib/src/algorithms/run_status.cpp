#include "mdnpg/core/run_status.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "mdnpg/core/agent_models.hpp"
#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::core {

std::string RunStatus::text() const {
  if (!diverged) return "completed";
  if (agent < 0) return "diverged at t = " + std::to_string(iteration) + ": " + quantity + " = " + format_value(value);
  return "diverged at t = " + std::to_string(iteration) + ": agent " + std::to_string(agent) + ", " + quantity + "[" +
         std::to_string(component) + "] = " + format_value(value);
}

nlohmann::json status_json(const RunStatus& s) {
  if (!s.diverged) return {{"state", "completed"}};
  return {{"state", "diverged"},    {"iteration", s.iteration},       {"agent", s.agent}, {"component", s.component},
          {"quantity", s.quantity}, {"value", format_value(s.value)}, {"text", s.text()}};
}

RunStatus status_from_json(const nlohmann::json& j, const std::string& source) {
  const auto fail = [&](const std::string& field, const std::string& value, const std::string& constraint) {
    return InvalidInput(source, "status" + std::string(field.empty() ? "" : "." + field), "", value, constraint);
  };
  if (!j.is_object() || !j.contains("state") || !j["state"].is_string())
    throw fail("state", j.dump().substr(0, 80), "an object with \"state\": \"completed\" or \"diverged\"");
  const auto state = j["state"].get<std::string>();
  if (state == "completed") return {};
  if (state != "diverged") throw fail("state", printable(state), "\"completed\" or \"diverged\"");
  RunStatus s;
  s.diverged = true;
  for (auto [key, dst] : {std::pair{"iteration", &s.iteration}, {"agent", &s.agent}, {"component", &s.component}}) {
    if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<long long>() < -1 ||
        j[key].get<long long>() > std::numeric_limits<int>::max())
      throw fail(key, j.contains(key) ? j[key].dump().substr(0, 40) : "missing", "an integer in [-1, 2^31)");
    *dst = j[key].get<int>();
  }
  if (!j.contains("quantity") || !j["quantity"].is_string())
    throw fail("quantity", j.contains("quantity") ? j["quantity"].dump().substr(0, 40) : "missing", "a string");
  s.quantity = j["quantity"].get<std::string>();
  const std::string v = j.contains("value") && j["value"].is_string() ? j["value"].get<std::string>() : "";
  if (v == "NaN")
    s.value = std::numeric_limits<double>::quiet_NaN();
  else if (v == "inf")
    s.value = std::numeric_limits<double>::infinity();
  else if (v == "-inf")
    s.value = -std::numeric_limits<double>::infinity();
  else
    throw fail("value", printable(v), "\"NaN\", \"inf\" or \"-inf\"");
  return s;
}

RunStatus first_non_finite(int t, std::initializer_list<NamedQuantity> quantities) {
  for (const auto& q : quantities) {
    const Eigen::MatrixXd& X = *q.value;
    for (Eigen::Index i = 0; i < X.cols(); ++i)
      for (Eigen::Index k = 0; k < X.rows(); ++k)
        if (!std::isfinite(X(k, i)))
          return RunStatus{true, t, static_cast<int>(i), static_cast<int>(k), q.name, X(k, i)};
  }
  return {};
}

RunStatus record_status(const IterationRecord& r) {
  if (r.exact)
    for (const auto& [name, x] : {std::pair{"record V(thetabar^t)", r.value_at_mean},
                                  {"record (1/n) sum_i ||grad V(theta_i^t)||^2", r.grad_norm2_avg},
                                  {"record ||grad V(thetabar^t)||^2", r.grad_norm2_at_mean}})
      if (!std::isfinite(x)) return RunStatus{true, r.t, -1, -1, name, x};
  for (const auto& [name, x] : {std::pair{"record ||theta^t - 1 thetabar^t||^2", r.consensus_error},
                                {"record ||d^t||^2", r.direction_norm2},
                                {"record ||dbar^t||^2", r.mean_direction_norm2},
                                {"record ||theta^{t+1} - theta^t||^2", r.step_norm2}})
    if (!std::isfinite(x)) return RunStatus{true, r.t, -1, -1, name, x};
  return {};
}

Eigen::MatrixXd as_agent_row(const std::vector<double>& per_agent) {
  Eigen::MatrixXd r(1, static_cast<Eigen::Index>(per_agent.size()));
  for (std::size_t i = 0; i < per_agent.size(); ++i) r(0, static_cast<Eigen::Index>(i)) = per_agent[i];
  return r;
}

void validate_run_inputs(const std::string& source, const AgentModels& models, const std::vector<double>& theta0,
                         int required_agents, bool factored_ok) {
  if (!models.parametrization) throw InvalidInput(source, "parametrization", "", "null", "a parametrisation");
  if (models.factored) {
    if (!factored_ok)
      throw InvalidInput(source, "model", "", models.factored->name() + " (factored)",
                         "a model per agent: factored models run with the methods of the MDNPG loop (mdnpg, mdpgt, "
                         "exact-npg, exact-gt, noisy-npg)");
    if (models.parametrization != models.factored->parametrization())
      throw InvalidInput(source, "parametrization", "", models.parametrization->describe(),
                         "the factored model's " + models.factored->parametrization()->describe());
    if (required_agents > 0 && models.factored->num_agents() != required_agents)
      throw InvalidInput(source, "agents", "", std::to_string(models.factored->num_agents()) + " agents",
                         "one per agent of the graph (" + std::to_string(required_agents) + ")");
  } else if (models.mdps.empty()) {
    throw InvalidInput(source, "agents", "", "0 models", ">= 1 model");
  }
  if (!models.factored && required_agents > 0 && static_cast<int>(models.mdps.size()) != required_agents)
    throw InvalidInput(source, "agents", "", std::to_string(models.mdps.size()) + " models",
                       "one model per agent (" + std::to_string(required_agents) + ")");
  if (theta0.size() != static_cast<std::size_t>(models.parametrization->num_params()))
    throw InvalidInput(source, "theta0", "", "size " + std::to_string(theta0.size()),
                       "size d = " + std::to_string(models.parametrization->num_params()));
  for (std::size_t i = 0; i < theta0.size(); ++i)
    if (!std::isfinite(theta0[i]))
      throw InvalidInput(source, "theta0", format_index({static_cast<long long>(i)}), format_value(theta0[i]),
                         "finite");
  for (std::size_t i = 0; i < models.mdps.size(); ++i)
    if (models.mdps[i].num_states() != models.parametrization->num_states() ||
        models.mdps[i].num_actions() != models.parametrization->num_actions())
      throw InvalidInput(source, "agent model", format_index({static_cast<long long>(i)}), models.mdps[i].name(),
                         "S and A of the shared parametrisation");
}

}  // namespace mdnpg::core

// How a run ended, and the one check that decides it. Every method of the registry (MDNPG's loop,
// the baselines, value propagation) checks the quantities it computes at iteration t, in the
// order it computes them, before it records t: the first entry that is not finite (NaN or +-inf)
// stops the run there, and the status names the iteration, the agent, the quantity and the entry.
// The records then hold t' = 0..t-1 (every one finite) and theta_final is theta^t, the last finite
// iterate. Nothing is silently recorded as NaN.
#pragma once

#include <Eigen/Dense>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::core {

struct AgentModels;
struct IterationRecord;

struct RunStatus {
  bool diverged = false;  ///< false: the run completed its T + 1 iterations
  int iteration = -1;     ///< t at which the quantity became non-finite
  int agent = -1;         ///< the agent (column) holding the first non-finite entry (-1: a record field)
  int component = -1;     ///< its index in that agent's vector (-1: a record field)
  std::string quantity;   ///< e.g. "d^t (direction)", "omega^t (importance weight)"
  double value = 0;       ///< the entry (NaN or +-inf)
  /// "completed", or "diverged at t = 12: agent 3, d^t (direction)[4] = inf".
  std::string text() const;
};

/// {"state": "completed"} or {"state": "diverged", "iteration", "agent", "component", "quantity",
/// "value" (a string: "NaN", "inf", "-inf"), "text"}: the "status" of mdnpg run's JSON, of traces and
/// of the rate study's and the experiments' cells.
nlohmann::json status_json(const RunStatus& s);
/// The inverse of status_json; throws InvalidInput naming `source` and the field for anything else.
RunStatus status_from_json(const nlohmann::json& j, const std::string& source);

/// One named agent-stacked quantity of an iteration: d x n (one agent per column) or, for a
/// per-agent scalar such as omega_i^t, 1 x n.
struct NamedQuantity {
  const char* name;
  const Eigen::MatrixXd* value;
};

/// The first non-finite entry among `quantities` (scanned in the order given, then agent by agent,
/// then component by component), as a diverged status at iteration t; a completed status if every
/// entry is finite.
RunStatus first_non_finite(int t, std::initializer_list<NamedQuantity> quantities);
/// The record of iteration t, whose squared norms can overflow while the iterates are finite
/// (||theta^{t+1} - theta^t||^2 once an entry passes 1e154): a diverged status naming the first
/// non-finite field among those every method fills (value, the three squared gradient and
/// direction norms, the consensus error, the step), agent and component -1.
RunStatus record_status(const IterationRecord& r);
/// The same for a per-agent scalar held as a vector (omega_i^t).
Eigen::MatrixXd as_agent_row(const std::vector<double>& per_agent);

/// The checks every method makes of its inputs before it runs (InvalidInput naming `source`, the
/// field, the index, the value and the constraint): a parametrisation, >= 1 model, exactly
/// `required_agents` models when > 0, theta0 of length d with every entry finite, and every model
/// with the S and A of the shared parametrisation. A factored model (AgentModels::factored) is
/// refused unless `factored_ok` (the methods of the MDNPG loop), and then needs its own
/// parametrisation and `required_agents` agents.
void validate_run_inputs(const std::string& source, const AgentModels& models, const std::vector<double>& theta0,
                         int required_agents, bool factored_ok = false);

}  // namespace mdnpg::core

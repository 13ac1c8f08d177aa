#include "mdnpg/tabular/multi_agent.hpp"

#include "mdnpg/tabular/error.hpp"

namespace mdnpg::tabular {

MultiTaskModel::MultiTaskModel(std::vector<TabularMdp> tasks, std::string name)
    : tasks_(std::move(tasks)), name_(std::move(name)) {
  if (tasks_.empty()) throw InvalidInput(name_, "tasks", "", "0 tasks", "at least one task");
  const TabularMdp& t0 = tasks_[0];
  for (std::size_t i = 1; i < tasks_.size(); ++i) {
    const auto ix = format_index({static_cast<long long>(i)});
    const TabularMdp& t = tasks_[i];
    if (t.num_states() != t0.num_states())
      throw InvalidInput(name_, "tasks", ix + ".num_states", std::to_string(t.num_states()),
                         "equal to task 0's " + std::to_string(t0.num_states()) + " (common S)");
    if (t.num_actions() != t0.num_actions())
      throw InvalidInput(name_, "tasks", ix + ".num_actions", std::to_string(t.num_actions()),
                         "equal to task 0's " + std::to_string(t0.num_actions()) + " (common A)");
    if (t.horizon() != t0.horizon())
      throw InvalidInput(name_, "tasks", ix + ".horizon", std::to_string(t.horizon()),
                         "equal to task 0's " + std::to_string(t0.horizon()));
    if (t.gamma() != t0.gamma())
      throw InvalidInput(name_, "tasks", ix + ".gamma", format_value(t.gamma()),
                         "equal to task 0's " + format_value(t0.gamma()) + " (the paper's common gamma)");
  }
}

std::shared_ptr<const SoftmaxParametrization> MultiTaskModel::parametrization() const {
  return SoftmaxParametrization::tabular(num_states(), num_actions());
}

CollaborativeModel::CollaborativeModel(const TabularMdp& joint, std::vector<int> action_sizes,
                                       std::vector<std::vector<double>> agent_rewards, std::string name)
    : action_sizes_(std::move(action_sizes)), name_(std::move(name)) {
  long long A = 1;
  for (std::size_t j = 0; j < action_sizes_.size(); ++j) {
    if (action_sizes_[j] < 1)
      throw InvalidInput(name_, "action_sizes", format_index({static_cast<long long>(j)}),
                         std::to_string(action_sizes_[j]), ">= 1");
    A *= action_sizes_[j];
  }
  if (action_sizes_.empty() || A != joint.num_actions())
    throw InvalidInput(name_, "action_sizes", "", "product " + std::to_string(A),
                       "prod_j A_j = the joint MDP's num_actions = " + std::to_string(joint.num_actions()));
  if (agent_rewards.size() != action_sizes_.size())
    throw InvalidInput(name_, "agent_rewards", "", std::to_string(agent_rewards.size()) + " agents",
                       "one reward table per agent (" + std::to_string(action_sizes_.size()) + ")");
  std::vector<double> team(static_cast<std::size_t>(joint.num_entries()), 0.0);
  const double inv_n = 1.0 / static_cast<double>(agent_rewards.size());
  for (std::size_t i = 0; i < agent_rewards.size(); ++i) {
    agents_.push_back(joint.with_rewards(agent_rewards[i], name_ + "/agent" + std::to_string(i),
                                         name_ + ": agent_rewards" + format_index({static_cast<long long>(i)})));
    for (std::size_t k = 0; k < team.size(); ++k) team[k] += inv_n * agent_rewards[i][k];
  }
  team_ = joint.with_rewards(std::move(team), name_ + "/team");
}

std::shared_ptr<const SoftmaxParametrization> CollaborativeModel::parametrization() const {
  return SoftmaxParametrization::product(num_states(), action_sizes_);
}

int CollaborativeModel::joint_action(const std::vector<int>& local) const {
  int a = 0;
  for (std::size_t j = 0; j < action_sizes_.size(); ++j) a = a * action_sizes_[j] + local[j];
  return a;
}

std::vector<int> CollaborativeModel::local_actions(int joint) const {
  std::vector<int> l(action_sizes_.size());
  for (std::size_t j = action_sizes_.size(); j-- > 0;) {
    l[j] = joint % action_sizes_[j];
    joint /= action_sizes_[j];
  }
  return l;
}

}  // namespace mdnpg::tabular

#include "mdnpg/tabular/factored.hpp"

#include <cmath>
#include <map>
#include <utility>

#include "mdnpg/tabular/error.hpp"

namespace mdnpg::tabular {
namespace {
template <class I>
std::size_t uz(I x) {
  return static_cast<std::size_t>(x);
}

/// The pair chain of two local chains with zero rewards: states s_i * S_j + s_j, actions
/// a_i * A + a_j, P((s_i', s_j') | (s_i, s_j), (a_i, a_j)) = P_i(s_i'|s_i,a_i) P_j(s_j'|s_j,a_j).
TabularMdp pair_dynamics(const TabularMdp& Li, const TabularMdp& Lj, const std::string& src) {
  const int Si = Li.num_states(), Sj = Lj.num_states(), A = Li.num_actions();
  MdpBuilder b(Si * Sj, A * A, src);
  for (int si = 0; si < Si; ++si)
    for (int sj = 0; sj < Sj; ++sj)
      for (int ai = 0; ai < A; ++ai)
        for (int aj = 0; aj < A; ++aj)
          for (auto k = Li.row_begin(si, ai); k < Li.row_end(si, ai); ++k)
            for (auto l = Lj.row_begin(sj, aj); l < Lj.row_end(sj, aj); ++l)
              b.add(si * Sj + sj, ai * A + aj, Li.next_state(k) * Sj + Lj.next_state(l),
                    Li.probability(k) * Lj.probability(l), 0.0);
  std::vector<double> rho0(uz(Si * Sj), 1.0 / (Si * Sj));  // replaced per pair (with_initial_distribution)
  return b.initial_distribution(std::move(rho0)).gamma(Li.gamma()).horizon(Li.horizon()).name(src).build();
}

/// The replication of the local parameters in the product softmax of the chain of `agents`
/// (a pair chain, or the joint space): that chain's state is the tuple of the agents' local states
/// (the first agent most significant), its parameter q = (b * S + s) * A + a (block b = agents[b],
/// S = prod of their S_j) carries agent agents[b]'s logit at its local state in s, i.e. local
/// parameter (offset + s_b) * A + a. Returns that local index for every q: the product theta is
/// theta[map[q]], and a gradient on the product parameters folds back by summing over map.
std::vector<int> replication_map(const FactoredModel& m, const std::vector<int>& agents) {
  const int A = m.num_actions();
  long long S = 1;
  for (int j : agents) S *= m.local(j).num_states();
  std::vector<int> map(agents.size() * uz(S) * uz(A));
  for (long long s = 0; s < S; ++s) {
    long long code = s;
    for (int b = static_cast<int>(agents.size()) - 1; b >= 0; --b) {
      const int j = agents[uz(b)], Sj = m.local(j).num_states();
      const int sj = static_cast<int>(code % Sj);
      code /= Sj;
      for (int a = 0; a < A; ++a) map[(uz(b) * uz(S) + uz(s)) * uz(A) + uz(a)] = (m.state_offset(j) + sj) * A + a;
    }
  }
  return map;
}

template <class T>
std::vector<T> replicate(const std::vector<int>& map, const std::vector<T>& theta) {
  std::vector<T> out(map.size());
  for (std::size_t q = 0; q < map.size(); ++q) out[q] = theta[uz(map[q])];
  return out;
}

template <class T>
void fold(const std::vector<int>& map, const std::vector<T>& product_gradient, std::vector<T>& local) {
  for (std::size_t q = 0; q < map.size(); ++q) local[uz(map[q])] += product_gradient[q];
}

std::vector<int> all_agents(const FactoredModel& m) {
  std::vector<int> v(uz(m.num_agents()));
  for (int j = 0; j < m.num_agents(); ++j) v[uz(j)] = j;
  return v;
}

/// Value and (if g is non-null) gradient of pair term k's reward for agent i (for_j false) or
/// j, added to `value` and folded onto the local parameters of both agents (the chain rule of
/// the replication).
template <class T>
void add_pair_term(const FactoredModel& m, int k, bool for_j, const SoftmaxPolicy<T>& policy, T& value,
                   std::vector<T>* g) {
  const auto& map = m.pair_replication(k);
  const SoftmaxPolicy<T> pp(m.pair_parametrization(k), replicate(map, policy.theta()));
  const auto an = analyze(m.pair_mdp(k, for_j), pp, {g != nullptr, false, false});
  value += an.value;
  if (g) fold(map, an.gradient, *g);
}

/// The analysis of agent j's own chain (reward u_j) under its local policy.
template <class T>
ExactAnalysis<T> own_analysis(const FactoredModel& m, int j, const SoftmaxPolicy<T>& policy, bool gradient,
                              bool fisher) {
  return analyze(m.local(j), local_policy(m, policy, j), {gradient, fisher, false});
}

/// Agent j's own term u_j from its chain's analysis: its value and gradient (onto block j).
template <class T>
void add_own_term(const FactoredModel& m, int j, const ExactAnalysis<T>& an, T& value, std::vector<T>* g) {
  value += an.value;
  if (!g) return;
  const std::size_t o = uz(m.state_offset(j) * m.num_actions());
  for (std::size_t k = 0; k < an.gradient.size(); ++k) (*g)[o + k] += an.gradient[k];
}

template <class T>
void check_policy(const FactoredModel& m, const SoftmaxPolicy<T>& policy) {
  if (policy.num_params() != m.parametrization()->num_params() ||
      policy.num_states() != m.parametrization()->num_states() ||
      policy.num_actions() != m.parametrization()->num_actions())
    throw InvalidInput(m.name(), "policy", "", policy.parametrization().describe(),
                       "the model's " + m.parametrization()->describe());
}
}  // namespace

FactoredModel::FactoredModel(std::vector<TabularMdp> local, std::vector<PairTerm> pairs, std::string name)
    : local_(std::move(local)), pairs_(std::move(pairs)), name_(std::move(name)) {
  if (local_.empty()) throw InvalidInput(name_, "agents", "", "0 agents", "at least one agent");
  const auto& l0 = local_[0];
  offsets_ = {0};
  std::vector<int> sizes;
  for (std::size_t j = 0; j < local_.size(); ++j) {
    const auto ix = format_index({static_cast<long long>(j)});
    const auto& l = local_[j];
    if (l.num_actions() != l0.num_actions())
      throw InvalidInput(name_, "agents", ix + ".num_actions", std::to_string(l.num_actions()),
                         "equal to agent 0's " + std::to_string(l0.num_actions()));
    if (l.horizon() != l0.horizon())
      throw InvalidInput(name_, "agents", ix + ".horizon", std::to_string(l.horizon()),
                         "equal to agent 0's " + std::to_string(l0.horizon()));
    if (l.gamma() != l0.gamma())
      throw InvalidInput(name_, "agents", ix + ".gamma", format_value(l.gamma()),
                         "equal to agent 0's " + format_value(l0.gamma()));
    sizes.push_back(l.num_states());
    offsets_.push_back(offsets_.back() + l.num_states());
  }
  const int n = num_agents();
  pairs_of_.resize(uz(n));
  std::map<std::pair<int, int>, int> seen;
  std::map<std::pair<const SparseDynamics*, const SparseDynamics*>, TabularMdp> dynamics;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto ix = format_index({static_cast<long long>(k)});
    const auto& pt = pairs_[k];
    if (!(pt.i >= 0 && pt.i < pt.j && pt.j < n))
      throw InvalidInput(name_, "pairs", ix, std::to_string(pt.i) + "," + std::to_string(pt.j),
                         "0 <= i < j < n = " + std::to_string(n));
    if (!seen.emplace(std::make_pair(pt.i, pt.j), static_cast<int>(k)).second)
      throw InvalidInput(name_, "pairs", ix, std::to_string(pt.i) + "," + std::to_string(pt.j),
                         "at most one term per pair");
    const auto& Li = local_[uz(pt.i)];
    const auto& Lj = local_[uz(pt.j)];
    const std::size_t cells = uz(Li.num_states()) * uz(Lj.num_states());
    for (const auto* tab : {&pt.reward_i, &pt.reward_j}) {
      const std::string field = tab == &pt.reward_i ? ".reward_i" : ".reward_j";
      if (tab->size() != cells)
        throw InvalidInput(name_, "pairs", ix + field, std::to_string(tab->size()) + " entries",
                           "S_i * S_j = " + std::to_string(cells));
      for (std::size_t c = 0; c < cells; ++c)
        if (!std::isfinite((*tab)[c]))
          throw InvalidInput(name_, "pairs", ix + field + format_index({static_cast<long long>(c)}),
                             format_value((*tab)[c]), "finite");
    }
    pairs_of_[uz(pt.i)].push_back(static_cast<int>(k));
    pairs_of_[uz(pt.j)].push_back(static_cast<int>(k));
    // Pair chains of agents on the same local dynamics share one product dynamics.
    const auto key = std::make_pair(Li.dynamics().get(), Lj.dynamics().get());
    auto it = dynamics.find(key);
    if (it == dynamics.end()) it = dynamics.emplace(key, pair_dynamics(Li, Lj, name_ + " pair chain")).first;
    std::vector<double> rho0(cells);
    for (std::size_t si = 0; si < uz(Li.num_states()); ++si)
      for (std::size_t sj = 0; sj < uz(Lj.num_states()); ++sj)
        rho0[si * uz(Lj.num_states()) + sj] = Li.initial_distribution()[si] * Lj.initial_distribution()[sj];
    const auto base = it->second.with_initial_distribution(std::move(rho0), name_ + " pair chain");
    const auto rewards_of = [&](const std::vector<double>& tab) {
      std::vector<double> r(uz(base.num_entries()));
      for (std::int64_t e = 0; e < base.num_entries(); ++e) r[uz(e)] = tab[uz(base.next_state(e))];
      return r;
    };
    const std::string pname = name_ + " pair (" + std::to_string(pt.i) + "," + std::to_string(pt.j) + ")";
    pair_mdp_i_.push_back(base.with_rewards(rewards_of(pt.reward_i), pname, name_));
    pair_symmetric_.push_back(pt.reward_j == pt.reward_i);
    pair_mdp_j_.push_back(pair_symmetric_.back() ? pair_mdp_i_.back()
                                                 : base.with_rewards(rewards_of(pt.reward_j), pname, name_));
    pair_params_.push_back(SoftmaxParametrization::product(base.num_states(), {l0.num_actions(), l0.num_actions()}));
    pair_maps_.push_back(replication_map(*this, {pt.i, pt.j}));
  }
  for (int Sj : sizes) local_params_.push_back(SoftmaxParametrization::tabular(Sj, l0.num_actions()));
  param_ = SoftmaxParametrization::local_product(sizes, l0.num_actions());
}

const TabularMdp& FactoredModel::pair_mdp(int k, bool for_j) const {
  return for_j ? pair_mdp_j_[uz(k)] : pair_mdp_i_[uz(k)];
}

double FactoredModel::reward(int i, const int* next, double own_i) const {
  double r = own_i;
  for (int k : pairs_of_[uz(i)]) {
    const auto& pt = pairs_[uz(k)];
    const std::size_t c = uz(next[pt.i]) * uz(local_[uz(pt.j)].num_states()) + uz(next[pt.j]);
    r += pt.i == i ? pt.reward_i[c] : pt.reward_j[c];
  }
  return r;
}

template <class T>
SoftmaxPolicy<T> local_policy(const FactoredModel& model, const SoftmaxPolicy<T>& policy, int j) {
  check_policy(model, policy);
  const auto b = model.parametrization()->agent_blocks()[uz(j)];
  const auto& th = policy.theta();
  return SoftmaxPolicy<T>(model.local_parametrization(j),
                          std::vector<T>(th.begin() + b.offset, th.begin() + b.offset + b.size));
}

template <class T>
ExactAnalysis<T> analyze_agent(const FactoredModel& model, int i, const SoftmaxPolicy<T>& policy,
                               const AnalysisRequest& request) {
  check_policy(model, policy);
  if (i < 0 || i >= model.num_agents())
    throw InvalidInput(model.name(), "agent", "", std::to_string(i),
                       "0 <= i < n = " + std::to_string(model.num_agents()));
  ExactAnalysis<T> out;
  out.value = T(0.0);
  std::vector<T>* g = nullptr;
  if (request.gradient) {
    out.gradient.assign(uz(policy.num_params()), T(0.0));
    g = &out.gradient;
  }
  if (!request.fisher) {
    add_own_term(model, i, own_analysis(model, i, policy, g != nullptr, false), out.value, g);
  } else {
    // Every agent's chain for its occupancy and Fisher block; agent i's also gives its own term.
    const int A = model.num_actions();
    out.average_occupancy.assign(uz(model.num_local_states_total()), T(0.0));
    out.fisher.dim = policy.num_params();
    out.fisher.disjoint = true;
    for (int j = 0; j < model.num_agents(); ++j) {
      const auto an = own_analysis(model, j, policy, j == i && g != nullptr, true);
      if (j == i) add_own_term(model, i, an, out.value, g);
      const int o = model.state_offset(j);
      for (std::size_t s = 0; s < an.average_occupancy.size(); ++s)
        out.average_occupancy[uz(o) + s] = an.average_occupancy[s];
      for (auto blk : an.fisher.blocks) {
        blk.state += o;
        for (auto& x : blk.index) x += o * A;
        out.fisher.blocks.push_back(std::move(blk));
      }
    }
  }
  for (int k : model.pairs_of(i)) add_pair_term(model, k, model.pairs()[uz(k)].j == i, policy, out.value, g);
  return out;
}

template <class T>
FactoredObjective<T> team_objective(const FactoredModel& model, const SoftmaxPolicy<T>& policy) {
  check_policy(model, policy);
  const int n = model.num_agents();
  const std::size_t d = uz(policy.num_params());
  std::vector<T> value(uz(n), T(0.0));
  std::vector<std::vector<T>> grad(uz(n), std::vector<T>(d, T(0.0)));
  for (int j = 0; j < n; ++j)
    add_own_term(model, j, own_analysis(model, j, policy, true, false), value[uz(j)], &grad[uz(j)]);
  for (int k = 0; k < static_cast<int>(model.pairs().size()); ++k) {
    const auto& pt = model.pairs()[uz(k)];
    if (model.pair_symmetric(k)) {  // one analysis serves both agents
      T v(0.0);
      std::vector<T> gk(d, T(0.0));
      add_pair_term(model, k, false, policy, v, &gk);
      for (int a : {pt.i, pt.j}) {
        value[uz(a)] += v;
        for (std::size_t x = 0; x < d; ++x) grad[uz(a)][x] += gk[x];
      }
    } else {
      add_pair_term(model, k, false, policy, value[uz(pt.i)], &grad[uz(pt.i)]);
      add_pair_term(model, k, true, policy, value[uz(pt.j)], &grad[uz(pt.j)]);
    }
  }
  FactoredObjective<T> out;
  out.agent_values = value;
  out.value = T(0.0);
  out.gradient.assign(d, T(0.0));
  const T nn(static_cast<double>(n));
  for (int i = 0; i < n; ++i) {
    out.value += value[uz(i)] / nn;
    for (std::size_t x = 0; x < d; ++x) out.gradient[x] += grad[uz(i)][x] / nn;
  }
  return out;
}

CollaborativeModel joint_model(const FactoredModel& model, long long max_state_actions) {
  const int n = model.num_agents(), A = model.num_actions();
  long long S = 1, Aj = 1;
  for (int j = 0; j < n; ++j) {
    S *= model.local(j).num_states();
    Aj *= A;
    if (S * Aj > max_state_actions)
      throw InvalidInput(model.name(), "joint space", "", "more than " + std::to_string(max_state_actions),
                         "prod_j S_j * A^n <= " + std::to_string(max_state_actions) + " state-action pairs");
  }
  const auto decode = [&](long long code, bool states) {
    std::vector<int> v(uz(n));
    for (int j = n - 1; j >= 0; --j) {
      const int base = states ? model.local(j).num_states() : A;
      v[uz(j)] = static_cast<int>(code % base);
      code /= base;
    }
    return v;
  };
  MdpBuilder b(static_cast<int>(S), static_cast<int>(Aj), model.name() + " joint");
  std::vector<std::int64_t> k(uz(n));
  for (long long s = 0; s < S; ++s) {
    const auto pos = decode(s, true);
    for (long long a = 0; a < Aj; ++a) {
      const auto act = decode(a, false);
      // Every combination of the agents' row entries (agent 0 outermost: ascending next codes).
      for (int j = 0; j < n; ++j) k[uz(j)] = model.local(j).row_begin(pos[uz(j)], act[uz(j)]);
      while (true) {
        double p = 1.0;
        long long next = 0;
        for (int j = 0; j < n; ++j) {
          p *= model.local(j).probability(k[uz(j)]);
          next = next * model.local(j).num_states() + model.local(j).next_state(k[uz(j)]);
        }
        b.add(static_cast<int>(s), static_cast<int>(a), static_cast<int>(next), p, 0.0);
        int j = n - 1;
        for (; j >= 0; --j) {
          if (++k[uz(j)] < model.local(j).row_end(pos[uz(j)], act[uz(j)])) break;
          k[uz(j)] = model.local(j).row_begin(pos[uz(j)], act[uz(j)]);
        }
        if (j < 0) break;
      }
    }
  }
  std::vector<double> rho0(uz(S));
  for (long long s = 0; s < S; ++s) {
    const auto pos = decode(s, true);
    double p = 1.0;
    for (int j = 0; j < n; ++j) p *= model.local(j).initial_distribution()[uz(pos[uz(j)])];
    rho0[uz(s)] = p;
  }
  const TabularMdp joint =
      b.initial_distribution(std::move(rho0)).gamma(model.gamma()).horizon(model.horizon()).name(model.name()).build();
  // r_i of each stored entry, from its (s, a, s'): u_i of agent i's local entry plus the pair terms.
  std::vector<std::vector<double>> rewards(uz(n), std::vector<double>(uz(joint.num_entries())));
  for (long long s = 0; s < S; ++s) {
    const auto pos = decode(s, true);
    for (long long a = 0; a < Aj; ++a) {
      const auto act = decode(a, false);
      for (auto e = joint.row_begin(static_cast<int>(s), static_cast<int>(a));
           e < joint.row_end(static_cast<int>(s), static_cast<int>(a)); ++e) {
        const auto nx = decode(joint.next_state(e), true);
        for (int i = 0; i < n; ++i)
          rewards[uz(i)][uz(e)] =
              model.reward(i, nx.data(), model.local(i).transition_reward(pos[uz(i)], act[uz(i)], nx[uz(i)]));
      }
    }
  }
  return CollaborativeModel(joint, std::vector<int>(uz(n), A), std::move(rewards), model.name() + " (joint)");
}

std::vector<double> pair_parameters(const FactoredModel& model, int k, const std::vector<double>& theta) {
  return replicate(model.pair_replication(k), theta);
}

std::vector<double> joint_parameters(const FactoredModel& model, const std::vector<double>& theta) {
  return replicate(replication_map(model, all_agents(model)), theta);
}

std::vector<double> fold_joint_gradient(const FactoredModel& model, const std::vector<double>& joint_gradient) {
  std::vector<double> out(uz(model.parametrization()->num_params()), 0.0);
  fold(replication_map(model, all_agents(model)), joint_gradient, out);
  return out;
}

MDNPG_FACTORED_DECLARE(double, )
MDNPG_FACTORED_DECLARE(long double, )

}  // namespace mdnpg::tabular

#include "mdnpg/core/sampling.hpp"

namespace mdnpg::core {

double Trajectory::discounted_return(double gamma) const {
  double R = 0, g = 1;
  for (double r : rewards) {
    R += g * r;
    g *= gamma;
  }
  return R;
}

int sample_categorical(const double* p, int n, Rng& rng) {
  double total = 0;
  for (int i = 0; i < n; ++i) total += p[i];
  const double u = rng.uniform01() * total;
  double c = 0;
  int last = 0;
  for (int i = 0; i < n; ++i) {
    if (p[i] <= 0) continue;
    c += p[i];
    last = i;
    if (u < c) return i;
  }
  return last;  // u rounded up to the total: the last outcome of positive probability
}

namespace {
/// The transition entry of row (s, a) drawn by inverse CDF with one uniform (the last entry when
/// the uniform is not below the rounded partial sums).
std::int64_t draw_entry(const tabular::TabularMdp& mdp, int s, int a, Rng& rng) {
  const auto e = mdp.row_end(s, a);
  const double u = rng.uniform01();
  double c = 0;
  auto k = mdp.row_begin(s, a);
  for (; k < e - 1; ++k) {
    c += mdp.probability(k);
    if (u < c) break;
  }
  return k;
}
}  // namespace

Trajectory sample_trajectory(const tabular::TabularMdp& mdp, const tabular::PolicyTable<double>& pi, Rng& rng) {
  const int H = mdp.horizon();
  Trajectory t;
  t.states.resize(static_cast<std::size_t>(H) + 1);
  t.actions.resize(static_cast<std::size_t>(H));
  t.rewards.resize(static_cast<std::size_t>(H));
  const auto& rho0 = mdp.initial_distribution();
  int s = sample_categorical(rho0.data(), mdp.num_states(), rng);
  t.states[0] = s;
  for (int h = 0; h < H; ++h) {
    const int a = sample_categorical(pi.pi_row(s), mdp.num_actions(), rng);
    const auto k = draw_entry(mdp, s, a, rng);
    t.actions[static_cast<std::size_t>(h)] = a;
    t.rewards[static_cast<std::size_t>(h)] = mdp.reward(k);
    s = mdp.next_state(k);
    t.states[static_cast<std::size_t>(h) + 1] = s;
  }
  return t;
}

Trajectory sample_trajectory(const tabular::FactoredModel& model, int agent, const tabular::PolicyTable<double>& pi,
                             Rng& rng) {
  const int H = model.horizon(), n = model.num_agents(), A = model.num_actions();
  const auto un = static_cast<std::size_t>(n);
  Trajectory t;
  t.decisions_per_step = n;
  t.states.resize((static_cast<std::size_t>(H) + 1) * un);
  t.actions.resize(static_cast<std::size_t>(H) * un);
  t.rewards.resize(static_cast<std::size_t>(H));
  std::vector<int> s(un), next(un);
  for (int j = 0; j < n; ++j) {
    const auto& L = model.local(j);
    s[static_cast<std::size_t>(j)] = sample_categorical(L.initial_distribution().data(), L.num_states(), rng);
    t.states[static_cast<std::size_t>(j)] = model.state_offset(j) + s[static_cast<std::size_t>(j)];
  }
  for (int h = 0; h < H; ++h) {
    double own = 0;
    for (int j = 0; j < n; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      const auto& L = model.local(j);
      const int a = sample_categorical(pi.pi_row(model.state_offset(j) + s[uj]), A, rng);
      const auto k = draw_entry(L, s[uj], a, rng);
      t.actions[static_cast<std::size_t>(h) * un + uj] = a;
      next[uj] = L.next_state(k);
      if (j == agent) own = L.reward(k);
    }
    t.rewards[static_cast<std::size_t>(h)] = model.reward(agent, next.data(), own);
    s = next;
    for (int j = 0; j < n; ++j)
      t.states[(static_cast<std::size_t>(h) + 1) * un + static_cast<std::size_t>(j)] =
          model.state_offset(j) + s[static_cast<std::size_t>(j)];
  }
  return t;
}

}  // namespace mdnpg::core

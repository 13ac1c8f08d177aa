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
    const auto b = mdp.row_begin(s, a), e = mdp.row_end(s, a);
    const double u = rng.uniform01();
    double c = 0;
    auto k = b;
    for (; k < e - 1; ++k) {
      c += mdp.probability(k);
      if (u < c) break;
    }
    t.actions[static_cast<std::size_t>(h)] = a;
    t.rewards[static_cast<std::size_t>(h)] = mdp.reward(k);
    s = mdp.next_state(k);
    t.states[static_cast<std::size_t>(h) + 1] = s;
  }
  return t;
}

}  // namespace mdnpg::core

// Test support: small random models and parameters from a seed (project RNG, so the same
// instances everywhere), and the comparison helpers used with derived tolerances.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::test {

struct TinySpec {
  int S = 3, A = 2, H = 3;
  double gamma = 0.9;
  bool reward_on_next_state = true;
  double zero_fraction = 0.3;  ///< chance that an entry of P is exactly zero
  double reward_scale = 1.0;
};

/// A random tiny MDP: rows of P with exact zeros, r(s,a,s') (or r(s,a)) uniform in
/// [-reward_scale, reward_scale], rho0 random.
inline tabular::TabularMdp random_tiny_mdp(std::uint64_t seed, const TinySpec& sp = {}) {
  Rng rng(seed);
  tabular::MdpBuilder b(sp.S, sp.A, "tiny(seed=" + std::to_string(seed) + ")");
  for (int s = 0; s < sp.S; ++s)
    for (int a = 0; a < sp.A; ++a) {
      std::vector<double> p(static_cast<std::size_t>(sp.S));
      double sum = 0;
      for (auto& x : p) {
        x = rng.uniform01() < sp.zero_fraction ? 0.0 : rng.uniform(0.05, 1.0);
        sum += x;
      }
      if (sum == 0) {
        p[rng.uniform_int(static_cast<std::uint64_t>(sp.S))] = 1.0;
        sum = 1.0;
      }
      const double rsa = rng.uniform(-sp.reward_scale, sp.reward_scale);
      double used = 0;
      int last = -1;
      for (int t = 0; t < sp.S; ++t)
        if (p[static_cast<std::size_t>(t)] > 0) last = t;
      for (int t = 0; t < sp.S; ++t) {
        double q = p[static_cast<std::size_t>(t)] / sum;
        if (t == last) q = 1.0 - used;
        used += q;
        const double r = sp.reward_on_next_state ? rng.uniform(-sp.reward_scale, sp.reward_scale) : rsa;
        b.add(s, a, t, q, r);
      }
    }
  std::vector<double> rho(static_cast<std::size_t>(sp.S));
  double sum = 0;
  for (auto& x : rho) sum += (x = rng.uniform(0.1, 1.0));
  double used = 0;
  for (std::size_t s = 0; s < rho.size(); ++s) {
    rho[s] = (s + 1 == rho.size()) ? 1.0 - used : rho[s] / sum;
    used += rho[s];
  }
  return b.initial_distribution(rho).gamma(sp.gamma).horizon(sp.H).name("tiny").build();
}

inline std::vector<double> random_theta(std::uint64_t seed, std::size_t d, double scale = 1.5) {
  Rng rng(seed ^ 0x5eed5eedULL);
  std::vector<double> th(d);
  for (auto& x : th) x = rng.uniform(-scale, scale);
  return th;
}

/// max_i |a_i - b_i| / max(|b_i|, 1) (the mollified relative error).
template <class VA, class VB>
double max_mollified_error(const VA& a, const VB& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    e = std::max(e, tol::mollified_relative_error(static_cast<double>(a[i]), static_cast<double>(b[i])));
  if (a.size() != b.size()) return INFINITY;
  return e;
}

}  // namespace mdnpg::test

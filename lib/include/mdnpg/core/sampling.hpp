// Trajectory sampling tau ~ p(.|theta) (eq. `dist of tau`) from a TabularMdp under a softmax
// policy, with the project's RNG (bit-identical everywhere). The only randomness of the
// algorithms enters here.
#pragma once

#include <vector>

#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::core {

/// tau = (s^0, a^0, r^0, ..., s^{H-1}, a^{H-1}, r^{H-1}, s^H) with r^h = r(s^h, a^h, s^{h+1}).
struct Trajectory {
  std::vector<int> states;      ///< H + 1
  std::vector<int> actions;     ///< H
  std::vector<double> rewards;  ///< H
  /// R(tau) = sum_h gamma^h r^h.
  double discounted_return(double gamma) const;
};

/// Index drawn from a categorical distribution by inverse CDF with one uniform (probabilities
/// need not be normalised: the uniform is scaled by their sum).
int sample_categorical(const double* p, int n, Rng& rng);

/// One trajectory of the model's horizon under pi (given as its table of probabilities).
Trajectory sample_trajectory(const tabular::TabularMdp& mdp, const tabular::PolicyTable<double>& pi, Rng& rng);

}  // namespace mdnpg::core

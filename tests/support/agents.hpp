// Test support: n agents' tiny random models (support/models.hpp) under one tabular softmax.
#pragma once

#include <cstdint>

#include "mdnpg/core/agent_models.hpp"
#include "support/models.hpp"

namespace mdnpg::test {

/// Agent i's model is random_tiny_mdp(seed0 + i, spec); the parametrization is tabular(S, A).
inline core::AgentModels tiny_agent_models(int n, std::uint64_t seed0 = 300,
                                           TinySpec spec = {.S = 3, .A = 2, .H = 4, .gamma = 0.9}) {
  core::AgentModels m;
  for (int i = 0; i < n; ++i) m.mdps.push_back(random_tiny_mdp(seed0 + static_cast<std::uint64_t>(i), spec));
  m.parametrization = tabular::SoftmaxParametrization::tabular(spec.S, spec.A);
  return m;
}

}  // namespace mdnpg::test

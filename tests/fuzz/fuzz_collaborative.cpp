// The collaborative model reader (format mdnpg-collaborative-1, tabular/model_io.hpp): an accepted
// model has one agent per action size, and the product parametrisation sum_j A_j logits per state.
#include <cstdlib>

#include "fuzz_common.hpp"
#include "mdnpg/tabular/model_io.hpp"

MDNPG_FUZZ_TARGET({
  const auto m = mdnpg::tabular::parse_collaborative_json(in, "fuzz.json");
  long long sum = 0;
  for (int a : m.action_sizes()) sum += a;
  if (m.num_agents() != static_cast<int>(m.action_sizes().size()) ||
      m.parametrization()->num_params() != sum * m.num_states())
    std::abort();
})

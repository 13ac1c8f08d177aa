// The pinned JSON model reader (dense and sparse forms); an accepted model must write and read back.
#include <cstdlib>

#include "fuzz_common.hpp"
#include "mdnpg/tabular/model_io.hpp"

MDNPG_FUZZ_TARGET({
  const auto m = mdnpg::tabular::parse_mdp_json(in, "fuzz.json");
  const auto back = mdnpg::tabular::parse_mdp_json(mdnpg::tabular::write_mdp_json(m), "written.json");
  if (back.num_states() != m.num_states() || back.num_entries() != m.num_entries()) std::abort();
})

// W files: {"W"} dense, {"num_agents", "W_sparse"} and the released code's {"connectivity", "pi"};
// every shape, size and entry is checked by the reader.
#include "fuzz_common.hpp"
#include "mdnpg/core/graph/io.hpp"
#include "mdnpg/tabular/json_input.hpp"

MDNPG_FUZZ_TARGET({
  const auto f = mdnpg::graph::parse_matrix_json(mdnpg::parse_json_limited(in, "W.json"), "W.json");
  (void)f;
})

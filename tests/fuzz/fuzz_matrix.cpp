// W files: {"W"} dense, {"num_agents", "W_sparse"} and the released code's {"connectivity", "pi"};
// every shape, size and entry is checked by the reader.
#include "fuzz_common.hpp"
#include "mdnpg/core/graph/io.hpp"

MDNPG_FUZZ_TARGET({
  const auto f = mdnpg::graph::parse_matrix_text(in, "W.json");
  (void)f;
})

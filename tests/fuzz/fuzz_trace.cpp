// Run traces (mdnpg run --trace): an accepted trace must export to CSV and JSON.
#include "fuzz_common.hpp"
#include "mdnpg/core/trace.hpp"

MDNPG_FUZZ_TARGET({
  const auto t = mdnpg::core::parse_trace(in, "fuzz.trace");
  (void)mdnpg::core::trace_to_csv(t);
  (void)mdnpg::core::trace_to_json(t);
})

// The rate study's cell files (DIR/cells/*.json, read back on a rerun), the record part.
#include "fuzz_common.hpp"
#include "mdnpg/reports/input_error.hpp"
#include "mdnpg/tabular/json_input.hpp"
#include "mdnpg/verify/rate_io.hpp"

MDNPG_FUZZ_TARGET({
  try {
    mdnpg::verify::cell_from_json(mdnpg::parse_json_limited(in, "cell.json"));
  } catch (const mdnpg::reports::ReportInputError&) {
  }
})

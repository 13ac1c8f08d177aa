// The rate study's cell files (DIR/cells/*.json, read back on a rerun), the record part.
#include "fuzz_common.hpp"
#include "mdnpg/reports/input_error.hpp"
#include "mdnpg/tabular/json_input.hpp"
#include "mdnpg/verify/rate_io.hpp"

MDNPG_FUZZ_TARGET({
  nlohmann::json j;
  try {
    j = mdnpg::parse_json_limited(in, "cell.json");
  } catch (const nlohmann::json::exception&) {
    return 0;  // not JSON: the sweep's read_cell treats the cell as unfinished and runs it again
  }
  try {
    mdnpg::verify::cell_from_json(j);
  } catch (const mdnpg::reports::ReportInputError&) {
  }
})

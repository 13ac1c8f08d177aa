// Parameter files theta (S = 3, A = 2, the size a file must match).
#include "fuzz_common.hpp"
#include "mdnpg/tabular/model_io.hpp"

MDNPG_FUZZ_TARGET({ mdnpg::tabular::parse_theta_json(in, "theta.json", 3, 2); })

// Cassandra's MDP format (with the horizon mdnpg requires beside it).
#include "fuzz_common.hpp"
#include "mdnpg/tabular/model_io.hpp"

MDNPG_FUZZ_TARGET({ mdnpg::tabular::parse_cassandra(in, "fuzz.mdp", 5); })

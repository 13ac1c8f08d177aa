// Edge lists ("i j" per line, '#' comments).
#include "fuzz_common.hpp"
#include "mdnpg/core/graph/io.hpp"

MDNPG_FUZZ_TARGET({ mdnpg::graph::parse_edge_list(in, "edges.txt"); })

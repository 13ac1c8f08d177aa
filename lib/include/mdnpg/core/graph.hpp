// mdnpg::graph -- communication graphs, mixing matrices W and the paper's spectral quantity
//   rho = || W - (1/n) 1 1^T ||_2   (eq. `def rho`; Assumption `assumption 6`: W doubly stochastic)
// for any W at any scale: topologies and random graphs (topology.hpp), weight schemes
// (weights.hpp), W's validation (matrix.hpp), structure, spectrum and consensus contraction by a
// dense exact engine or a matrix-free Lanczos engine (analysis.hpp), and files (io.hpp).
// Definitions, engines and readings of the paper: lib/GRAPHS.md.
#pragma once

#include "mdnpg/core/graph/analysis.hpp"
#include "mdnpg/core/graph/io.hpp"
#include "mdnpg/core/graph/matrix.hpp"
#include "mdnpg/core/graph/tolerance.hpp"
#include "mdnpg/core/graph/topology.hpp"
#include "mdnpg/core/graph/weights.hpp"

// Private interface between the engines of spectral_analysis (spectral.cpp: dense and sparse;
// circulant.cpp: the structured engine for circulant W).
#pragma once

#include "mdnpg/core/graph/analysis.hpp"

namespace mdnpg::graph::detail {

/// The certified upper bound of analysis.hpp's identity 3, rounded up (O(nnz)).
double rho_upper_bound(const SparseMatrix& W);
/// Bitwise W = W^T.
bool exactly_symmetric(const SparseMatrix& W);
/// The circulant engine (analysis.hpp, CirculantSymbol): rho, spectral radius and SLEM from the
/// symbol, certified by the Fourier mode of the extreme eigenvalue.
SpectralReport circulant_engine(const SparseMatrix& W, const CirculantSymbol& c, const SpectralOptions& o,
                                bool symmetric);

}  // namespace mdnpg::graph::detail

// Private interface between the engines of spectral_analysis (spectral.cpp: dense and sparse;
// circulant.cpp: the structured engine for circulant W).
#pragma once

#include "mdnpg/core/graph/analysis.hpp"

namespace mdnpg::graph::detail {

/// The certified upper bound of analysis.hpp's identity 3, rounded up (O(nnz)).
double rho_upper_bound(const SparseMatrix& W);
/// Bitwise W = W^T.
bool exactly_symmetric(const SparseMatrix& W);
/// B x = W x - mean(x) 1 (B = W - J/n applied matrix-free; the mean is a pairwise sum).
Eigen::VectorXd centred_product(const SparseMatrix& W, const Eigen::VectorXd& x);
/// The certified lower bound of rho from any vector u with ratio = ||B u|| / ||u|| (B u by
/// centred_product): ratio <= ||B||_2, less the rounding of computing it
/// (tol::consensus_residual_error for B u, plus n u ratio for the two norms); at least 0.
double certified_rho_lower(const SparseMatrix& W, double ratio);
/// The circulant engine (analysis.hpp, CirculantSymbol): rho, spectral radius and SLEM from the
/// symbol, certified by the Fourier mode of the extreme eigenvalue.
SpectralReport circulant_engine(const SparseMatrix& W, const CirculantSymbol& c, const SpectralOptions& o,
                                bool symmetric);

}  // namespace mdnpg::graph::detail

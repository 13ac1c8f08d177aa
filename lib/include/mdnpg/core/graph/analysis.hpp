// Analysis of any mixing matrix W: structural checks (O(nnz)), the paper's
//   rho := || W - (1/n) 1 1^T ||_2                     (eq. `def rho`, Assumption `assumption 6`)
// by one of two engines, the spectral radius of W - J/n and the second-largest eigenvalue modulus
// (SLEM) of W (which differ from rho for non-symmetric W), 1 - rho^2, the consensus contraction
// seen when W is applied, and why rho = 1 when it is.
//
// Identities used (B = W - J/n, J = 1 1^T):
//  * B x = W x - mean(x) 1 and B^T y = W^T y - mean(y) 1: J is never formed.
//  * If W 1 = 1, spec(B) = spec(W) with one eigenvalue 1 replaced by 0, so for W >= 0 (where 1 is
//    the largest modulus) the spectral radius of B is the SLEM of W; B is normal when W is
//    symmetric, so then both equal rho.
//  * For any W, with e_r = W 1 - 1, e_c = W^T 1 - 1 and P = I - J/n,
//    B = P W P + (1 e_c^T + e_r 1^T)/n - (1^T e_r) J/n^2, hence
//    rho <= ||W||_2 + (||e_c|| + 2 ||e_r||)/sqrt(n) <= sqrt(||W||_1 ||W||_inf) + (...): the
//    certified upper bound of the sparse engine (= 1 for a non-negative doubly stochastic W).
//  * For non-negative doubly stochastic W, B^T B = W^T W - J/n and W^T W is symmetric,
//    stochastic and PSD, so rho < 1 iff W^T W is irreducible ("gram_irreducible"): the structural
//    reason behind every rho = 1 of such a W (a disconnected graph, a periodic W, a permutation).
#pragma once

#include <complex>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mdnpg/core/graph/matrix.hpp"
#include "mdnpg/core/graph/topology.hpp"

namespace mdnpg::graph {

/// Largest n for which the auto engine is dense, and for which W is printed densely.
inline constexpr int kDenseLimit = 2000;

// ------------------------------------------------------------------------------------------
// Structure (O(nnz), exact up to the documented tolerances).

struct StructureReport {
  int n = 0;
  std::int64_t nnz = 0;
  bool nonnegative = true;
  double min_entry = 0;
  /// W 1 = 1 (within tol::unit_sum per row). As in the paper's "doubly stochastic, i.e. W 1 = 1
  /// and 1^T W = 1^T", stochasticity here is about the sums only; nonnegativity is its own flag.
  bool row_stochastic = false;
  bool column_stochastic = false;
  bool doubly_stochastic = false;
  double max_row_sum_error = 0;     ///< max_i |sum_j W_ij - 1|
  double max_column_sum_error = 0;  ///< max_j |sum_i W_ij - 1|
  bool symmetric = false;           ///< |W_ij - W_ji| <= tol::symmetric_pair for all pairs
  bool exactly_symmetric = false;   ///< bitwise W = W^T (the engines' symmetric path)
  double max_asymmetry = 0;         ///< max |W_ij - W_ji|
  /// Off-diagonal support inside the given graph's edges (the diagonal is always allowed:
  /// N(i) contains i). Empty when no graph was given.
  std::optional<bool> support_in_graph;
  std::int64_t entries_outside_graph = 0;
  /// The support graph of W (i ~ j iff W_ij != 0 or W_ji != 0, i != j) is connected.
  bool connected = false;
  int num_components = 0;
  /// W irreducible (its directed support strongly connected), its period (gcd of cycle lengths;
  /// 0 if reducible), and primitive = irreducible with period 1 (for W >= 0: some W^k > 0).
  bool strongly_connected = false;
  int period = 0;
  bool primitive = false;
  /// W^T W irreducible (columns linked through shared rows), and its number of classes.
  bool gram_irreducible = false;
  int gram_components = 0;
  bool positive_diagonal = false;
  int max_row_entries = 0;                           ///< max stored entries in a row
  double norm_1 = 0, norm_inf = 0;                   ///< ||W||_1 (max column abs sum), ||W||_inf (max row abs sum)
  double row_error_norm = 0, column_error_norm = 0;  ///< ||W 1 - 1||_2, ||W^T 1 - 1||_2
};

/// `graph` (optional) is the communication graph W is meant to live on.
StructureReport check_structure(const SparseMatrix& W, const Graph* graph = nullptr);

// ------------------------------------------------------------------------------------------
// Spectrum.

/// Dense: Eigen on the n x n matrix. Sparse: matrix-free Lanczos/Arnoldi (Spectra). Circulant: the
/// closed-form spectrum of a circulant W (CirculantSymbol below). Auto: dense for n <= dense_limit,
/// else circulant when W is circulant, else sparse.
enum class Engine { Dense, Sparse, Auto, Circulant };
/// "dense", "sparse", "auto", "circulant"; throws InvalidInput(source, "engine", ...).
Engine parse_engine(const std::string& name, const std::string& source = "--engine");
std::string engine_name(Engine e);

enum class SolveStatus {
  Direct,        ///< dense factorisation: exact up to tol::dense_spectral
  Converged,     ///< Lanczos/Arnoldi met its residual tolerance
  NotConverged,  ///< iteration limit reached: the value is the best Ritz value, with its residual
  Identity,      ///< taken from another estimate by an exact identity (named in `method`)
};
std::string status_name(SolveStatus s);

/// One spectral quantity and how it was obtained. Never a silent unconverged value.
struct Estimate {
  double value = 0;  ///< NaN (JSON null) only if Arnoldi broke down; `method` says so
  SolveStatus status = SolveStatus::Direct;
  std::string method;        ///< e.g. "lanczos on W - J/n", "dense SVD of W - J/n"
  int restarts = 0;          ///< Spectra's restart iterations
  std::int64_t matvecs = 0;  ///< products with W (or W^T)
  /// Residual ||A u - theta u|| / ||u|| of the returned Ritz pair of the operator A the method
  /// iterates on (sparse engine), recomputed from the vector; 0 for dense and identities.
  double residual = 0;
  /// |value - exact| <= error_bound: rigorous up to rounding for dense (tol::dense_spectral);
  /// for Lanczos it is the residual bound, valid if the Ritz value approximates the extreme
  /// eigenvalue (the one Lanczos converges to first from a random start; not a proof).
  /// Empty for eigenvalues of a non-normal matrix (no a-priori forward bound).
  std::optional<double> error_bound;
};

struct SpectralOptions {
  Engine engine = Engine::Auto;
  int dense_limit = kDenseLimit;  ///< auto: dense iff n <= dense_limit
  double tolerance = 1e-10;       ///< Spectra's relative residual tolerance
  /// Spectra's maxit; 0: automatic, min(1000, max(20, 5e8 / (n ncv))) -- a work budget, since
  /// every restart costs ~ n ncv (about 20 s at n = 10^6 on one core).
  int max_restarts = 0;
  int krylov_dimension = 0;    ///< Spectra's ncv (0: 30, or 20 for n > 2e5; at most n)
  std::uint64_t seed = 1;      ///< start vector of Lanczos/Arnoldi
  bool compute_extras = true;  ///< also the spectral radius of W - J/n and the SLEM of W
};

struct SpectralReport {
  Engine engine = Engine::Dense;  ///< the engine that ran (never Auto)
  Estimate rho;                   ///< ||W - J/n||_2
  /// Certified bracket of rho: dense rho -+ error_bound; sparse: ||B u|| / ||u|| for the returned
  /// vector u less its rounding (a lower bound for any u) and the norm bound of the header,
  /// rounded up (an upper bound). Holds whether or not Lanczos converged.
  double rho_lower = 0, rho_upper = 0;
  std::optional<Estimate> spectral_radius;  ///< of W - J/n
  /// The second entry of W's eigenvalue moduli sorted decreasingly (0 for n = 1). For W >= 0
  /// with W 1 = 1 the first is 1 (Perron) and this is the spectral radius of W - J/n.
  std::optional<Estimate> slem;
  double one_minus_rho_squared = 0;  ///< (1 - rho)(1 + rho), from the estimate
  /// 1 - rho^2 over the certified bracket: [1 - rho_upper^2, 1 - rho_lower^2] (the lower end is
  /// negative when the bracket reaches past 1). When Lanczos cannot resolve the gap (a ring of
  /// 10^6 agents: 1 - rho ~ 1e-11), only this bracket is meaningful.
  double one_minus_rho_squared_lower = 0, one_minus_rho_squared_upper = 0;
  /// Dense engine only: eigenvalues of W by decreasing modulus (ties by decreasing real part),
  /// singular values of W - J/n decreasing.
  std::vector<std::complex<double>> eigenvalues;
  std::vector<double> singular_values;
};

/// rho and (with compute_extras) the spectral radius and SLEM. Precondition: W square, finite.
SpectralReport spectral_analysis(const SparseMatrix& W, const SpectralOptions& options = {});

/// Circulant structure on one or two levels. With the index read as i = i1 m2 + i2 (0 <= i1 < m1,
/// 0 <= i2 < m2; one level: m1 = 1, m2 = n), W is circulant when
///   W_ij = c((j1 - i1) mod m1, (j2 - i2) mod m2)   for all i, j,
/// bitwise (stored zeros ignored): the ring and, row-major, the torus with uniform, max-degree or
/// Metropolis weights. Such a W is normal (it commutes with its transpose), with eigenvectors
/// e_k(j) = exp(2 pi i (k1 j1 / m1 + k2 j2 / m2)) and eigenvalues
///   lambda_k = sum_d c(d) exp(2 pi i (k1 d1 / m1 + k2 d2 / m2)),   k = (k1, k2);
/// J/n is circulant too (symbol 1/n) and maps e_k to 0 for k != 0, so B = W - J/n has the
/// eigenvalues lambda_k (k != 0) and lambda_0 - 1 on e_0 = 1, and, B being normal,
///   rho = ||B||_2 = max(|lambda_0 - 1|, max_{k != 0} |lambda_k|)        (eq. `def rho`).
struct CirculantSymbol {
  Eigen::Index m1 = 1, m2 = 0;  ///< the levels, m1 m2 = n
  struct Term {
    Eigen::Index d1 = 0, d2 = 0;  ///< the offset (j1 - i1 mod m1, j2 - i2 mod m2)
    double c = 0;                 ///< its weight
  };
  std::vector<Term> terms;  ///< the nonzero entries of row 0, by increasing column
};
/// The symbol of W when W is circulant: one level tried first, then two levels for each
/// factorisation n = m1 m2 (2 <= m1 <= n/2, increasing m1); nullopt otherwise. O(nnz) per
/// factorisation tried (a mismatch usually shows in the first rows).
std::optional<CirculantSymbol> circulant_symbol(const SparseMatrix& W);

// ------------------------------------------------------------------------------------------
// Consensus contraction: x_0 uniform in [0,1)^n from `seed` (mean ~ 1/2, so the non-consensus
// part of a non-row-stochastic W shows), x_{t+1} = W x_t, ratio_t = ||W x_t - mean(x_t) 1|| /
// ||x_t - mean(x_t) 1||, the quantity bounded by rho in the paper's consensus lemmas when W 1 = 1.

struct ContractionReport {
  int steps = 0;                    ///< ratios measured (stops early at consensus, see tolerance.hpp)
  double worst_ratio = 0;           ///< max_t ratio_t
  double geometric_mean_ratio = 0;  ///< (prod_t ratio_t)^(1/steps): tends to the spectral radius
  double tolerance = 0;             ///< tol::consensus_ratio(worst_ratio)
  /// worst_ratio <= rho + rho.error_bound + tolerance.
  bool within_rho = true;
};

ContractionReport consensus_contraction(const SparseMatrix& W, const Estimate& rho, int steps, std::uint64_t seed);

// ------------------------------------------------------------------------------------------
// Everything.

struct AnalysisOptions {
  SpectralOptions spectral{};
  int contraction_steps = 50;
  std::uint64_t seed = 1;  ///< contraction start (the spectral start uses spectral.seed)
};

struct Analysis {
  StructureReport structure;
  SpectralReport spectral;
  ContractionReport contraction;
  /// rho < 1: decided structurally for non-negative doubly stochastic W (gram_irreducible),
  /// numerically otherwise (rho_upper < 1 / rho_lower >= 1); empty when undecided.
  std::optional<bool> rho_below_one;
  /// "structural" (W >= 0 doubly stochastic: rho < 1 iff W^T W irreducible), "numerical"
  /// (the certified bracket), or "" (undecided).
  std::string rho_below_one_basis;
  /// Why rho >= 1 (or may be): empty when rho < 1 is established.
  std::string rho_explanation;
};

Analysis analyze(const SparseMatrix& W, const Graph* graph, const AnalysisOptions& options = {});

/// rho = ||W - J/n||_2 (eq. `def rho`) of a small dense W by a Jacobi SVD of W - J/n: the route
/// of the proof checks, the rate cells and the demos (n up to a few hundred). `analyze` is the
/// certified engine for any size; the two agree to the bracket `analyze` reports.
double rho_dense(const Eigen::MatrixXd& W);

}  // namespace mdnpg::graph

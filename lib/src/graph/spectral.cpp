// The spectral engines (analysis.hpp, spectral_analysis): dense (Eigen, exact up to rounding) and
// sparse (Spectra's implicitly restarted Lanczos / Arnoldi on matrix-free operators; J is never
// formed).
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <Spectra/GenEigsSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <tuple>

#include "mdnpg/core/graph/analysis.hpp"
#include "pairwise_sum.hpp"
#include "spectral_internal.hpp"
#include "mdnpg/core/graph/tolerance.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::graph {
namespace {

using Eigen::Index;
using Vec = Eigen::VectorXd;
using Cplx = std::complex<double>;

using detail::pairwise_sum;

/// B = W - J/n applied matrix-free: B x = W x - mean(x) 1 (and B^T y = W^T y - mean(y) 1).
class CentredOp {
 public:
  using Scalar = double;
  explicit CentredOp(const SparseMatrix& A) : A_(A) {}
  Index rows() const { return A_.rows(); }
  Index cols() const { return A_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Index n = A_.rows();
    Eigen::Map<const Vec> x(x_in, n);
    Eigen::Map<Vec> y(y_out, n);
    const double mean = pairwise_sum(x_in, n) / static_cast<double>(n);
    y.noalias() = A_ * x;
    y.array() -= mean;
    ++count_;
  }
  std::int64_t count() const { return count_; }

 private:
  const SparseMatrix& A_;
  mutable std::int64_t count_ = 0;
};

/// M = B^T B = (W - J/n)^T (W - J/n) applied matrix-free through W and W^T.
class GramOp {
 public:
  using Scalar = double;
  GramOp(const SparseMatrix& W, const SparseMatrix& Wt) : B_(W), Bt_(Wt), tmp_(W.rows()) {}
  Index rows() const { return B_.rows(); }
  Index cols() const { return B_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    B_.perform_op(x_in, tmp_.data());
    Bt_.perform_op(tmp_.data(), y_out);
  }
  std::int64_t count() const { return B_.count() + Bt_.count(); }

 private:
  CentredOp B_, Bt_;
  mutable Vec tmp_;
};

/// W itself as an operator (for the SLEM of W).
class PlainOp {
 public:
  using Scalar = double;
  explicit PlainOp(const SparseMatrix& A) : A_(A) {}
  Index rows() const { return A_.rows(); }
  Index cols() const { return A_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Vec> x(x_in, A_.cols());
    Eigen::Map<Vec> y(y_out, A_.rows());
    y.noalias() = A_ * x;
    ++count_;
  }
  std::int64_t count() const { return count_; }

 private:
  const SparseMatrix& A_;
  mutable std::int64_t count_ = 0;
};

template <class Op>
Vec apply(const Op& op, const Vec& x) {
  Vec y(x.size());
  op.perform_op(x.data(), y.data());
  return y;
}

/// Spectra's symmetric solver with access to the current Ritz pairs, converged or not (Spectra
/// returns only converged ones; we never report a value without its residual instead).
template <class Op>
class SymSolver : public Spectra::SymEigsSolver<Op> {
 public:
  SymSolver(Op& op, Index nev, Index ncv) : Spectra::SymEigsSolver<Op>(op, nev, ncv) {}
  /// The k-th Ritz pair (0-based) by decreasing |theta| (magnitude) or decreasing theta.
  std::pair<double, Vec> ritz_pair(int k, bool by_magnitude) const {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(this->m_fac.matrix_H());
    const Vec& ev = es.eigenvalues();
    std::vector<Index> idx(static_cast<std::size_t>(ev.size()));
    for (Index i = 0; i < ev.size(); ++i) idx[static_cast<std::size_t>(i)] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](Index a, Index b) {
      return by_magnitude ? std::abs(ev(a)) > std::abs(ev(b)) : ev(a) > ev(b);
    });
    const Index c = idx[static_cast<std::size_t>(k)];
    return {ev(c), this->m_fac.matrix_V() * es.eigenvectors().col(c)};
  }
};

/// Spectra's general (Arnoldi) solver with the same access; Ritz values by decreasing modulus.
template <class Op>
class GenSolver : public Spectra::GenEigsSolver<Op> {
 public:
  GenSolver(Op& op, Index nev, Index ncv) : Spectra::GenEigsSolver<Op>(op, nev, ncv) {}
  std::pair<Cplx, Eigen::VectorXcd> ritz_pair(int k) const {
    Eigen::EigenSolver<Eigen::MatrixXd> es(this->m_fac.matrix_H());
    const Eigen::VectorXcd ev = es.eigenvalues();
    std::vector<Index> idx(static_cast<std::size_t>(ev.size()));
    for (Index i = 0; i < ev.size(); ++i) idx[static_cast<std::size_t>(i)] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](Index a, Index b) {
      if (std::abs(ev(a)) != std::abs(ev(b))) return std::abs(ev(a)) > std::abs(ev(b));
      return ev(a).imag() > ev(b).imag();
    });
    const Index c = idx[static_cast<std::size_t>(k)];
    return {ev(c), this->m_fac.matrix_V().template cast<Cplx>() * es.eigenvectors().col(c)};
  }
};

Vec start_vector(Index n, std::uint64_t seed) {
  Rng rng(seed);
  Vec v(n);
  for (Index i = 0; i < n; ++i) v(i) = rng.uniform01() - 0.5;
  return v;
}

Index krylov_dim(const SpectralOptions& o, Index n, Index minimum) {
  const Index want = o.krylov_dimension > 0 ? o.krylov_dimension : (n <= 200000 ? 30 : 20);
  return std::min(n, std::max(want, minimum));
}

/// Spectra's restarts cost ~ n ncv vector operations each (the kept half of the basis is
/// recombined column by column): the automatic limit spends ~5e8 n-vector entries per solve
/// (a few seconds to ~20 s on one core at n = 10^6), capped by Spectra's default 1000.
int restart_limit(const SpectralOptions& o, Index n, Index ncv) {
  if (o.max_restarts > 0) return o.max_restarts;
  const double budget = 5e8 / (static_cast<double>(n) * static_cast<double>(ncv));
  return static_cast<int>(std::clamp(budget, 20.0, 1000.0));
}

void check_options(const SpectralOptions& o) {
  if (!(o.tolerance > 0.0 && o.tolerance < 1.0))
    throw InvalidInput("--tol", "tolerance", "", format_value(o.tolerance), "0 < tol < 1");
  if (o.max_restarts < 0)
    throw InvalidInput("--max-restarts", "max_restarts", "", std::to_string(o.max_restarts), ">= 0 (0 = automatic)");
  if (o.krylov_dimension < 0)
    throw InvalidInput("--krylov", "krylov_dimension", "", std::to_string(o.krylov_dimension), ">= 0 (0 = automatic)");
}

SolveStatus status_of(Spectra::CompInfo info) {
  return info == Spectra::CompInfo::Successful ? SolveStatus::Converged : SolveStatus::NotConverged;
}

/// Largest-magnitude (or largest) eigenvalue of a symmetric operator by restarted Lanczos:
/// returns the Rayleigh quotient of the final Ritz vector and its recomputed residual.
template <class Op>
Estimate lanczos(const Op& op_in, int nev, int which, bool by_magnitude, const SpectralOptions& o,
                 const std::string& method, double* rayleigh = nullptr, Vec* vector = nullptr) {
  Op op = op_in;
  const Index n = op.rows();
  const Index ncv = krylov_dim(o, n, 2 * nev + 1);
  SymSolver<Op> solver(op, nev, ncv);
  const Vec v0 = start_vector(n, o.seed);
  solver.init(v0.data());
  std::string failure;
  Vec u;
  try {
    solver.compute(by_magnitude ? Spectra::SortRule::LargestMagn : Spectra::SortRule::LargestAlge,
                   restart_limit(o, n, ncv), o.tolerance);
    u = solver.ritz_pair(which, by_magnitude).second;
  } catch (const std::exception& x) {
    // Spectra gives up on a broken-down factorisation; report the start vector's Rayleigh
    // quotient (still a valid lower bound) as not converged, with the reason.
    failure = x.what();
    u = v0;
  }
  const double uu = u.squaredNorm();
  const Vec Au = apply(op, u);
  const double rq = u.dot(Au) / uu;
  Estimate e;
  e.value = rq;
  e.status = failure.empty() ? status_of(solver.info()) : SolveStatus::NotConverged;
  e.method = failure.empty() ? method : method + " (Spectra failed: " + failure + "; start vector's Rayleigh quotient)";
  e.restarts = static_cast<int>(solver.num_iterations());
  e.matvecs = op.count();
  e.residual = (Au - rq * u).norm() / std::sqrt(uu);
  if (rayleigh) *rayleigh = rq;
  if (vector) *vector = u;
  return e;
}

/// The k-th largest-modulus eigenvalue of a general operator by restarted Arnoldi (modulus).
template <class Op>
Estimate arnoldi(const Op& op_in, int nev, int which, const SpectralOptions& o, const std::string& method) {
  Op op = op_in;
  const Index n = op.rows();
  const Index ncv = krylov_dim(o, n, 2 * nev + 1);
  GenSolver<Op> solver(op, nev, ncv);
  const Vec v0 = start_vector(n, o.seed);
  solver.init(v0.data());
  Cplx theta;
  Eigen::VectorXcd u;
  try {
    solver.compute(Spectra::SortRule::LargestMagn, restart_limit(o, n, ncv), o.tolerance);
    std::tie(theta, u) = solver.ritz_pair(which);
  } catch (const std::exception& x) {
    Estimate e;  // no eigenvalue estimate without a factorisation: say so, with no value
    e.value = std::numeric_limits<double>::quiet_NaN();
    e.status = SolveStatus::NotConverged;
    e.method = method + " (Spectra failed: " + std::string(x.what()) + "; no value)";
    e.matvecs = op.count();
    e.residual = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  // Residual of the complex Ritz pair: B (a + i b) = B a + i B b.
  const Vec a = u.real(), b = u.imag();
  const Vec Aa = apply(op, a), Ab = apply(op, b);
  const Eigen::VectorXcd Au = Aa.cast<Cplx>() + Cplx(0, 1) * Ab.cast<Cplx>();
  Estimate e;
  e.value = std::abs(theta);
  e.status = status_of(solver.info());
  e.method = method;
  e.restarts = static_cast<int>(solver.num_iterations());
  e.matvecs = op.count();
  e.residual = (Au - theta * u).norm() / u.norm();
  return e;
}

}  // namespace

namespace detail {

/// The certified upper bound of the header: rho <= sqrt(||W||_1 ||W||_inf) + (||e_c|| + 2||e_r||)/sqrt(n),
/// also rho <= sqrt(||B||_1 ||B||_inf) with the row/column abs sums of B = W - J/n in O(nnz).
double rho_upper_bound(const SparseMatrix& W) {
  const Index n = W.rows();
  const double inv = 1.0 / static_cast<double>(n);
  Vec row_abs = Vec::Zero(n), col_abs = Vec::Zero(n), brow = Vec::Zero(n), bcol = Vec::Zero(n);
  Vec row_sum = Vec::Zero(n), col_sum = Vec::Zero(n);
  Eigen::VectorXi row_cnt = Eigen::VectorXi::Zero(n), col_cnt = Eigen::VectorXi::Zero(n);
  for (Index i = 0; i < n; ++i)
    for (SparseMatrix::InnerIterator it(W, i); it; ++it) {
      const Index j = it.col();
      const double w = it.value();
      row_abs(i) += std::abs(w);
      col_abs(j) += std::abs(w);
      row_sum(i) += w;
      col_sum(j) += w;
      brow(i) += std::abs(w - inv);
      bcol(j) += std::abs(w - inv);
      ++row_cnt(i);
      ++col_cnt(j);
    }
  for (Index i = 0; i < n; ++i) {
    brow(i) += static_cast<double>(n - row_cnt(i)) * inv;  // the implicit zeros of W are -1/n in B
    bcol(i) += static_cast<double>(n - col_cnt(i)) * inv;
  }
  const double via_b = std::sqrt(brow.maxCoeff() * bcol.maxCoeff());
  const double er = (row_sum.array() - 1.0).matrix().norm(), ec = (col_sum.array() - 1.0).matrix().norm();
  const double via_w =
      std::sqrt(row_abs.maxCoeff() * col_abs.maxCoeff()) + (ec + 2.0 * er) / std::sqrt(static_cast<double>(n));
  // Rounding of these O(n)-term sums: a relative (n + 2) u, rounded up.
  return std::min(via_b, via_w) * (1.0 + (static_cast<double>(n) + 2.0) * tol::kUnitRoundoff);
}

bool exactly_symmetric(const SparseMatrix& W) {
  const SparseMatrix Wt = W.transpose();
  if (Wt.nonZeros() != W.nonZeros()) return false;
  for (Index i = 0; i < W.rows(); ++i) {
    SparseMatrix::InnerIterator a(W, i), b(Wt, i);
    for (; a && b; ++a, ++b)
      if (a.col() != b.col() || a.value() != b.value()) return false;
    if (a || b) return false;
  }
  return true;
}

Eigen::VectorXd centred_product(const SparseMatrix& W, const Eigen::VectorXd& x) { return apply(CentredOp(W), x); }

double certified_rho_lower(const SparseMatrix& W, double ratio) {
  const Index n = W.rows();
  double w_inf = 0.0;
  int max_row = 0;
  for (Index i = 0; i < n; ++i) {
    double a = 0.0;
    for (SparseMatrix::InnerIterator it(W, i); it; ++it) a += std::abs(it.value());
    w_inf = std::max(w_inf, a);
    max_row = std::max(max_row, static_cast<int>(W.outerIndexPtr()[i + 1] - W.outerIndexPtr()[i]));
  }
  const double slack =
      tol::consensus_residual_error(static_cast<std::size_t>(max_row), w_inf, static_cast<std::size_t>(n)) +
      static_cast<double>(n) * tol::kUnitRoundoff * ratio;
  return std::max(0.0, ratio - slack);
}

}  // namespace detail

namespace {
using detail::exactly_symmetric;
using detail::rho_upper_bound;

void sort_by_modulus(std::vector<Cplx>& v) {
  std::stable_sort(v.begin(), v.end(), [](const Cplx& a, const Cplx& b) {
    if (std::abs(a) != std::abs(b)) return std::abs(a) > std::abs(b);
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
}

SpectralReport dense_engine(const SparseMatrix& Ws, const SpectralOptions& o, bool symmetric) {
  SpectralReport r;
  r.engine = Engine::Dense;
  const Index n = Ws.rows();
  const Eigen::MatrixXd W = to_dense(Ws);
  const Eigen::MatrixXd B = W.array() - 1.0 / static_cast<double>(n);
  // Solver backward error, plus forming B: fl(W_ij - fl(1/n)) is within u |B_ij| + u/n of
  // W_ij - 1/n, i.e. ||dB||_2 <= ||dB||_F <= u (||B||_F + 1).
  const double frob = B.norm();
  const double err = tol::dense_spectral(static_cast<std::size_t>(n), frob) + tol::kUnitRoundoff * (frob + 1.0);
  r.rho.status = SolveStatus::Direct;
  r.rho.error_bound = err;
  if (symmetric) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eb(B, Eigen::EigenvaluesOnly);
    for (Index i = 0; i < n; ++i) r.singular_values.push_back(std::abs(eb.eigenvalues()(i)));
    r.rho.method = "dense symmetric eigenvalues of W - J/n";
  } else {
    Eigen::BDCSVD<Eigen::MatrixXd> svd(B);
    for (Index i = 0; i < n; ++i) r.singular_values.push_back(svd.singularValues()(i));
    r.rho.method = "dense SVD of W - J/n";
  }
  std::sort(r.singular_values.rbegin(), r.singular_values.rend());
  r.rho.value = r.singular_values.front();
  r.rho_lower = std::max(0.0, r.rho.value - err);
  r.rho_upper = r.rho.value + err;
  if (!o.compute_extras) return r;

  Estimate sr, sl;
  sr.status = sl.status = SolveStatus::Direct;
  if (symmetric) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ew(W, Eigen::EigenvaluesOnly);
    for (Index i = 0; i < n; ++i) r.eigenvalues.emplace_back(ew.eigenvalues()(i), 0.0);
    sr.value = r.rho.value;  // B symmetric, so normal: spectral radius = spectral norm
    sr.method = "dense symmetric eigenvalues of W - J/n";
    sr.error_bound = err;
    sl.method = "dense symmetric eigenvalues of W";
    sl.error_bound = tol::dense_spectral(static_cast<std::size_t>(n), W.norm());
  } else {
    Eigen::EigenSolver<Eigen::MatrixXd> eb(B, false), ew(W, false);
    double m = 0.0;
    for (Index i = 0; i < n; ++i) m = std::max(m, std::abs(eb.eigenvalues()(i)));
    sr.value = m;
    for (Index i = 0; i < n; ++i) r.eigenvalues.push_back(ew.eigenvalues()(i));
    sr.method = "dense eigenvalues of W - J/n (non-symmetric: backward error only)";
    sl.method = "dense eigenvalues of W (non-symmetric: backward error only)";
    // Eigenvalues of a non-normal matrix have no a-priori forward bound (a Jordan block of size
    // k turns a backward error e into e^(1/k)): error_bound stays empty.
  }
  sort_by_modulus(r.eigenvalues);
  sl.value = n >= 2 ? std::abs(r.eigenvalues[1]) : 0.0;
  r.spectral_radius = sr;
  r.slem = sl;
  return r;
}

SpectralReport sparse_engine(const SparseMatrix& W, const SpectralOptions& o, bool symmetric) {
  SpectralReport r;
  r.engine = Engine::Sparse;
  const Index n = W.rows();
  r.rho_upper = rho_upper_bound(W);
  // W - J/n vanishing to rounding (W = J/n up to the k u error of each stored entry): nothing
  // above the rounding level is left to find, and Lanczos on a rounding-noise operator breaks
  // down. Report the certified bracket [0, upper] instead.
  double w_inf = 0.0;
  for (Index i = 0; i < n; ++i) {
    double a = 0.0;
    for (SparseMatrix::InnerIterator it(W, i); it; ++it) a += std::abs(it.value());
    w_inf = std::max(w_inf, a);
  }
  const double negligible = 64.0 * static_cast<double>(n) * tol::kUnitRoundoff * std::max(1.0, w_inf);
  if (r.rho_upper <= negligible) {
    r.rho.value = r.rho_upper;
    r.rho.status = SolveStatus::Direct;
    r.rho.method = "norm bound: W - J/n vanishes to rounding, rho <= sqrt(||B||_1 ||B||_inf)";
    r.rho.error_bound = r.rho_upper;
    r.rho_lower = 0.0;
    if (o.compute_extras) {
      Estimate sr = r.rho;
      sr.method = "<= rho (W - J/n vanishes to rounding)";
      r.spectral_radius = sr;
    }
  } else {
    // rho^2 = lambda_max(B^T B): Lanczos on M = B^T B, applied as B^T (B x) (for symmetric W,
    // W^T = W). Preferred to Lanczos on B even for symmetric W: squaring folds the spectrum onto
    // [0, rho^2] and doubles the relative gap at its top, which is what decides restarted
    // Lanczos on clustered spectra (the ring: 1 - rho ~ 13/n^2); measured 2-10x more accurate
    // per restart on rings and tori.
    const SparseMatrix Wt = symmetric ? SparseMatrix() : SparseMatrix(W.transpose());
    double rq = 0.0;
    Vec u;
    r.rho = lanczos(GramOp(W, symmetric ? W : Wt), 1, 0, false, o, "lanczos on (W - J/n)^T (W - J/n)", &rq, &u);
    double t = std::max(rq, 0.0), res = r.rho.residual;
    const double sqrt_u = std::sqrt(tol::kUnitRoundoff);
    if (symmetric && t < sqrt_u) {
      // Small rho: squaring puts rho^2 near the rounding floor of M's products (~ u), i.e. rho
      // to ~ u / rho; Lanczos on B itself keeps it at ~ u. Here the spectrum is not clustered
      // at 1, so B converges well.
      Estimate b = lanczos(CentredOp(W), 1, 0, true, o, "lanczos on W - J/n (symmetric, small rho)", &rq, &u);
      b.matvecs += r.rho.matvecs;
      b.restarts += r.rho.restarts;
      r.rho = b;
      r.rho.value = std::abs(rq);
      // Some eigenvalue of B lies within the residual of rq; if it is the extreme one, so does rho.
      r.rho.error_bound = r.rho.residual;
    } else {
      r.rho.value = std::sqrt(t);
      // |rho^2 - t| <= res (if t approximates the top eigenvalue) => rho in [sqrt(t - res), sqrt(t + res)].
      r.rho.error_bound = std::max(std::sqrt(t + res) - std::sqrt(t), std::sqrt(t) - std::sqrt(std::max(t - res, 0.0)));
    }
    r.rho_lower = detail::certified_rho_lower(W, detail::centred_product(W, u).norm() / u.norm());
    r.rho.matvecs += 1;
  }
  r.rho_upper = std::max(r.rho_upper, r.rho_lower);
  if (!o.compute_extras) return r;

  if (r.spectral_radius) {
    // set above (negligible W - J/n)
  } else if (symmetric) {
    Estimate sr = r.rho;
    sr.status = SolveStatus::Identity;
    sr.method = "= rho (W - J/n is symmetric, hence normal)";
    sr.restarts = 0;
    sr.matvecs = 0;
    r.spectral_radius = sr;
  } else {
    r.spectral_radius = arnoldi(CentredOp(W), 1, 0, o, "arnoldi on W - J/n");
  }

  // SLEM of W. Non-negative, row-stochastic, symmetric W: spec(W - J/n) = spec(W) with 1
  // replaced by 0, and 1 is the largest modulus (Perron), so the SLEM is the spectral radius of
  // W - J/n (up to ||W 1 - 1||_2 / sqrt(n), Bauer-Fike on W). Signed W can have |lambda| > 1.
  Vec ones = Vec::Ones(n);
  const double er = (W * ones - ones).norm();
  const bool row_stochastic_exactly_enough = er <= tol::unit_sum(static_cast<std::size_t>(n), 1.0);
  bool nonnegative = true;
  for (Index k = 0; k < W.nonZeros(); ++k) nonnegative = nonnegative && W.valuePtr()[k] >= 0.0;
  if (symmetric && row_stochastic_exactly_enough && nonnegative) {
    Estimate sl = *r.spectral_radius;
    sl.status = SolveStatus::Identity;
    sl.method = "= spectral radius of W - J/n (W >= 0 symmetric with W 1 = 1)";
    if (sl.error_bound) sl.error_bound = *sl.error_bound + er / std::sqrt(static_cast<double>(n));
    sl.restarts = 0;
    sl.matvecs = 0;
    r.slem = sl;
  } else if (symmetric) {
    Estimate sl = lanczos(PlainOp(W), 2, 1, true, o, "lanczos on W, second |eigenvalue|");
    sl.value = std::abs(sl.value);
    sl.error_bound = sl.residual;
    r.slem = sl;
  } else if (n >= 5) {
    r.slem = arnoldi(PlainOp(W), 3, 1, o, "arnoldi on W, second |eigenvalue|");
  } else {
    // Arnoldi needs nev + 2 <= ncv <= n: for n < 5 take the dense eigenvalues of W (25 entries).
    Eigen::EigenSolver<Eigen::MatrixXd> ew(to_dense(W), false);
    std::vector<Cplx> ev(ew.eigenvalues().data(), ew.eigenvalues().data() + n);
    sort_by_modulus(ev);
    Estimate sl;
    sl.value = std::abs(ev[1]);
    sl.status = SolveStatus::Direct;
    sl.method = "dense eigenvalues of W (n < 5 is below Arnoldi's minimum)";
    r.slem = sl;
  }
  return r;
}

}  // namespace

Engine parse_engine(const std::string& name, const std::string& source) {
  if (name == "dense") return Engine::Dense;
  if (name == "sparse") return Engine::Sparse;
  if (name == "auto") return Engine::Auto;
  if (name == "circulant") return Engine::Circulant;
  throw InvalidInput(source, "engine", "", name, "one of dense, sparse, circulant, auto");
}

std::string engine_name(Engine e) {
  switch (e) {
    case Engine::Dense: return "dense";
    case Engine::Sparse: return "sparse";
    case Engine::Auto: return "auto";
    case Engine::Circulant: return "circulant";
  }
  return "?";
}

std::string status_name(SolveStatus s) {
  switch (s) {
    case SolveStatus::Direct: return "direct";
    case SolveStatus::Converged: return "converged";
    case SolveStatus::NotConverged: return "not-converged";
    case SolveStatus::Identity: return "identity";
  }
  return "?";
}

SpectralReport spectral_analysis(const SparseMatrix& W, const SpectralOptions& o) {
  check_options(o);
  if (W.rows() != W.cols() || W.rows() < 1)
    throw InvalidInput("W", "shape", "", std::to_string(W.rows()) + " x " + std::to_string(W.cols()),
                       "a square n x n matrix with n >= 1");
  const Index n = W.rows();
  Engine e = o.engine;
  std::optional<CirculantSymbol> circulant;
  if (e == Engine::Circulant || (e == Engine::Auto && n > o.dense_limit)) circulant = circulant_symbol(W);
  if (e == Engine::Circulant && !circulant)
    throw InvalidInput("W", "structure", "", "not circulant",
                       "W_ij = c((j1 - i1) mod m1, (j2 - i2) mod m2) for all i, j, on one level or two "
                       "(analysis.hpp, CirculantSymbol), for the circulant engine");
  if (e == Engine::Auto) e = n <= o.dense_limit ? Engine::Dense : circulant ? Engine::Circulant : Engine::Sparse;
  const bool sym = exactly_symmetric(W);
  SpectralReport r;
  if (e == Engine::Circulant) {
    r = detail::circulant_engine(W, *circulant, o, sym);
  } else if (e == Engine::Sparse && n >= 3) {
    r = sparse_engine(W, o, sym);
  } else {
    r = dense_engine(W, o, sym);
    if (e == Engine::Sparse) {
      r.engine = Engine::Sparse;
      r.rho.method += " (n < 3 is below Lanczos's minimum)";
    }
  }
  r.one_minus_rho_squared = (1.0 - r.rho.value) * (1.0 + r.rho.value);
  r.one_minus_rho_squared_lower = (1.0 - r.rho_upper) * (1.0 + r.rho_upper);
  r.one_minus_rho_squared_upper = (1.0 - r.rho_lower) * (1.0 + r.rho_lower);
  return r;
}

}  // namespace mdnpg::graph

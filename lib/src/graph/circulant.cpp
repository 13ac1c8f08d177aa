// The circulant engine of spectral_analysis (analysis.hpp, CirculantSymbol): the ring and the
// torus of a million agents in O(n * terms), exactly up to a derived rounding bound, where
// restarted Lanczos cannot resolve the gap (lib/GRAPHS.md, "Engines").
//
// Rounding of the symbol (u = 2^-53; all bounds are forward bounds on the computed numbers):
//  * table entries e^{2 pi i r / m} (0 <= r < m): the argument 2 pi (r / m) takes three
//    roundings (r / m, the constant 2 pi, the product: <= 3 u 2 pi = 18.9 u absolute) and
//    std::cos / std::sin add < 1 ulp: each part within 20 u, the complex entry within 28.3 u;
//  * a term c e1 e2: the product of two entries is within 28.3 + 28.3 + 3 < 60 u of the exact
//    unit number (complex multiplication: < sqrt(5) u), times c within another 2 u: 62 u |c|;
//  * the sum over the `terms` terms adds <= sqrt(2) terms u sum|c| (recursive complex summation),
//    and the modulus (std::abs, hypot) a relative 2 u.
// Hence every computed |lambda_k| is within e = (64 + 2 terms) u max(1, sum|c|) of the exact one
// (the max(1, .) covers the rounding of lambda_0 - 1), and so is their maximum: rho's error_bound.
#include <cmath>
#include <complex>
#include <numbers>

#include "mdnpg/core/graph/analysis.hpp"
#include "mdnpg/core/graph/tolerance.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/text.hpp"
#include "spectral_internal.hpp"

namespace mdnpg::graph {
namespace {

using Eigen::Index;
using Vec = Eigen::VectorXd;
using Cplx = std::complex<double>;

/// The symbol on levels (m1, m2) if W fits it, read off row 0 (whose offsets are the columns
/// themselves) and compared bitwise with every other row.
std::optional<CirculantSymbol> try_levels(const SparseMatrix& W, Index m1, Index m2) {
  const Index n = W.rows();
  std::vector<std::pair<Index, double>> row0;  // (column = flattened offset d1 m2 + d2, weight)
  for (SparseMatrix::InnerIterator it(W, 0); it; ++it)
    if (it.value() != 0.0) row0.emplace_back(it.col(), it.value());
  for (Index i = 1; i < n; ++i) {
    const Index i1 = i / m2, i2 = i % m2;
    std::size_t count = 0;
    for (SparseMatrix::InnerIterator it(W, i); it; ++it) {
      if (it.value() == 0.0) continue;
      const Index j1 = it.col() / m2, j2 = it.col() % m2;
      const Index key = ((j1 - i1 + m1) % m1) * m2 + (j2 - i2 + m2) % m2;
      const auto at = std::lower_bound(row0.begin(), row0.end(), std::pair<Index, double>(key, -INFINITY));
      if (at == row0.end() || at->first != key || at->second != it.value()) return std::nullopt;
      ++count;
    }
    if (count != row0.size()) return std::nullopt;
  }
  CirculantSymbol c;
  c.m1 = m1;
  c.m2 = m2;
  for (const auto& [key, w] : row0) c.terms.push_back({key / m2, key % m2, w});
  return c;
}

/// e^{2 pi i r / m} for r = 0..m-1 (each within 28.3 u, header).
std::vector<Cplx> unit_roots(Index m) {
  std::vector<Cplx> t(static_cast<std::size_t>(m));
  for (Index r = 0; r < m; ++r) {
    const double a = 2.0 * std::numbers::pi * (static_cast<double>(r) / static_cast<double>(m));
    t[static_cast<std::size_t>(r)] = {std::cos(a), std::sin(a)};
  }
  return t;
}

struct Spectrum {
  double rho = 0;              ///< max(|lambda_0 - 1|, max_{k != 0} |lambda_k|)
  Index k1 = 0, k2 = 0;        ///< where rho is attained ((0, 0): at lambda_0 - 1)
  double rho_signed = 0;       ///< lambda_0 - 1, or Re lambda_k (= lambda_k for symmetric W)
  double top = 0, second = 0;  ///< the two largest |lambda_k| of W over all k (the SLEM is `second`)
  double abs_sum = 0;          ///< sum |c|
};

Spectrum symbol_spectrum(const CirculantSymbol& c, const std::vector<Cplx>& t1, const std::vector<Cplx>& t2) {
  Spectrum s;
  double sum = 0.0;
  for (const auto& term : c.terms) {
    sum += term.c;
    s.abs_sum += std::abs(term.c);
  }
  s.rho = std::abs(sum - 1.0);
  s.rho_signed = sum - 1.0;
  s.top = std::abs(sum);
  for (Index k1 = 0; k1 < c.m1; ++k1)
    for (Index k2 = 0; k2 < c.m2; ++k2) {
      if (k1 == 0 && k2 == 0) continue;
      Cplx lam = 0.0;
      for (const auto& term : c.terms)
        lam += term.c * (t1[static_cast<std::size_t>((k1 * term.d1) % c.m1)] *
                         t2[static_cast<std::size_t>((k2 * term.d2) % c.m2)]);
      const double a = std::abs(lam);
      if (a > s.rho) {
        s.rho = a;
        s.k1 = k1;
        s.k2 = k2;
        s.rho_signed = lam.real();
      }
      if (a > s.top) {
        s.second = s.top;
        s.top = a;
      } else if (a > s.second) {
        s.second = a;
      }
    }
  return s;
}

/// The real Fourier mode u_j = Re e_k(j) = cos(2 pi (k1 j1 / m1 + k2 j2 / m2)) (all ones for k = 0):
/// an eigenvector of B for symmetric W, of B^T B in general (e_k and e_{-k} share |lambda_k|).
Vec fourier_mode(const CirculantSymbol& c, Index k1, Index k2, const std::vector<Cplx>& t1,
                 const std::vector<Cplx>& t2) {
  Vec u(c.m1 * c.m2);
  for (Index j1 = 0; j1 < c.m1; ++j1)
    for (Index j2 = 0; j2 < c.m2; ++j2)
      u(j1 * c.m2 + j2) =
          (t1[static_cast<std::size_t>((k1 * j1) % c.m1)] * t2[static_cast<std::size_t>((k2 * j2) % c.m2)]).real();
  return u;
}

}  // namespace

std::optional<CirculantSymbol> circulant_symbol(const SparseMatrix& W) {
  const Index n = W.rows();
  if (n < 1 || W.cols() != n) return std::nullopt;
  if (auto c = try_levels(W, 1, n)) return c;
  for (Index m1 = 2; m1 <= n / 2; ++m1)
    if (n % m1 == 0)
      if (auto c = try_levels(W, m1, n / m1)) return c;
  return std::nullopt;
}

namespace detail {

SpectralReport circulant_engine(const SparseMatrix& W, const CirculantSymbol& c, const SpectralOptions& o,
                                bool symmetric) {
  SpectralReport r;
  r.engine = Engine::Circulant;
  const Index n = W.rows();
  const auto t1 = unit_roots(c.m1), t2 = unit_roots(c.m2);
  const Spectrum s = symbol_spectrum(c, t1, t2);
  const double terms = static_cast<double>(c.terms.size());
  const double e = (64.0 + 2.0 * terms) * tol::kUnitRoundoff * std::max(1.0, s.abs_sum);  // header

  // Certificate: the Fourier mode of the attaining k, its residual for the operator it is an
  // eigenvector of (B for symmetric W, B^T B otherwise), and ||B u|| / ||u|| <= rho for any u.
  const Vec u = fourier_mode(c, s.k1, s.k2, t1, t2);
  const Vec Bu = detail::centred_product(W, u);
  double residual = 0;
  if (symmetric) {
    residual = (Bu - s.rho_signed * u).norm() / u.norm();
  } else {
    const SparseMatrix Wt = W.transpose();
    residual = (detail::centred_product(Wt, Bu) - s.rho * s.rho * u).norm() / u.norm();
  }
  const std::string levels = c.m1 == 1 ? "one level, n = " + std::to_string(n)
                                       : "levels " + std::to_string(c.m1) + " x " + std::to_string(c.m2);
  r.rho.value = s.rho;
  r.rho.status = SolveStatus::Direct;
  r.rho.method = "circulant symbol (" + levels + ", " + std::to_string(c.terms.size()) +
                 " terms): max(|lambda_0 - 1|, max_{k != 0} |lambda_k|), attained at k = (" + std::to_string(s.k1) +
                 ", " + std::to_string(s.k2) + "); certificate: its Fourier mode";
  r.rho.matvecs = symmetric ? 1 : 2;
  r.rho.residual = residual;
  r.rho.error_bound = e;
  r.rho_lower = std::max(detail::certified_rho_lower(W, Bu.norm() / u.norm()), s.rho - e);
  r.rho_upper = std::max(r.rho_lower, std::min(rho_upper_bound(W), s.rho + e));
  if (!o.compute_extras) return r;

  Estimate sr = r.rho;
  sr.status = SolveStatus::Identity;
  sr.method = "= rho (a circulant W - J/n is normal)";
  sr.matvecs = 0;
  sr.residual = 0;
  r.spectral_radius = sr;
  Estimate sl;
  sl.value = n >= 2 ? s.second : 0.0;
  sl.status = SolveStatus::Direct;
  sl.method = "circulant symbol: the second largest |lambda_k| of W over all n eigenvalues";
  sl.error_bound = e;
  r.slem = sl;
  return r;
}

}  // namespace detail
}  // namespace mdnpg::graph

#include "mdnpg/core/preconditioner.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "mdnpg/tabular/error.hpp"

namespace mdnpg::core {
namespace {
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

/// H b for a symmetric PSD block B (dense route).
VectorXd dense_apply(const MatrixXd& B, const VectorXd& b, const PreconditionerOptions& o) {
  if (o.kind == PreconditionerKind::FisherDamped) {
    MatrixXd D = B;
    D.diagonal().array() += o.damping;
    return D.ldlt().solve(b);
  }
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(B);
  const double top = std::max(es.eigenvalues().cwiseAbs().maxCoeff(), 0.0);
  VectorXd coef = es.eigenvectors().transpose() * b;
  for (Index i = 0; i < coef.size(); ++i) {
    const double l = es.eigenvalues()(i);
    coef(i) = (top > 0 && l > o.pinv_cutoff * top) ? coef(i) / l : 0.0;
  }
  return es.eigenvectors() * coef;
}

}  // namespace

void validate(const PreconditionerOptions& o) {
  if (o.kind == PreconditionerKind::FisherDamped && !(std::isfinite(o.damping) && o.damping > 0))
    throw InvalidInput("preconditioner", "damping", "", format_value(o.damping), "finite and > 0 (eps of F + eps I)");
  if (o.kind == PreconditionerKind::FisherPseudoInverse && !(o.pinv_cutoff > 0 && o.pinv_cutoff < 1))
    throw InvalidInput("preconditioner", "pinv_cutoff", "", format_value(o.pinv_cutoff), "in (0, 1)");
}

std::vector<double> apply_preconditioner_dense(const tabular::BlockFisher<double>& F, const std::vector<double>& y,
                                               const PreconditionerOptions& o) {
  validate(o);
  if (o.kind == PreconditionerKind::Identity) return y;
  const Index d = F.dim;
  const auto Fd = F.to_dense();
  const MatrixXd M =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(Fd.data(), d, d);
  const VectorXd x = dense_apply(M, Eigen::Map<const VectorXd>(y.data(), d), o);
  return std::vector<double>(x.data(), x.data() + d);
}

std::vector<double> apply_preconditioner(const tabular::BlockFisher<double>& F, const std::vector<double>& y,
                                         const PreconditionerOptions& o) {
  validate(o);
  if (o.kind == PreconditionerKind::Identity) return y;
  if (!F.disjoint) return apply_preconditioner_dense(F, y, o);
  // Coordinates outside every block have F = 0 there: (0 + eps)^{-1} y for the damped inverse,
  // 0 for the pseudo-inverse.
  std::vector<double> out(y.size(), 0.0);
  if (o.kind == PreconditionerKind::FisherDamped)
    for (std::size_t k = 0; k < y.size(); ++k) out[k] = y[k] / o.damping;
  for (const auto& b : F.blocks) {
    const Index m = static_cast<Index>(b.index.size());
    VectorXd yb(m);
    for (Index i = 0; i < m; ++i) yb(i) = y[static_cast<std::size_t>(b.index[static_cast<std::size_t>(i)])];
    const MatrixXd B =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(b.matrix.data(), m, m);
    const VectorXd xb = dense_apply(B, yb, o);
    for (Index i = 0; i < m; ++i) out[static_cast<std::size_t>(b.index[static_cast<std::size_t>(i)])] = xb(i);
  }
  return out;
}

std::vector<double> apply_preconditioner_product(const tabular::SoftmaxPolicy<double>& policy,
                                                 const std::vector<double>& c, const std::vector<double>& y,
                                                 const PreconditionerOptions& o) {
  validate(o);
  if (o.kind == PreconditionerKind::Identity) return y;
  const auto& par = policy.parametrization();
  if (par.kind() != tabular::PolicyKind::ProductSoftmax)
    throw InvalidInput("preconditioner", "policy", "", par.describe(), "a product softmax policy");
  std::vector<double> out(y.size());
  const int S = par.num_states();
  for (std::size_t j = 0; j < par.agent_blocks().size(); ++j) {
    const auto blk = par.agent_blocks()[j];
    const int Aj = par.action_sizes()[j];
    const auto b = policy.theta().begin() + blk.offset;
    const auto agent = tabular::tabular_softmax<double>(S, Aj, std::vector<double>(b, b + blk.size));
    const auto yb = std::vector<double>(y.begin() + blk.offset, y.begin() + blk.offset + blk.size);
    const auto xb = apply_preconditioner_tabular(tabular::policy_table(agent), c, yb, o);
    std::copy(xb.begin(), xb.end(), out.begin() + blk.offset);
  }
  return out;
}

std::vector<double> apply_preconditioner_tabular(const tabular::PolicyTable<double>& pi, const std::vector<double>& c,
                                                 const std::vector<double>& y, const PreconditionerOptions& o) {
  validate(o);
  if (o.kind == PreconditionerKind::Identity) return y;
  const int S = pi.num_states, A = pi.num_actions;
  const auto uA = static_cast<std::size_t>(A);
  std::vector<double> x(y.size(), 0.0), Einv_y(uA), Einv_p(uA);
  for (int s = 0; s < S; ++s) {
    const double* p = pi.pi_row(s);
    const double* ys = y.data() + static_cast<std::size_t>(s) * uA;
    double* xs = x.data() + static_cast<std::size_t>(s) * uA;
    const double cs = c[static_cast<std::size_t>(s)];
    if (o.kind == PreconditionerKind::FisherDamped) {
      // (E - c p p^T)^{-1} y = E^{-1} y + c (p.E^{-1} y) / (1 - c p.E^{-1} p) E^{-1} p, E = diag(c p + eps).
      double pEy = 0;
      for (std::size_t a = 0; a < uA; ++a) {
        const double e = cs * p[a] + o.damping;
        Einv_y[a] = ys[a] / e;
        Einv_p[a] = p[a] / e;
        pEy += p[a] * Einv_y[a];
      }
      // The denominator 1 - c p.E^{-1} p = sum_a p_a (1 - c p_a / (c p_a + eps))
      //                                 = sum_a p_a eps / (c p_a + eps) > 0, summed in that form
      // (no cancellation).
      double denom = 0;
      for (std::size_t a = 0; a < uA; ++a) denom += p[a] * o.damping / (cs * p[a] + o.damping);
      for (std::size_t a = 0; a < uA; ++a) xs[a] = Einv_y[a] + cs * pEy / denom * Einv_p[a];
    } else {
      if (!(cs > 0)) continue;  // a state never visited: its block is 0, and so is its pseudo-inverse
      // (c M)^+ y = (1/c) P diag(1/p) P y, P = I - 11^T/A (the exact pseudo-inverse, no cutoff).
      double mean_y = 0;
      for (std::size_t a = 0; a < uA; ++a) mean_y += ys[a];
      mean_y /= A;
      double mean_z = 0;
      for (std::size_t a = 0; a < uA; ++a) {
        Einv_y[a] = (ys[a] - mean_y) / p[a];
        mean_z += Einv_y[a];
      }
      mean_z /= A;
      for (std::size_t a = 0; a < uA; ++a) xs[a] = (Einv_y[a] - mean_z) / cs;
    }
  }
  return x;
}

}  // namespace mdnpg::core

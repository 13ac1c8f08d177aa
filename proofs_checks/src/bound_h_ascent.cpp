// The bounds on the preconditioner the proof of Lemma `lemma ascent` uses, from `eig of H` ((1/G) I <= H_i^t <=
// (1/mu_F) I):
//   `ascent: H lower bound`  (1/G^2) ||x||^2 <= ||H_i^t x||^2   (first display before `eq4`, x = grad V(theta_i^t))
//   `ascent: H upper bound`  ||H_i^t x||^2 <= ||x||^2 / mu_F^2  (step (a) of `eq4`, x = y_i^{t+1} - grad V(theta_i^t))
// both also for x = y_i^{t+1} (the checks list it), and the identity the proof rests on,
//   `ascent: d = H y`  d_i^t = H_i^t y_i^{t+1}   (step (a) of `tmp1`: <(H_i^t)^{-1} d_i, d_i> = <y_i, d_i>; line 3 of
//   `eq4`).
// H_i^t = (F_i(theta_i^t) + eps I)^{-1} is computed here independently of the algorithm's
// structured solve: the exact horizon-averaged Fisher (`def fim`) of agent i's model at its own
// copy theta_i^t, assembled dense, eigen-decomposed (Eigen SelfAdjointEigenSolver), inverted on
// the eigenbasis. eps is the run's damping; G and mu_F are the constants passed in.
// Tolerances: ||H x||^2 is formed from an eigen-decomposition with backward error O(d u ||F + eps I||),
// so its relative error is <= 16 d u kappa, kappa = lambda_max/lambda_min of F + eps I; the
// identity compares ||d_i - H y_i|| with 16 d u kappa ||H y_i|| (plus the library's own solve, of
// the same order).
// Can show: an H outside [1/G, 1/mu_F] (a wrong G or mu_F) or a direction that is not H y.
// Cannot show: anything about other x than those listed.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "ascent_terms.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {
namespace {
using namespace ascent_detail;

struct Precond {
  Eigen::MatrixXd U;
  Eigen::VectorXd lambda;  // eigenvalues of F + eps I
  double kappa = 1;
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const { return U * (U.transpose() * x).cwiseQuotient(lambda); }
};

Precond exact_preconditioner(const RunInstance& r, int i, const Eigen::VectorXd& theta_i) {
  const tabular::SoftmaxPolicy<double> p(r.models.parametrization,
                                         std::vector<double>(theta_i.data(), theta_i.data() + theta_i.size()));
  const auto F = tabular::fisher_information_horizon_averaged(r.models.mdps.at(static_cast<std::size_t>(i)), p);
  const auto dense = F.to_dense();
  const auto d = static_cast<Eigen::Index>(theta_i.size());
  Eigen::MatrixXd M =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(dense.data(), d, d);
  M.diagonal().array() += r.options.preconditioner.damping;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
  Precond h;
  h.U = es.eigenvectors();
  h.lambda = es.eigenvalues();
  h.kappa = h.lambda.maxCoeff() / h.lambda.minCoeff();
  return h;
}

/// f(t, i, H_i^t) for every state and agent.
template <class F>
void for_each_agent(const RunInstance& r, F f) {
  for (const auto& st : r.states)
    for (Eigen::Index i = 0; i < st.theta.cols(); ++i)
      f(st, static_cast<int>(i), exact_preconditioner(r, static_cast<int>(i), st.theta.col(i)));
}
}  // namespace

std::vector<CheckResult> check_h_lower(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double G2 = c.G * c.G;
  for_each_agent(r, [&](const core::IterationState& st, int i, const Precond& h) {
    const double rel = 16 * static_cast<double>(h.lambda.size()) * tol::kUnitRoundoff * h.kappa;
    const Eigen::VectorXd y = st.y.col(i), g = st.exact.grad_global.col(i);
    for (const auto& [x, name] : {std::pair{y, "x = y_i^{t+1}"}, std::pair{g, "x = grad V(theta_i^t)"}}) {
      const double rhs = h.apply(x).squaredNorm();
      out.push_back(le("ascent: H lower bound", "(1/G^2)||x||^2 <= ||H_i^t x||^2", x.squaredNorm() / G2, rhs,
                       rel * rhs + 1e-300,
                       where(r, st.t) + ", agent " + std::to_string(i) + ", " + name + "; eig(F_i + eps I) in [" +
                           format_general(h.lambda.minCoeff()) + ", " + format_general(h.lambda.maxCoeff()) +
                           "], G = " + format_general(c.G)));
    }
  });
  return out;
}

std::vector<CheckResult> check_h_upper(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double m2 = c.mu_F * c.mu_F;
  for_each_agent(r, [&](const core::IterationState& st, int i, const Precond& h) {
    const double rel = 16 * static_cast<double>(h.lambda.size()) * tol::kUnitRoundoff * h.kappa;
    const Eigen::VectorXd y = st.y.col(i), e = st.y.col(i) - st.exact.grad_global.col(i);
    for (const auto& [x, name] : {std::pair{y, "x = y_i^{t+1}"}, std::pair{e, "x = y_i^{t+1} - grad V(theta_i^t)"}}) {
      const double lhs = h.apply(x).squaredNorm();
      out.push_back(le("ascent: H upper bound", "||H_i^t x||^2 <= ||x||^2/mu_F^2", lhs, x.squaredNorm() / m2,
                       rel * lhs + 1e-300,
                       where(r, st.t) + ", agent " + std::to_string(i) + ", " + name + "; eig(F_i + eps I) in [" +
                           format_general(h.lambda.minCoeff()) + ", " + format_general(h.lambda.maxCoeff()) +
                           "], mu_F = " + format_general(c.mu_F)));
    }
  });
  return out;
}

std::vector<CheckResult> check_d_equals_hy(const RunInstance& r, const PaperConstants&) {
  std::vector<CheckResult> out;
  for_each_agent(r, [&](const core::IterationState& st, int i, const Precond& h) {
    const Eigen::VectorXd hy = h.apply(st.y.col(i));
    const double tol = 16 * static_cast<double>(h.lambda.size()) * tol::kUnitRoundoff * h.kappa * hy.norm() + 1e-300;
    out.push_back(check_identity(
        "ascent: d = H y", "d_i^t = (F_i(theta_i^t) + eps I)^{-1} y_i^{t+1} (exact Fisher)", (st.d.col(i) - hy).norm(),
        0.0, tol, where(r, st.t) + ", agent " + std::to_string(i) + "; ||H y_i|| = " + format_general(hy.norm())));
  });
  return out;
}

}  // namespace mdnpg::proofs_checks

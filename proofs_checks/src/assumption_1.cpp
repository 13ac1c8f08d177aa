// Assumption 2.3 (label `assumption 1`): "There are constants G and M such that
//   ||grad_theta log pi_theta(a|s)||^2 <= G and ||grad^2_theta log pi_theta(a|s)|| <= M
// for any a in A and s in S."
//
// Computed: at every iterate theta_i^t (t = 0..T+1, all agents) and at probe
// theta (random, entries up to +-1, 10, 100), max over (s, a) of ||psi(s,a)||^2 from the
// parametrisation's local score Phi_s (e_a - pi_s), and max over s of the spectral norm of the
// local Hessian -Phi_s (diag pi_s - pi_s pi_s^T) Phi_s^T (symmetric eigen-solver). Compared with
// the run's G (2 per softmax block: 2 tabular, 2n for a product policy) and M = 1/2 (B14). The
// inputs are probabilities in [0, 1]; the tolerances are the rounding of these O(A) sums
// (rounding_tolerance(3 A + 2 I + 4, G) and (I^2 + 3 A + 4, M), I the largest support).
// What it can show: whether G and M bound the scores and Hessians at the visited and probed
// parameters, and how close they come (the ratio: G is a sup approached only as a policy becomes
// deterministic on an action other than a, M at the uniform two-action policy). What it cannot
// show: the sup itself (it is the closed form of B14; probes only approach it).
#include <Eigen/Eigenvalues>
#include <cmath>

#include "assumption_common.hpp"
#include "mdnpg/proofs_checks/assumption_checks.hpp"

namespace mdnpg::proofs_checks {

using namespace assume_detail;

ScoreExtremes score_extremes(const tabular::SoftmaxPolicy<double>& policy) {
  ScoreExtremes e;
  const auto& par = policy.parametrization();
  const int S = par.num_states(), A = par.num_actions();
  e.num_actions = A;
  std::vector<double> pi(static_cast<std::size_t>(A));
  for (int s = 0; s < S; ++s) {
    const auto m = static_cast<Eigen::Index>(par.support(s).size());
    e.max_support = std::max(e.max_support, static_cast<int>(m));
    policy.probabilities(s, pi.data());
    std::vector<double> psi(static_cast<std::size_t>(m));
    for (int a = 0; a < A; ++a) {
      policy.local_score(s, a, pi.data(), psi.data());
      double n2 = 0;
      for (double x : psi) n2 += x * x;
      if (n2 > e.score_norm2) {
        e.score_norm2 = n2;
        e.score_state = s;
        e.score_action = a;
      }
    }
    Eigen::MatrixXd Hm(m, m);
    std::vector<double> hbuf(static_cast<std::size_t>(m * m));
    policy.local_log_prob_hessian(s, pi.data(), hbuf.data());
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < m; ++j) Hm(i, j) = hbuf[static_cast<std::size_t>(i * m + j)];
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hm, Eigen::EigenvaluesOnly);
    const double hn = es.eigenvalues().cwiseAbs().maxCoeff();
    if (hn > e.hess_norm) {
      e.hess_norm = hn;
      e.hess_state = s;
    }
  }
  return e;
}

namespace {
void add_pair(std::vector<CheckResult>& out, const ScoreExtremes& e, const PaperConstants& c, const std::string& where,
              const std::string& w) {
  // ||psi||^2 from a softmax of A logits (A exps, a sum, A divisions), the m = |I(s)| score
  // entries (A products each) squared and summed: m = 3A + 2|I| + 4 roundings on terms <= G.
  // ||Hess log pi|| from a symmetric eigensolver on the |I| x |I| Hessian: backward stable,
  // |error| <= p(|I|) u ||H|| with p ~ |I|^2 for the tridiagonal QR (Golub and Van Loan, 8.3),
  // after 3A + 4 roundings of pi: m = |I|^2 + 3A + 4.
  const double A = e.num_actions, I = e.max_support;
  out.push_back(check_le("assumption 1", "max_{s,a} ||grad log pi(a|s)||^2 <= G (" + where + ")", e.score_norm2, c.G,
                         rounding_tolerance(3 * A + 2 * I + 4, c.G),
                         w + "; at (s,a) = (" + std::to_string(e.score_state) + "," + std::to_string(e.score_action) +
                             "), G = " + format_value(c.G)));
  out.push_back(check_le("assumption 1", "max_s ||Hess log pi(.|s)||_2 <= M (" + where + ")", e.hess_norm, c.M,
                         rounding_tolerance(I * I + 3 * A + 4, c.M),
                         w + "; at s = " + std::to_string(e.hess_state) + ", M = " + format_value(c.M)));
}
}  // namespace

std::vector<CheckResult> check_assumption_1(const RunInstance& r, const PaperConstants& c, const ProbeOptions& p) {
  std::vector<CheckResult> out;
  const auto its = iterates(r);
  for (std::size_t t = 0; t < its.size(); ++t) {
    ScoreExtremes worst;
    int ws = -1, wh = -1;
    for (Eigen::Index i = 0; i < its[t]->cols(); ++i) {
      const auto e = score_extremes(policy(r, column(*its[t], i)));
      if (e.score_norm2 > worst.score_norm2) {
        worst.score_norm2 = e.score_norm2;
        worst.score_state = e.score_state;
        worst.score_action = e.score_action;
        ws = static_cast<int>(i);
      }
      if (e.hess_norm > worst.hess_norm) {
        worst.hess_norm = e.hess_norm;
        worst.hess_state = e.hess_state;
        wh = static_cast<int>(i);
      }
    }
    add_pair(out, worst, c, "iterates",
             r.description + "; iterate t = " + std::to_string(t) + " (score max at agent " + std::to_string(ws) +
                 ", Hessian max at agent " + std::to_string(wh) + ")");
  }
  const auto probes = probe_thetas(r.models.parametrization->num_params(), p);
  for (std::size_t k = 0; k < probes.size(); ++k)
    add_pair(out, score_extremes(policy(r, probes[k])), c, "probes",
             r.description + "; probe theta #" + std::to_string(k) + " (seed " + std::to_string(p.seed) +
                 ", |theta|_inf <= " + format_value(p.scales[k / static_cast<std::size_t>(std::max(1, p.per_scale))]) +
                 ")");
  return out;
}

}  // namespace mdnpg::proofs_checks

// The proof of Lemma `errorX` (Section `proofErrorX`) as a chain, every printed step its own
// statement, on the runs' iterates exactly as printed (t = 0..T; theta = theta^t, d = d^t,
// y = y^{t+1}, A = (W - J/n) (x) I_d, cons(X) = ||X - 1 (x) Xbar||^2, gamma = (1-rho^2)/(2 rho^2)):
//   part 1  E0 = cons(theta^{t+1})
//     update  = ||A (theta + eta d)||^2                                        (the update and 1^T W = 1^T)
//     (a)    <= (1+gamma) ||A theta||^2 + (1+1/gamma) eta^2 ||A d||^2           (Young)
//     (b)     = the same with theta - 1 thetabar, d - 1 dbar                    (W 1 = 1)
//     norm   <= (1+gamma) rho^2 cons(theta) + (1+1/gamma) eta^2 rho^2 cons(d)   (||W - J/n|| = rho)
//     algebra = (1+rho^2)/2 cons(theta) + (1+rho^2) rho^2 eta^2/(1-rho^2) cons(d)
//     (c)    <= (1+rho^2)/2 cons(theta) + 2 eta^2/(1-rho^2) cons(d)            ((1+rho^2) rho^2 <= 2)
//     (d)    <= ... + 2 eta^2/(1-rho^2) (G^2/(2 mu_F^2) ||d||^2 + 2/mu_F^2 cons(y))   (eq d)
//     final   = the right-hand side of eqErrorX
//   part 2  E1 <= 2 ||A theta||^2 + 2 eta^2 ||A d||^2 <= 2 rho^2 cons(theta) + 2 eta^2 rho^2 cons(d)
//           <= the right-hand side of eqErrorX2 (eq d)
//   eq d (norms; c = 1/(2 mu_F) + 1/(2G), H = (F + eps I)^{-1} of the run)
//     triangle <= ||(I - J)(H y - c y)|| + c ||(I - J) y||
//     opnorm   <= max_i ||H_i - c I|| ||y|| + c sqrt(cons(y))                 (||I - J|| <= 1)
//     (a)      <= (1/2)(1/mu_F - 1/G) ||y|| + (1/2)(1/mu_F + 1/G) sqrt(cons(y)) (eig H_i in [1/G, 1/mu_F])
//     square   cons(d) <= (1/2)(1/mu_F - 1/G)^2 ||y||^2 + (1/2)(1/mu_F + 1/G)^2 cons(y)   ((a+b)^2 <= 2a^2 + 2b^2)
//     (a')     <= (1/2)(1/mu_F - 1/G)^2 G^2 ||d||^2 + ...                      (||y|| <= G ||d||)
//     (b)      <= G^2/(2 mu_F^2) ||d||^2 + ...                                 (G/mu_F >= 1)
//     last     <= G^2/(2 mu_F^2) ||d||^2 + 2/mu_F^2 cons(y)                    ((1/mu_F + 1/G)^2 <= 4/mu_F^2)
// Each step compares the expression before it with the one after it: a printed step that does not
// follow fails on its own, apart from whether the lemma's bound (eqErrorX, the composed chain) holds.
// Not applicable: rho = 0 or rho = 1 (gamma undefined) for the part-1 steps; eq d's H steps for a
// preconditioner other than F + eps I.
#include <algorithm>
#include <cmath>

#include "mdnpg/proofs_checks/checks.hpp"
#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
namespace {

const Eigen::MatrixXd& theta_after(const RunInstance& r, std::size_t k) {
  return k + 1 < r.states.size() ? r.states[k + 1].theta : r.theta_final;
}

struct Step {
  const char* name;
  const char* printed;
  bool identity;
};

}  // namespace

std::vector<ProofStep> error_x_step_labels() {
  const std::string p1 = "proof of Lemma errorX (Section proofErrorX), part 1, ";
  const std::string p2 = "proof of Lemma errorX, part 2, ";
  const std::string pd = "proof of eq. eq d (end of Section proofErrorX), ";
  return {{"eqErrorX: step update", p1 + "first equality (update compact form)", true},
          {"eqErrorX: step (a)", p1 + "step (a), Young with gamma = (1-rho^2)/(2 rho^2)", false},
          {"eqErrorX: step (b)", p1 + "step (b), (W - J/n) 1 = 0", true},
          {"eqErrorX: step norm", p1 + "the operator-norm step", false},
          {"eqErrorX: step algebra", p1 + "the equality after it", true},
          {"eqErrorX: step (c)", p1 + "step (c), (1+rho^2) rho^2 <= 2", false},
          {"eqErrorX: step (d)", p1 + "step (d), eq d", false},
          {"eqErrorX: step final", p1 + "the last equality", true},
          {"eqErrorX2: step Young", p2 + "first inequality", false},
          {"eqErrorX2: step norm", p2 + "second inequality", false},
          {"eqErrorX2: step eq d", p2 + "third inequality", false},
          {"eq d: step triangle", pd + "the triangle inequality", false},
          {"eq d: step opnorm", pd + "the operator-norm step", false},
          {"eq d: step (a)", pd + "step (a) of the norm chain, ||H - cI|| <= (1/mu_F - 1/G)/2", false},
          {"eq d: step square", pd + "squaring: (a + b)^2 <= 2a^2 + 2b^2", false},
          {"eq d: step ||y|| <= G||d||", pd + "step (a) of the squared chain", false},
          {"eq d: step algebra", pd + "the equality after it", true},
          {"eq d: step (b)", pd + "step (b), G/mu_F >= 1", false},
          {"eq d: step last", pd + "the last inequality, (1/mu_F + 1/G)^2 <= 4/mu_F^2", false}};
}

std::string error_x_step_structural(const std::string& label) {
  if (label == "eqErrorX: step (a)" || label == "eqErrorX2: step Young")
    return "Young's ||a + b||^2 <= (1+c)||a||^2 + (1+1/c)||b||^2 holds for every c > 0 and all a, b: it cannot fail";
  if (label == "eqErrorX: step algebra")
    return "(1+gamma) rho^2 = (1+rho^2)/2 and (1+1/gamma) rho^2 = (1+rho^2) rho^2/(1-rho^2) for gamma = "
           "(1-rho^2)/(2 rho^2): an identity of the constants, true for every rho in (0, 1)";
  if (label == "eq d: step triangle") return "the triangle inequality holds for all vectors: it cannot fail";
  if (label == "eq d: step square") return "(a + b)^2 <= 2 a^2 + 2 b^2 for all reals: it cannot fail";
  if (label == "eq d: step algebra")
    return "(1/2)(1/mu_F - 1/G)^2 G^2 = (1/2)(G/mu_F - 1)^2: an identity of the constants";
  return "";
}

std::vector<CheckResult> check_error_x_steps(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double eta = r.options.step_size, rho2 = c.rho * c.rho, mu = c.mu_F, G = c.G;
  const auto n = r.W.rows();
  const Eigen::MatrixXd Wc = r.W - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  auto A = [&](const Eigen::MatrixXd& X) { return Eigen::MatrixXd(X * Wc.transpose()); };
  auto centred = [](const Eigen::MatrixXd& X) { return Eigen::MatrixXd(X.colwise() - X.rowwise().mean()); };
  const bool damped = r.options.preconditioner.kind == core::PreconditionerKind::FisherDamped;
  const double eps = r.options.preconditioner.damping;
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const Eigen::MatrixXd &th = st.theta, &d = st.d, &y = st.y;
    const double ct = core::consensus_error(th), cd = core::consensus_error(d), cy = core::consensus_error(y);
    const double d2 = d.squaredNorm(), y2 = y.squaredNorm();
    const double scale = theta_after(r, k).squaredNorm() + th.squaredNorm() + eta * eta * (d2 + y2 / (mu * mu)) +
                         (G * G / (mu * mu) + 4 / (mu * mu)) * (d2 + y2);
    const std::string w = r.description + "; t = " + std::to_string(st.t) + ", rho = " + format_value(c.rho);
    auto add = [&](const std::string& label, const Step& s, double before, double after, double extra_tol = 0) {
      const double tol = path_detail::proof_step_tolerance(r, std::max({before, after, scale})) + extra_tol;
      auto res = s.identity ? check_identity(label, s.printed, before, after, tol, w)
                            : check_le(label, s.printed, before, after, tol, w);
      const std::string why = error_x_step_structural(label);
      out.push_back(why.empty() ? std::move(res) : as_structural(std::move(res), why));
    };
    // Part 1 and part 2 share E0 and E1.
    const double E0 = core::consensus_error(theta_after(r, k));
    const double E1 = A(th + eta * d).squaredNorm();
    const double Ath = A(th).squaredNorm(), Ad = A(d).squaredNorm();
    add("eqErrorX: step update", {"", "cons(theta^{t+1}) = ||((W - J/n) (x) I)(theta^t + eta d^t)||^2", true}, E0, E1);
    const double P1 = 2 * Ath + 2 * eta * eta * Ad, P2 = 2 * rho2 * ct + 2 * eta * eta * rho2 * cd;
    const double P3 = 2 * rho2 * ct + 4 * eta * eta * rho2 / (mu * mu) * cy + G * G * eta * eta * rho2 / (mu * mu) * d2;
    add("eqErrorX2: step Young", {"", "E1 <= 2||A theta||^2 + 2 eta^2 ||A d||^2", false}, E1, P1);
    add("eqErrorX2: step norm", {"", "<= 2 rho^2 cons(theta) + 2 eta^2 rho^2 cons(d)", false}, P1, P2);
    add("eqErrorX2: step eq d",
        {"", "<= 2 rho^2 cons(theta) + 4 eta^2 rho^2/mu_F^2 cons(y) + G^2 eta^2 rho^2/mu_F^2 ||d||^2", false}, P2, P3);
    if (rho2 > 0 && rho2 < 1) {
      const double g = (1 - rho2) / (2 * rho2);
      const double E2 = (1 + g) * Ath + (1 + 1 / g) * eta * eta * Ad;
      const double E3 = (1 + g) * A(centred(th)).squaredNorm() + (1 + 1 / g) * eta * eta * A(centred(d)).squaredNorm();
      const double E4 = (1 + g) * rho2 * ct + (1 + 1 / g) * eta * eta * rho2 * cd;
      const double E5 = (1 + rho2) / 2 * ct + (1 + rho2) * rho2 * eta * eta / (1 - rho2) * cd;
      const double E6 = (1 + rho2) / 2 * ct + 2 * eta * eta / (1 - rho2) * cd;
      const double E7 =
          (1 + rho2) / 2 * ct + 2 * eta * eta / (1 - rho2) * (G * G / (2 * mu * mu) * d2 + 2 / (mu * mu) * cy);
      const double E8 = (1 + rho2) / 2 * ct + 4 * eta * eta / (mu * mu * (1 - rho2)) * cy +
                        G * G * eta * eta / (mu * mu * (1 - rho2)) * d2;
      add("eqErrorX: step (a)", {"", "<= (1+gamma)||A theta||^2 + (1+1/gamma) eta^2 ||A d||^2 (Young)", false}, E1, E2);
      add("eqErrorX: step (b)", {"", "= the same with theta - 1 thetabar and d - 1 dbar", true}, E2, E3);
      add("eqErrorX: step norm", {"", "<= (1+gamma) rho^2 cons(theta) + (1+1/gamma) eta^2 rho^2 cons(d)", false}, E3,
          E4);
      add("eqErrorX: step algebra", {"", "= (1+rho^2)/2 cons(theta) + (1+rho^2) rho^2 eta^2/(1-rho^2) cons(d)", true},
          E4, E5);
      add("eqErrorX: step (c)", {"", "<= (1+rho^2)/2 cons(theta) + 2 eta^2/(1-rho^2) cons(d)", false}, E5, E6);
      add("eqErrorX: step (d)", {"", "<= ... + 2 eta^2/(1-rho^2) (G^2/(2 mu_F^2)||d||^2 + 2/mu_F^2 cons(y))", false},
          E6, E7);
      add("eqErrorX: step final", {"", "= the right-hand side of eqErrorX", true}, E7, E8);
    } else {
      out.push_back(not_applicable("eqErrorX: step (a)", "Young with gamma = (1-rho^2)/(2 rho^2)",
                                   CheckKind::PathwiseInequality, w + " (rho = 0 or 1: gamma undefined)"));
    }
    // eq d, on norms. H_i's eigenvalues are 1/(lambda(F_i) + eps), monotone in lambda: ||H_i - c I||
    // is reached at lambda_min or lambda_max of F_i (the run's exact detail).
    const double cc = 1 / (2 * mu) + 1 / (2 * G), ny = std::sqrt(y2), ncy = std::sqrt(cy);
    const double D0 = std::sqrt(cd);
    add("eq d: step triangle", {"", "||d - 1 dbar|| <= ||(I-J)(d - c y)|| + c ||(I-J) y||", false}, D0,
        std::sqrt(core::consensus_error(d - cc * y)) + cc * ncy);
    if (damped && st.exact.agent.rows() == n) {
      double hc = 0;
      for (Eigen::Index i = 0; i < n; ++i)
        for (double lam : {st.exact.agent(i, 0), st.exact.agent(i, 1)})
          hc = std::max(hc, std::abs(1 / (lam + eps) - cc));
      // The eigenvalues carry the eigensolver's error p(d) u ||F|| (d^2 u G) into 1/(lambda + eps):
      // relative d^2 u G / eps, on terms up to ||y||/mu_F.
      const double dd = r.models.parametrization->num_params();
      const double eig_tol = rounding_tolerance(dd * dd + 10, G / eps * ny / mu);
      const double D2 = hc * ny + cc * ncy, D3 = 0.5 * (1 / mu - 1 / G) * ny + 0.5 * (1 / mu + 1 / G) * ncy;
      add("eq d: step opnorm", {"", "<= max_i ||H_i - c I|| ||y|| + c ||y - 1 ybar|| (||I - J|| <= 1)", false},
          std::sqrt(core::consensus_error(d - cc * y)) + cc * ncy, D2, eig_tol);
      add("eq d: step (a)", {"", "<= (1/2)(1/mu_F - 1/G)||y|| + (1/2)(1/mu_F + 1/G)||y - 1 ybar||", false}, D2, D3,
          eig_tol);
    }
    const double a = 1 / mu - 1 / G, b = 1 / mu + 1 / G;
    const double Q1 = 0.5 * a * a * y2 + 0.5 * b * b * cy, Q2 = 0.5 * a * a * G * G * d2 + 0.5 * b * b * cy;
    const double Q3 = 0.5 * (G / mu - 1) * (G / mu - 1) * d2 + 0.5 * b * b * cy;
    const double Q4 = G * G / (2 * mu * mu) * d2 + 0.5 * b * b * cy,
                 Q5 = G * G / (2 * mu * mu) * d2 + 2 / (mu * mu) * cy;
    add("eq d: step square", {"", "cons(d) <= (1/2)(1/mu_F - 1/G)^2||y||^2 + (1/2)(1/mu_F + 1/G)^2 cons(y)", false}, cd,
        Q1);
    add("eq d: step ||y|| <= G||d||", {"", "<= (1/2)(1/mu_F - 1/G)^2 G^2 ||d||^2 + ...", false}, Q1, Q2);
    add("eq d: step algebra", {"", "= (1/2)(G/mu_F - 1)^2 ||d||^2 + ...", true}, Q2, Q3);
    add("eq d: step (b)", {"", "<= G^2/(2 mu_F^2) ||d||^2 + ... (G/mu_F >= 1)", false}, Q3, Q4);
    add("eq d: step last", {"", "<= G^2/(2 mu_F^2)||d||^2 + 2/mu_F^2 cons(y) ((1/mu_F + 1/G)^2 <= 4/mu_F^2)", false},
        Q4, Q5);
  }
  return out;
}

}  // namespace mdnpg::proofs_checks

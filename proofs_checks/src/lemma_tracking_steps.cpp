// The proof of Lemma `lemma tracking` (Section `proofTracking`) as a chain: every printed step
// that holds on a realisation is its own statement, on the runs' iterates exactly as printed
// (A = (W - J/n) (x) I_d, cons(X) = ||X - 1 (x) Xbar||^2, c = (1-rho^2)/(2 rho^2); y^0 = 0,
// v^{-1} = 0; the stored state k holds theta^k, v^k, y^{k+1}, d^k):
//   eq Y1 (t = 0)
//     mixing   cons(y^1) = ||A v^0||^2                                     (y^1 = W v^0, the init)
//     norm     <= rho^2 ||v^0||^2                                          (||W - J/n|| = rho)
//     expand   rho^2 ||v^0||^2 = rho^2 sum_i (||v_i^0 - grad V_i||^2 + ||grad V_i||^2
//                                 + 2 <v_i^0 - grad V_i, grad V_i>)        (grad V_i at thetabar^0)
//     The steps after it are about expectations (the cross term's mean is 0, independence (a),
//     Assumption 3 (b)); their composition, the exact E||y^1 - 1 ybar^1||^2 against the bound, is
//     `eq Y1` (B12).
//   eq Y2 (t = 0..T)
//     update   cons(y^{t+1}) = ||A (y^t + v^t - v^{t-1})||^2               (update compact form)
//     Young    <= (1+c) ||A y^t||^2 + (1+1/c) ||A (v^t - v^{t-1})||^2
//     algebra  = (1+rho^2)/(2 rho^2) ||A (y^t - 1 ybar^t)||^2 + (1+rho^2)/(1-rho^2) ||A (v^t - v^{t-1})||^2
//     norm     <= (1+rho^2)/2 cons(y^t) + (1+rho^2) rho^2/(1-rho^2) ||v^t - v^{t-1}||^2
//   diff theta (t = 1..T+1)
//     split    ||theta^t - theta^{t-1}||^2 <= 3 cons(theta^t) + 3 cons(theta^{t-1}) + 3 n ||thetabar^t -
//     thetabar^{t-1}||^2 mean     = 3 cons(theta^t) + 3 cons(theta^{t-1}) + 3 n eta^2 ||dbar^{t-1}||^2 (needs 1^T W =
//     1^T) (a)      <= 3 (2 rho^2 cons(theta^{t-1}) + 4 eta^2 rho^2/mu_F^2 cons(y^t) + G^2 eta^2 rho^2/mu_F^2
//     ||d^{t-1}||^2)
//                 + 3 cons(theta^{t-1}) + 3 n eta^2 ||dbar^{t-1}||^2                          (eqErrorX2)
//     (b)      <= the same with 3 eta^2 ||d^{t-1}||^2                      (||dbar||^2 <= ||d||^2/n)
//     (c)      <= 9 cons(theta^{t-1}) + 12 eta^2 rho^2/mu_F^2 cons(y^t) + 6 G^2 eta^2/mu_F^2 ||d^{t-1}||^2
//   eq Y3 and Error Y (expectations: their composed forms are `eq Y3` and `Error Y`, exact given
//   F_t); the steps on constants are true for every input meeting the premises (Structural, they
//   check the printed arithmetic):
//     eq Y3: step rho < 1          (1+rho^2) rho^2 <= 2, which turns 4 and 12 Phi^2 into 8 and 24 Phi^2
//     Error Y: step algebra        24 Phi^2/(1-rho^2) (9, 12 eta^2 rho^2/mu_F^2, 6 G^2 eta^2/mu_F^2)
//                                  = (216, 288 eta^2 rho^2/mu_F^2, 144 G^2 eta^2/mu_F^2) Phi^2/(1-rho^2)
//     Error Y: step coefficient    (1+rho^2)/2 + 288 Phi^2 eta^2 rho^2/(mu_F^2 (1-rho^2)) <= (3+rho^2)/4,
//                                  claimed for eta <= mu_F (1-rho^2)/(24 sqrt2 Phi): evaluated at the
//                                  run's eta when inside, and at the condition's largest eta.
// Not applicable: rho = 0 or 1 for Young's c.
#include <algorithm>
#include <cmath>

#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

std::vector<ProofStep> tracking_step_labels() {
  const std::string p = "proof of Lemma lemma tracking (Section proofTracking), ";
  return {{"eq Y1: step mixing", p + "proof of eq Y1, the first equality (y^1 = W v^0)", true},
          {"eq Y1: step norm", p + "proof of eq Y1, the operator-norm step", false},
          {"eq Y1: step expand", p + "proof of eq Y1, the expansion around grad V_i(thetabar^0)", true},
          {"eq Y2: step update", p + "proof of eq Y2, the first equality (update compact form)", true},
          {"eq Y2: step Young", p + "proof of eq Y2, Young with c = (1-rho^2)/(2 rho^2)", false},
          {"eq Y2: step algebra", p + "proof of eq Y2, the equality after it (key eq)", true},
          {"eq Y2: step norm", p + "proof of eq Y2, the operator-norm step", false},
          {"diff theta: step split", p + "proof of diff theta, the three-term split", false},
          {"diff theta: step mean", p + "proof of diff theta, thetabar^t - thetabar^{t-1} = eta dbar^{t-1}", true},
          {"diff theta: step (a)", p + "proof of diff theta, step (a), eqErrorX2", false},
          {"diff theta: step (b)", p + "proof of diff theta, step (b), ||dbar||^2 <= ||d||^2/n", false},
          {"diff theta: step (c)", p + "proof of diff theta, step (c), rho < 1 and mu_F <= G", false},
          {"eq Y3: step rho < 1", p + "proof of eq Y3, the last line, (1+rho^2) rho^2 <= 2", false},
          {"Error Y: step algebra", p + "proof of Error Y, the equality collecting the terms", true},
          {"Error Y: step coefficient", p + "proof of Error Y, the coefficient <= (3+rho^2)/4", false}};
}

std::string tracking_step_structural(const std::string& label) {
  if (label == "eq Y1: step expand")
    return "||e + g||^2 = ||e||^2 + ||g||^2 + 2 <e, g> for any vectors: it cannot fail on any input";
  if (label == "eq Y2: step Young")
    return "Young's ||a + b||^2 <= (1+c)||a||^2 + (1+1/c)||b||^2 holds for every c > 0 and all a, b: it cannot fail";
  if (label == "diff theta: step split")
    return "||x + y + z||^2 <= 3 (||x||^2 + ||y||^2 + ||z||^2) for any vectors: it cannot fail";
  if (label == "diff theta: step (b)") return "||dbar||^2 <= ||d||^2/n (Jensen) for every d: it cannot fail";
  if (label == "eq Y3: step rho < 1") return "(1+rho^2) rho^2 <= 2 for every rho <= 1";
  if (label == "Error Y: step algebra")
    return "24 (9, 12, 6) = (216, 288, 144): arithmetic of the printed numbers, true for every input";
  if (label == "Error Y: step coefficient")
    return "at eta_max it is (1 - rho^2)^2 >= 0, and the coefficient grows with eta: true for every eta <= eta_max";
  if (label == "diff theta: step (c)")
    return "term by term: 6 rho^2 + 3 <= 9 and 3 G^2 rho^2/mu_F^2 + 3 <= 6 G^2/mu_F^2 hold whenever rho <= 1 and "
           "mu_F <= G (it fails only for rho > 1 or G < mu_F), which every run's constants meet";
  return "";
}

namespace {
/// The steps on constants: Structural (they check the printed arithmetic; the reason is in the note).
CheckResult condition_step(CheckResult r) {
  const std::string why = tracking_step_structural(r.label);
  return as_structural(std::move(r), why);
}
/// The steps on constants (eq Y3, Error Y), once per run (Structural evidence).
void tracking_constant_steps(const RunInstance& r, const PaperConstants& c, std::vector<CheckResult>& out) {
  const double eta = r.options.step_size, rho2 = c.rho * c.rho, mu = c.mu_F, G = c.G, Phi2 = c.Phi2;
  const std::string wc = r.description + ", rho = " + format_general(c.rho) + ", Phi^2 = " + format_general(Phi2) +
                         ", mu_F = " + format_general(mu) + ", G = " + format_general(G);
  out.push_back(condition_step(
      check_le("eq Y3: step rho < 1", "(1+rho^2) rho^2 <= 2", (1 + rho2) * rho2, 2.0, rounding_tolerance(3, 2.0), wc)));
  if (rho2 < 1) {
    const double om = 1 - rho2, e2 = eta * eta, m2 = mu * mu;
    const double lhs = 24 * Phi2 / om * (9 + 12 * e2 * rho2 / m2 + 6 * G * G * e2 / m2);
    const double rhs = (216 + 288 * e2 * rho2 / m2 + 144 * G * G * e2 / m2) * Phi2 / om;
    out.push_back(condition_step(check_identity(
        "Error Y: step algebra",
        "24 Phi^2/(1-rho^2) (9, 12 eta^2 rho^2/mu_F^2, 6 G^2 eta^2/mu_F^2) = (216, 288 ..., 144 ...) Phi^2/(1-rho^2)",
        lhs, rhs, rounding_tolerance(16, std::max(lhs, rhs)), wc + ", eta = " + format_general(eta))));
    const double eta_c = mu * om / (24 * std::sqrt(2 * Phi2));
    const auto coefficient = [&](double e) { return (1 + rho2) / 2 + 288 * Phi2 * e * e * rho2 / (m2 * om); };
    const std::string eq = "(1+rho^2)/2 + 288 Phi^2 eta^2 rho^2/(mu_F^2 (1-rho^2)) <= (3+rho^2)/4";
    const double target = (3 + rho2) / 4;
    out.push_back(condition_step(check_le(
        "Error Y: step coefficient", eq + ", at eta_max", coefficient(eta_c), target, rounding_tolerance(12, target),
        wc + ", eta_max = mu_F (1-rho^2)/(24 sqrt2 Phi) = " + format_general(eta_c))));
    if (eta <= eta_c)
      out.push_back(
          condition_step(check_le("Error Y: step coefficient", eq + ", at the run's eta", coefficient(eta), target,
                                  rounding_tolerance(12, target), wc + ", eta = " + format_general(eta))));
    else
      out.push_back(not_applicable("Error Y: step coefficient", eq + ", at the run's eta", CheckKind::Arithmetic,
                                   wc + ", eta = " + format_general(eta) + " > eta_max = " + format_general(eta_c) +
                                       ": the step is claimed inside the condition only",
                                   coefficient(eta), target));
  }
}
}  // namespace

std::vector<CheckResult> check_tracking_steps(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double eta = r.options.step_size, rho2 = c.rho * c.rho, mu = c.mu_F, G = c.G;
  const auto n = r.W.rows();
  const double nn = static_cast<double>(n);
  const Eigen::MatrixXd Wc = r.W - Eigen::MatrixXd::Constant(n, n, 1.0 / nn);
  auto A = [&](const Eigen::MatrixXd& X) { return Eigen::MatrixXd(X * Wc.transpose()); };
  auto centred = [](const Eigen::MatrixXd& X) { return Eigen::MatrixXd(X.colwise() - X.rowwise().mean()); };
  const auto labels = tracking_step_labels();
  auto printed = [&](const std::string& label) {
    for (const auto& s : labels)
      if (s.label == label) return s;
    return labels.front();
  };
  auto add = [&](const std::string& label, const std::string& eq, double before, double after, double scale,
                 const std::string& w) {
    const double tol = proof_step_tolerance(r, std::max({std::abs(before), std::abs(after), scale}));
    auto res = printed(label).identity ? check_identity(label, eq, before, after, tol, w)
                                       : check_le(label, eq, before, after, tol, w);
    const std::string why = tracking_step_structural(label);
    out.push_back(why.empty() ? std::move(res) : as_structural(std::move(res), why));
  };
  const bool young = rho2 > 0 && rho2 < 1;
  const double cy = young ? (1 - rho2) / (2 * rho2) : 0;
  // eq Y1 at t = 0: y^0 = 0 and v^{-1} = 0, so y^1 = W v^0.
  {
    const auto& s0 = r.states.front();
    const std::string w = at(r, 0) + ", rho = " + format_general(c.rho);
    const double Y1 = core::consensus_error(s0.y), Av = A(s0.v).squaredNorm(), v2 = s0.v.squaredNorm();
    add("eq Y1: step mixing", "cons(y^1) = ||((W - J/n) (x) I) v^0||^2", Y1, Av, Y1 + v2, w);
    add("eq Y1: step norm", "||((W - J/n) (x) I) v^0||^2 <= rho^2 ||v^0||^2", Av, rho2 * v2, v2, w);
    if (s0.exact.grad_local.cols() == n) {
      const Eigen::MatrixXd& g = s0.exact.grad_local;  // grad V_i(theta_i^0) = grad V_i(thetabar^0)
      const Eigen::MatrixXd e = s0.v - g;
      const double expanded = rho2 * (e.squaredNorm() + g.squaredNorm() + 2 * (e.cwiseProduct(g)).sum());
      add("eq Y1: step expand",
          "rho^2 ||v^0||^2 = rho^2 sum_i (||v_i^0 - grad V_i||^2 + ||grad V_i||^2 + 2 <v_i^0 - grad V_i, grad V_i>)",
          rho2 * v2, expanded, rho2 * (v2 + e.squaredNorm() + g.squaredNorm()), w);
    }
  }
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const std::string w = at(r, st.t) + ", rho = " + format_general(c.rho);
    // eq Y2 at t = st.t.
    const Eigen::MatrixXd y_prev = k == 0 ? Eigen::MatrixXd::Zero(st.y.rows(), st.y.cols()) : r.states[k - 1].y;
    const Eigen::MatrixXd v_prev = k == 0 ? Eigen::MatrixXd::Zero(st.v.rows(), st.v.cols()) : r.states[k - 1].v;
    const Eigen::MatrixXd dv = st.v - v_prev;
    const double Y0 = core::consensus_error(st.y), Y1 = A(y_prev + dv).squaredNorm();
    const double Ay = A(y_prev).squaredNorm(), Adv = A(dv).squaredNorm();
    const double scale2 = y_prev.squaredNorm() + dv.squaredNorm() + Y0;
    add("eq Y2: step update", "cons(y^{t+1}) = ||A (y^t + v^t - v^{t-1})||^2", Y0, Y1, scale2, w);
    if (young) {
      const double Y2 = (1 + cy) * Ay + (1 + 1 / cy) * Adv;
      const double Y3 = (1 + rho2) / (2 * rho2) * A(centred(y_prev)).squaredNorm() + (1 + rho2) / (1 - rho2) * Adv;
      const double Y4 =
          (1 + rho2) / 2 * core::consensus_error(y_prev) + (1 + rho2) * rho2 / (1 - rho2) * dv.squaredNorm();
      const double sc = (1 + 1 / cy) * scale2;
      add("eq Y2: step Young", "<= (1+c) ||A y^t||^2 + (1+1/c) ||A (v^t - v^{t-1})||^2", Y1, Y2, sc, w);
      add("eq Y2: step algebra",
          "= (1+rho^2)/(2 rho^2) ||A (y^t - 1 ybar^t)||^2 + (1+rho^2)/(1-rho^2) ||A (v^t - v^{t-1})||^2", Y2, Y3, sc,
          w);
      add("eq Y2: step norm", "<= (1+rho^2)/2 cons(y^t) + (1+rho^2) rho^2/(1-rho^2) ||v^t - v^{t-1}||^2", Y3, Y4, sc,
          w);
    } else {
      out.push_back(not_applicable("eq Y2: step Young", "Young with c = (1-rho^2)/(2 rho^2)",
                                   CheckKind::PathwiseInequality, w + " (rho = 0 or 1: c undefined)"));
    }
    // diff theta with theta^{t-1} = st.theta, theta^t the next iterate, y^t = st.y, d^{t-1} = st.d.
    const Eigen::MatrixXd& th_next = path_next_theta(r, k);
    const double D0 = (th_next - st.theta).squaredNorm();
    const double cn = core::consensus_error(th_next), cp = core::consensus_error(st.theta);
    const double cyt = core::consensus_error(st.y), d2 = st.d.squaredNorm();
    const Eigen::VectorXd dbar = st.d.rowwise().mean();
    const double mean_step = (th_next.rowwise().mean() - st.theta.rowwise().mean()).squaredNorm();
    const double D1 = 3 * cn + 3 * cp + 3 * nn * mean_step;
    const double D2 = 3 * cn + 3 * cp + 3 * nn * eta * eta * dbar.squaredNorm();
    const double ex2 =
        2 * rho2 * cp + 4 * eta * eta * rho2 / (mu * mu) * cyt + G * G * eta * eta * rho2 / (mu * mu) * d2;
    const double D3 = 3 * ex2 + 3 * cp + 3 * nn * eta * eta * dbar.squaredNorm();
    const double D4 = 3 * ex2 + 3 * cp + 3 * eta * eta * d2;
    const double D5 = 9 * cp + 12 * eta * eta * rho2 / (mu * mu) * cyt + 6 * G * G * eta * eta / (mu * mu) * d2;
    const double sd = th_next.squaredNorm() + st.theta.squaredNorm() + D5;
    const std::string wd = at(r, st.t + 1) + " (theta^t vs theta^{t-1}), rho = " + format_general(c.rho);
    add("diff theta: step split",
        "||theta^t - theta^{t-1}||^2 <= 3 cons(theta^t) + 3 cons(theta^{t-1}) + 3 n ||thetabar^t - thetabar^{t-1}||^2",
        D0, D1, sd, wd);
    add("diff theta: step mean", "= 3 cons(theta^t) + 3 cons(theta^{t-1}) + 3 n eta^2 ||dbar^{t-1}||^2", D1, D2, sd,
        wd);
    add("diff theta: step (a)",
        "<= 3 (2 rho^2 cons(theta^{t-1}) + 4 eta^2 rho^2/mu_F^2 cons(y^t) + G^2 eta^2 rho^2/mu_F^2 ||d^{t-1}||^2) + 3 "
        "cons(theta^{t-1}) + 3 n eta^2 ||dbar^{t-1}||^2",
        D2, D3, sd, wd);
    add("diff theta: step (b)", "<= the same with 3 eta^2 ||d^{t-1}||^2 in place of 3 n eta^2 ||dbar^{t-1}||^2", D3, D4,
        sd, wd);
    add("diff theta: step (c)",
        "<= 9 cons(theta^{t-1}) + 12 eta^2 rho^2/mu_F^2 cons(y^t) + 6 G^2 eta^2/mu_F^2 ||d^{t-1}||^2", D4, D5, sd, wd);
  }
  tracking_constant_steps(r, c, out);
  return out;
}

}  // namespace mdnpg::proofs_checks

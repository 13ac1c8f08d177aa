// mdnpg audit: checks someone else's implementation of Algorithm 1 (`alg: moentum pg`) from the
// trace it writes, in the pinned format "mdnpg-audit-1" (README.md, "Auditing an implementation"):
//   {"format": "mdnpg-audit-1", "models": [agent i's model file, relative to the trace],
//    "W": n x n, "step_size": eta, "momentum": beta, "batch": B, "baseline": b,
//    "preconditioner": {"kind": "damped" | "identity" | "sampled-damped", "damping": eps},
//    "iterations": [{"t", "theta": n x d, "v": n x d, "y": n x d (y^{t+1}), "d": n x d,
//                    "trajectories": [[{"states": [s^0..s^H], "actions": [a^0..a^{H-1}]}, ...] per agent]}]}
// d = S A, index s*A + a, tabular softmax policies, theta^1 = W(theta^0 + eta d^0) (NOTATION.md).
//
// Every recorded quantity is recomputed from the models and the recorded inputs of its own step
// (one step at a time, so that one wrong step is reported where it happens and not as drift):
//   trajectory   states and actions in range, rho0(s^0) > 0, P(s^{h+1}|s^h,a^h) > 0;
//   v            v^0 = (1/B) sum_b g(tau_b|theta^0); v^t = beta g(tau|theta^t) + (1 - beta)(v^{t-1} +
//                g(tau|theta^t) - omega g(tau|theta^{t-1})), g of eq. `eq: grad2` with baseline b,
//                omega of eq. `eq important sampling` in log space (core/estimators.hpp);
//   y            y^1 = W v^0, y^{t+1} = W (y^t + v^t - v^{t-1})  (eq. `eq: gt`);
//   d            d^t = H_i^t y_i^{t+1}: (F_i(theta_i^t) + eps I)^{-1} (the exact Fisher of `def fim` of
//                agent i's own model), the identity, or (F_hat(tau) + eps I)^{-1} with the one-trajectory
//                Fisher of the trajectory behind v^t (the first of the batch at t = 0);
//   theta        theta^{t+1} = W (theta^t + eta d^t).
// Each coordinate is compared with a tolerance derived from the sizes and the magnitudes of the
// terms (audit.cpp, next to each formula). As information, a test of whether the recorded actions
// were drawn from pi_{theta_i^t}: Pearson's X^2 of the action counts per (agent, state) against
// their expectations sum_visits pi_{theta_i^t}(a|s), reported as z = (X^2 - df) / sqrt(2 df).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mdnpg::verify {

/// One recomputed coordinate that disagrees with the record.
struct AuditViolation {
  std::string check;  ///< trajectory | v | y | d | theta
  int t = 0, agent = 0;
  int coordinate = -1;  ///< index s*A + a (-1: a trajectory's step, see detail)
  double recorded = 0, recomputed = 0, tolerance = 0;
  std::string detail;  ///< for trajectories: which step and why
  std::string text() const;
};

/// Per check: how many coordinates were compared, how many disagree, and the largest
/// |recorded - recomputed| / tolerance (below 1 for a consistent trace).
struct AuditCheckSummary {
  std::string check;
  long long compared = 0, violated = 0;
  double max_ratio = 0;
};

struct AuditReport {
  std::string trace;  ///< the file
  int agents = 0, params = 0, iterations = 0;
  std::vector<AuditCheckSummary> checks;
  std::vector<AuditViolation> violations;  ///< the first ones (at most kMaxReported), in (t, check, agent) order
  long long violation_count = 0;
  /// The sampling test (information, not a verdict): steps used, z and its one-sided p-value.
  long long sampled_steps = 0;
  double sampling_z = 0, sampling_p = 1;
  bool consistent() const { return violation_count == 0; }
  static constexpr std::size_t kMaxReported = 20;
};

/// Reads and checks the trace. Throws InvalidInput (naming the file, the field with its index,
/// the value and the constraint) for a trace that does not follow the format.
AuditReport audit_trace(const std::string& path);
/// The same on the trace's text; model paths are resolved against `dir`.
AuditReport audit_trace_text(const std::string& text, const std::string& source, const std::string& dir);

/// The report as JSON: {"format": "mdnpg-audit-report-1", "trace", "consistent", "agents", "params",
/// "iterations", "checks": [...], "violations": [...], "violation_count", "sampling_test": {...}}.
nlohmann::json audit_report_json(const AuditReport& r);

}  // namespace mdnpg::verify

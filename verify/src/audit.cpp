// mdnpg audit (audit.hpp): the trace reader and the one-step recomputations, each with the
// tolerance derived next to it. u = 2^-53 is the unit roundoff of double; a computation of K
// roundings on terms whose absolute values sum to m is within K u m of the exact result (the
// standard bound of recursive summation and products, Higham, Accuracy and Stability, ch. 3).
// The trace's implementation and this one round independently, hence the factor 2 in every
// tolerance: tol = 2 K u m per coordinate, with K and m written at each check.
#include "mdnpg/verify/audit.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "mdnpg/core/estimators.hpp"
#include "mdnpg/core/preconditioner.hpp"
#include "mdnpg/core/sampling.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/json_input.hpp"
#include "mdnpg/tabular/model_io.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::verify {
using json = nlohmann::json;
namespace {
using Mat = std::vector<std::vector<double>>;  // n x d, row i = agent i
constexpr double kU = 0x1.0p-53;               // unit roundoff

std::string ix(std::initializer_list<long long> i) { return format_index(i); }

enum class Kind { Damped, Identity, SampledDamped };

struct Step {
  int t = 0;
  Mat theta, v, y, d;
  std::vector<std::vector<core::Trajectory>> tau;  // per agent
};

struct Trace {
  std::vector<tabular::TabularMdp> models;
  std::vector<std::string> model_files;
  Mat W;
  double eta = 0, beta = 0, baseline = 0, eps = 0;
  int batch = 0;
  Kind kind = Kind::Damped;
  std::vector<Step> steps;
};

/// The reader: every field checked for type, shape and range; messages name the file and the field.
class Reader {
 public:
  Reader(std::string source, std::string dir) : src_(std::move(source)), dir_(std::move(dir)) {}

  const json& key(const json& obj, const char* k, const std::string& where = "") const {
    if (!obj.is_object())
      throw InvalidInput(src_, where.empty() ? "(top level)" : where, "", brief_json(obj), "a JSON object");
    auto it = obj.find(k);
    if (it == obj.end()) throw InvalidInput(src_, where.empty() ? k : where + "." + k, "", "missing", "required key");
    return *it;
  }
  double number(const json& j, const std::string& field, const std::string& index) const {
    if (!j.is_number()) throw InvalidInput(src_, field, index, brief_json(j), "a number");
    const double x = j.get<double>();
    if (!std::isfinite(x)) throw InvalidInput(src_, field, index, format_value(x), "finite");
    return x;
  }
  long long integer(const json& j, const std::string& field, const std::string& index, long long lo,
                    long long hi) const {
    if (!j.is_number_integer()) throw InvalidInput(src_, field, index, brief_json(j), "an integer");
    const long long v =
        j.is_number_unsigned() && j.get<unsigned long long>() > (1ULL << 62) ? hi + 1 : j.get<long long>();
    if (v < lo || v > hi)
      throw InvalidInput(src_, field, index, brief_json(j), std::to_string(lo) + " <= value <= " + std::to_string(hi));
    return v;
  }
  const json& array(const json& j, std::size_t n, const std::string& field, const std::string& index,
                    const std::string& what) const {
    if (!j.is_array()) throw InvalidInput(src_, field, index, brief_json(j), "an array (" + what + ")");
    if (j.size() != n)
      throw InvalidInput(src_, field, index, "an array of " + std::to_string(j.size()),
                         "length " + std::to_string(n) + " (" + what + ")");
    return j;
  }
  Mat matrix(const json& j, std::size_t rows, std::size_t cols, const std::string& field) const {
    array(j, rows, field, "", std::to_string(rows) + " x " + std::to_string(cols));
    Mat m(rows, std::vector<double>(cols));
    for (std::size_t r = 0; r < rows; ++r) {
      array(j[r], cols, field, ix({static_cast<long long>(r)}), std::to_string(cols) + " entries per row");
      for (std::size_t c = 0; c < cols; ++c)
        m[r][c] = number(j[r][c], field, ix({static_cast<long long>(r), static_cast<long long>(c)}));
    }
    return m;
  }

  Trace read(const std::string& text) const {
    json root;
    try {
      root = parse_json_limited(text, src_);
    } catch (const json::exception& e) {
      throw InvalidInput(src_, std::string("not valid JSON (") + e.what() + ")");
    }
    Trace tr;
    const json& format = key(root, "format");
    if (format != "mdnpg-audit-1") throw InvalidInput(src_, "format", "", brief_json(format), "\"mdnpg-audit-1\"");
    const json& models = key(root, "models");
    if (!models.is_array() || models.empty() || models.size() > 4096)
      throw InvalidInput(src_, "models", "", brief_json(models), "an array of 1 to 4096 model paths (one per agent)");
    for (std::size_t i = 0; i < models.size(); ++i) {
      if (!models[i].is_string())
        throw InvalidInput(src_, "models", ix({static_cast<long long>(i)}), brief_json(models[i]), "a path (string)");
      const std::filesystem::path p(models[i].get<std::string>());
      tr.model_files.push_back((p.is_absolute() ? p : std::filesystem::path(dir_) / p).string());
      tr.models.push_back(tabular::read_mdp_json(tr.model_files.back()));
      const auto& m0 = tr.models[0];
      if (tr.models.back().num_states() != m0.num_states() || tr.models.back().num_actions() != m0.num_actions())
        throw InvalidInput(
            tr.model_files.back(), "num_states/num_actions", "",
            std::to_string(tr.models.back().num_states()) + " x " + std::to_string(tr.models.back().num_actions()),
            "S x A = " + std::to_string(m0.num_states()) + " x " + std::to_string(m0.num_actions()) + " of " +
                tr.model_files[0] + " (the agents share theta in R^{S A})");
    }
    const std::size_t n = models.size();
    const std::size_t d = static_cast<std::size_t>(tr.models[0].num_states()) * tr.models[0].num_actions();
    tr.W = matrix(key(root, "W"), n, n, "W");
    tr.eta = number(key(root, "step_size"), "step_size", "");
    tr.beta = number(key(root, "momentum"), "momentum", "");
    tr.batch = static_cast<int>(integer(key(root, "batch"), "batch", "", 1, 1'000'000));
    tr.baseline = number(key(root, "baseline"), "baseline", "");
    const json& pre = key(root, "preconditioner");
    const json& kind = key(pre, "kind", "preconditioner");
    if (kind == "damped") {
      tr.kind = Kind::Damped;
    } else if (kind == "identity") {
      tr.kind = Kind::Identity;
    } else if (kind == "sampled-damped") {
      tr.kind = Kind::SampledDamped;
    } else {
      throw InvalidInput(src_, "preconditioner.kind", "", brief_json(kind), "one of damped, identity, sampled-damped");
    }
    if (tr.kind != Kind::Identity) {
      tr.eps = number(key(pre, "damping", "preconditioner"), "preconditioner.damping", "");
      if (!(tr.eps > 0)) throw InvalidInput(src_, "preconditioner.damping", "", format_value(tr.eps), "eps > 0");
    }
    const json& its = key(root, "iterations");
    if (!its.is_array() || its.empty())
      throw InvalidInput(src_, "iterations", "", brief_json(its), "a non-empty array, one entry per t = 0, 1, ...");
    for (std::size_t k = 0; k < its.size(); ++k) {
      const std::string f = "iterations" + ix({static_cast<long long>(k)});
      const json& it = its[k];
      Step st;
      st.t = static_cast<int>(integer(key(it, "t", f), f + ".t", "", 0, 100'000'000));
      if (st.t != static_cast<int>(k))
        throw InvalidInput(src_, f + ".t", "", std::to_string(st.t),
                           "t = " + std::to_string(k) + " (consecutive from 0)");
      st.theta = matrix(key(it, "theta", f), n, d, f + ".theta");
      st.v = matrix(key(it, "v", f), n, d, f + ".v");
      st.y = matrix(key(it, "y", f), n, d, f + ".y");
      st.d = matrix(key(it, "d", f), n, d, f + ".d");
      const json& taus = array(key(it, "trajectories", f), n, f + ".trajectories", "", "one list per agent");
      const std::size_t expect = k == 0 ? static_cast<std::size_t>(tr.batch) : 1;
      for (std::size_t i = 0; i < n; ++i) {
        const std::string fi = f + ".trajectories" + ix({static_cast<long long>(i)});
        array(taus[i], expect, fi, "", k == 0 ? "B trajectories at t = 0" : "the one trajectory behind v^t");
        std::vector<core::Trajectory> list;
        for (std::size_t b = 0; b < expect; ++b)
          list.push_back(trajectory(taus[i][b], tr.models[i], fi + ix({static_cast<long long>(b)})));
        st.tau.push_back(std::move(list));
      }
      tr.steps.push_back(std::move(st));
    }
    return tr;
  }

  /// States and actions as integers of the right count; their range and the model's support are
  /// the `trajectory` check (a violation of the implementation, not of the format).
  core::Trajectory trajectory(const json& j, const tabular::TabularMdp& m, const std::string& f) const {
    const int H = m.horizon();
    const json& s = array(key(j, "states", f), static_cast<std::size_t>(H) + 1, f + ".states", "",
                          "s^0..s^H: H + 1 states, H = " + std::to_string(H) + " of the agent's model");
    const json& a =
        array(key(j, "actions", f), static_cast<std::size_t>(H), f + ".actions", "", "a^0..a^{H-1}: H actions");
    core::Trajectory tau;
    for (std::size_t h = 0; h < s.size(); ++h)
      tau.states.push_back(static_cast<int>(
          integer(s[h], f + ".states", ix({static_cast<long long>(h)}), -(1LL << 31), (1LL << 31) - 1)));
    for (std::size_t h = 0; h < a.size(); ++h)
      tau.actions.push_back(static_cast<int>(
          integer(a[h], f + ".actions", ix({static_cast<long long>(h)}), -(1LL << 31), (1LL << 31) - 1)));
    return tau;
  }

 private:
  std::string src_, dir_;
};

class Auditor {
 public:
  Auditor(Trace& tr, AuditReport& rep) : tr_(tr), rep_(rep) {
    n_ = static_cast<int>(tr.models.size());
    S_ = tr.models[0].num_states();
    A_ = tr.models[0].num_actions();
    d_ = S_ * A_;
    par_ = tabular::SoftmaxParametrization::tabular(S_, A_);
    for (const char* c : {"trajectory", "v", "y", "d", "theta"}) rep_.checks.push_back({c, 0, 0, 0});
  }

  void run() {
    auto& steps = tr_.steps;
    counts_.assign(static_cast<std::size_t>(n_), std::vector<double>(static_cast<std::size_t>(d_), 0.0));
    expected_ = counts_;
    for (std::size_t k = 0; k < steps.size(); ++k) {
      Step& st = steps[k];
      std::vector<std::vector<bool>> valid(static_cast<std::size_t>(n_));
      for (int i = 0; i < n_; ++i)
        for (auto& tau : st.tau[static_cast<std::size_t>(i)]) {  // check_trajectory fills in the rewards
          valid[static_cast<std::size_t>(i)].push_back(check_trajectory(st.t, i, tau));
          if (valid[static_cast<std::size_t>(i)].back()) sampling_terms(i, policy(st.theta, i), tau);
        }
      for (int i = 0; i < n_; ++i) {
        const auto& ok = valid[static_cast<std::size_t>(i)];
        if (std::all_of(ok.begin(), ok.end(), [](bool b) { return b; }))
          check_v(st, k == 0 ? nullptr : &steps[k - 1], i);
      }
      check_y(st, k == 0 ? nullptr : &steps[k - 1]);
      for (int i = 0; i < n_; ++i)
        if (valid[static_cast<std::size_t>(i)][0] || tr_.kind != Kind::SampledDamped) check_d(st, i);
      if (k + 1 < steps.size()) check_theta(st, steps[k + 1]);
    }
    rep_.agents = n_;
    rep_.params = d_;
    rep_.iterations = static_cast<int>(steps.size());
    sampling_statistic();
  }

 private:
  tabular::SoftmaxPolicy<double> policy(const Mat& theta, int i) const {
    return tabular::SoftmaxPolicy<double>(par_, theta[static_cast<std::size_t>(i)]);
  }
  AuditCheckSummary& summary(const std::string& c) {
    for (auto& s : rep_.checks)
      if (s.check == c) return s;
    throw std::logic_error("audit: unknown check " + c);
  }
  void violation(AuditViolation v) {
    ++rep_.violation_count;
    ++summary(v.check).violated;
    if (rep_.violations.size() < AuditReport::kMaxReported) rep_.violations.push_back(std::move(v));
  }
  /// One coordinate: counts it, records the ratio, reports a violation (NaN recomputed: violated).
  void compare(const std::string& check, int t, int i, int k, double recorded, double recomputed, double tol) {
    auto& s = summary(check);
    ++s.compared;
    const double diff = std::abs(recorded - recomputed);
    const double ratio = tol > 0 ? diff / tol : (diff == 0 ? 0 : INFINITY);
    if (ratio > s.max_ratio || std::isnan(ratio)) s.max_ratio = std::isnan(ratio) ? INFINITY : ratio;
    if (!(diff <= tol)) violation({check, t, i, k, recorded, recomputed, tol, ""});
  }

  bool check_trajectory(int t, int i, core::Trajectory& tau) {
    const auto& m = tr_.models[static_cast<std::size_t>(i)];
    auto& s = summary("trajectory");
    ++s.compared;
    const auto bad = [&](int h, const std::string& why) {
      violation({"trajectory", t, i, -1, 0, 0, 0, "step h = " + std::to_string(h) + ": " + why});
      return false;
    };
    const int H = static_cast<int>(tau.actions.size());
    for (int h = 0; h <= H; ++h)
      if (tau.states[static_cast<std::size_t>(h)] < 0 || tau.states[static_cast<std::size_t>(h)] >= S_)
        return bad(h, "state " + std::to_string(tau.states[static_cast<std::size_t>(h)]) + " outside 0.." +
                          std::to_string(S_ - 1));
    for (int h = 0; h < H; ++h)
      if (tau.actions[static_cast<std::size_t>(h)] < 0 || tau.actions[static_cast<std::size_t>(h)] >= A_)
        return bad(h, "action " + std::to_string(tau.actions[static_cast<std::size_t>(h)]) + " outside 0.." +
                          std::to_string(A_ - 1));
    if (!(m.initial_distribution()[static_cast<std::size_t>(tau.states[0])] > 0))
      return bad(0, "s^0 = " + std::to_string(tau.states[0]) + " has rho0(s^0) = 0");
    tau.rewards.assign(static_cast<std::size_t>(H), 0.0);
    for (int h = 0; h < H; ++h) {
      const int a = tau.actions[static_cast<std::size_t>(h)], x = tau.states[static_cast<std::size_t>(h)],
                y = tau.states[static_cast<std::size_t>(h) + 1];
      if (!(m.transition_probability(x, a, y) > 0))
        return bad(h, "P(s' = " + std::to_string(y) + " | s = " + std::to_string(x) + ", a = " + std::to_string(a) +
                          ") = 0 in " + tr_.model_files[static_cast<std::size_t>(i)]);
      tau.rewards[static_cast<std::size_t>(h)] = m.transition_reward(x, a, y);
    }
    return true;
  }

  /// The sampling test's counts: per (agent, state, action), the number of recorded draws N and
  /// its expectation E = sum over the visits of pi_theta_i^t(a|s) (the policy of the draw).
  void sampling_terms(int i, const tabular::SoftmaxPolicy<double>& p, const core::Trajectory& tau) {
    std::vector<double> pi(static_cast<std::size_t>(A_));
    auto& N = counts_[static_cast<std::size_t>(i)];
    auto& E = expected_[static_cast<std::size_t>(i)];
    for (std::size_t h = 0; h < tau.actions.size(); ++h) {
      const auto s = static_cast<std::size_t>(tau.states[h]);
      p.probabilities(tau.states[h], pi.data());
      N[s * static_cast<std::size_t>(A_) + static_cast<std::size_t>(tau.actions[h])] += 1;
      for (int a = 0; a < A_; ++a)
        E[s * static_cast<std::size_t>(A_) + static_cast<std::size_t>(a)] += pi[static_cast<std::size_t>(a)];
      ++rep_.sampled_steps;
    }
  }

  /// Pearson's X^2 = sum (N - E)^2 / E over the (agent, state, action) cells with E > 0, with
  /// df = sum over visited (agent, state) of (actions with E > 0) - 1; reported as
  /// z = (X^2 - df) / sqrt(2 df), approximately N(0, 1) when the actions were drawn from pi.
  void sampling_statistic() {
    double x2 = 0, df = 0;
    for (std::size_t i = 0; i < counts_.size(); ++i)
      for (int s = 0; s < S_; ++s) {
        int cells = 0;
        for (int a = 0; a < A_; ++a) {
          const auto k = static_cast<std::size_t>(s * A_ + a);
          if (expected_[i][k] > 0) {
            x2 += (counts_[i][k] - expected_[i][k]) * (counts_[i][k] - expected_[i][k]) / expected_[i][k];
            ++cells;
          }
        }
        if (cells > 0) df += cells - 1;
      }
    if (df > 0) {
      rep_.sampling_z = (x2 - df) / std::sqrt(2 * df);
      rep_.sampling_p = 0.5 * std::erfc(rep_.sampling_z / std::sqrt(2.0));  // one-sided: X^2 too large
    }
  }

  /// g(tau|theta) and its magnitude m_g,k = (sum_h |psi_k(s^h,a^h)|) (sum_h gamma^h |r^h| + |b|).
  /// K_g = 3H + A + 4 + r_theta: 2H roundings of the two sums, the product, and the relative
  /// error (A + r_theta) u of pi_theta(a|s) = softmax (A terms in the normaliser; exp of a
  /// shifted logit of size up to r_theta = max_s (max_a theta - min_a theta)) in each of the H scores.
  struct Grad {
    std::vector<double> g, mag;
    double K = 0;
  };
  Grad gradient(const tabular::SoftmaxPolicy<double>& p, const std::vector<double>& theta, const core::Trajectory& tau,
                double gamma) const {
    Grad out;
    out.g = core::reinforce_gradient(tau, p, gamma, tr_.baseline);
    out.mag.assign(static_cast<std::size_t>(d_), 0.0);
    std::vector<double> pi(static_cast<std::size_t>(A_));
    double R = std::abs(tr_.baseline), disc = 1;
    for (std::size_t h = 0; h < tau.actions.size(); ++h, disc *= gamma) R += disc * std::abs(tau.rewards[h]);
    for (std::size_t h = 0; h < tau.actions.size(); ++h) {
      const int s = tau.states[h];
      p.probabilities(s, pi.data());
      for (int a = 0; a < A_; ++a)
        out.mag[static_cast<std::size_t>(s * A_ + a)] +=
            std::abs((a == tau.actions[h] ? 1.0 : 0.0) - pi[static_cast<std::size_t>(a)]);
    }
    for (auto& m : out.mag) m *= R;
    double range = 0;
    for (int s = 0; s < S_; ++s) {
      const auto b = theta.begin() + s * A_, e = b + A_;
      range = std::max(range, *std::max_element(b, e) - *std::min_element(b, e));
    }
    out.K = 3.0 * static_cast<double>(tau.actions.size()) + A_ + 4 + range;
    return out;
  }

  void check_v(const Step& st, const Step* prev, int i) {
    const auto& m = tr_.models[static_cast<std::size_t>(i)];
    const auto& th = st.theta[static_cast<std::size_t>(i)];
    const auto p = policy(st.theta, i);
    const auto& rec = st.v[static_cast<std::size_t>(i)];
    if (!prev) {
      // v^0 = (1/B) sum_b g_b: B + 1 roundings on m = (1/B) sum_b |g_b|, plus each g_b's own K_g u m_g.
      std::vector<double> v(static_cast<std::size_t>(d_), 0.0), tol(static_cast<std::size_t>(d_), 0.0);
      const double B = tr_.batch;
      for (const auto& tau : st.tau[static_cast<std::size_t>(i)]) {
        const auto g = gradient(p, th, tau, m.gamma());
        for (int k = 0; k < d_; ++k) {
          v[static_cast<std::size_t>(k)] += g.g[static_cast<std::size_t>(k)] / B;
          tol[static_cast<std::size_t>(k)] +=
              2 * kU *
              ((B + 1) * std::abs(g.g[static_cast<std::size_t>(k)]) + g.K * g.mag[static_cast<std::size_t>(k)]) / B;
        }
      }
      for (int k = 0; k < d_; ++k)
        compare("v", st.t, i, k, rec[static_cast<std::size_t>(k)], v[static_cast<std::size_t>(k)],
                tol[static_cast<std::size_t>(k)]);
      return;
    }
    const auto& tau = st.tau[static_cast<std::size_t>(i)][0];
    const auto& th_old = prev->theta[static_cast<std::size_t>(i)];
    const auto p_old = policy(prev->theta, i);
    const auto& v_prev = prev->v[static_cast<std::size_t>(i)];
    double omega = 0;
    const auto v = core::momentum_estimate(tau, v_prev, p_old, p, m.gamma(), tr_.baseline, tr_.beta, {}, &omega);
    const auto g = gradient(p, th, tau, m.gamma()), g_old = gradient(p_old, th_old, tau, m.gamma());
    // omega = exp(sum_h [log pi_old - log pi_new]): the sum of 2H logs, each with absolute error
    // (A + r) u |log|-sized, gives a relative error of omega of K_w u with
    // K_w = 2 sum_h (|log pi_old(a^h|s^h)| + |log pi_new(a^h|s^h)|) + 2H (A + 4) + 2.
    std::vector<double> lo(static_cast<std::size_t>(A_)), ln(static_cast<std::size_t>(A_));
    double Kw = 2 + 2.0 * static_cast<double>(tau.actions.size()) * (A_ + 4);
    for (std::size_t h = 0; h < tau.actions.size(); ++h) {
      p_old.log_probabilities(tau.states[h], lo.data());
      p.log_probabilities(tau.states[h], ln.data());
      Kw += 2 * (std::abs(lo[static_cast<std::size_t>(tau.actions[h])]) +
                 std::abs(ln[static_cast<std::size_t>(tau.actions[h])]));
    }
    const double b = std::abs(tr_.beta), c = std::abs(1 - tr_.beta);
    for (int k = 0; k < d_; ++k) {
      const auto K = static_cast<std::size_t>(k);
      // v = beta g + (1 - beta)(v_prev + g - omega g_old): 6 roundings on
      // m_v = |beta||g| + |1 - beta|(|v_prev| + |g| + omega |g_old|), plus the errors of g, g_old
      // (K_g u m_g each, scaled by their coefficients) and of omega (K_w u omega |g_old|).
      const double mv =
          b * std::abs(g.g[K]) + c * (std::abs(v_prev[K]) + std::abs(g.g[K]) + omega * std::abs(g_old.g[K]));
      const double tol =
          2 * kU *
          (6 * mv + (b + c) * g.K * g.mag[K] + c * omega * (g_old.K * g_old.mag[K] + Kw * std::abs(g_old.g[K])));
      compare("v", st.t, i, k, rec[K], v[K], tol);
    }
  }

  void check_y(const Step& st, const Step* prev) {
    // y^{t+1}_i = sum_j W_ij (y^t_j + v^t_j - v^{t-1}_j) (y^1 = sum_j W_ij v^0_j): n + 2 roundings
    // on m = sum_j |W_ij| (|y^t_j| + |v^t_j| + |v^{t-1}_j|).
    for (int i = 0; i < n_; ++i)
      for (int k = 0; k < d_; ++k) {
        double y = 0, mag = 0;
        for (int j = 0; j < n_; ++j) {
          const double w = tr_.W[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
          const double vj = st.v[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
          const double x = prev ? prev->y[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] + vj -
                                      prev->v[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)]
                                : vj;
          y += w * x;
          mag += std::abs(w) *
                 (prev ? std::abs(prev->y[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)]) + std::abs(vj) +
                             std::abs(prev->v[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)])
                       : std::abs(vj));
        }
        compare("y", st.t, i, k, st.y[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)], y,
                2 * kU * (n_ + 2) * mag);
      }
  }

  void check_d(const Step& st, int i) {
    const auto& y = st.y[static_cast<std::size_t>(i)];
    const auto& rec = st.d[static_cast<std::size_t>(i)];
    if (tr_.kind == Kind::Identity) {
      for (int k = 0; k < d_; ++k)
        compare("d", st.t, i, k, rec[static_cast<std::size_t>(k)], y[static_cast<std::size_t>(k)], 0.0);
      return;
    }
    const auto p = policy(st.theta, i);
    const auto& m = tr_.models[static_cast<std::size_t>(i)];
    const core::PreconditionerOptions opt{core::PreconditionerKind::FisherDamped, tr_.eps, 1e-12};
    std::vector<double> d, weight(static_cast<std::size_t>(S_), 0.0);  // c_s of block s
    double Kc = 0;                                                     // rounding count behind c_s
    if (tr_.kind == Kind::Damped) {
      const auto an = tabular::analyze(m, p, {.gradient = false, .fisher = true, .keep_state_distributions = false});
      d = core::apply_preconditioner_tabular(tabular::policy_table(p), an.average_occupancy, y, opt);
      weight = an.average_occupancy;
      Kc = 2.0 * m.horizon() * (S_ + 2);  // c_s = (1/H) sum_h d_h(s), d_{h+1} = d_h P_pi: H sums of S A terms
    } else {
      const auto& tau = st.tau[static_cast<std::size_t>(i)][0];
      d = core::apply_preconditioner(core::sampled_fisher(tau, p), y, opt);
      for (std::size_t h = 0; h < tau.actions.size(); ++h)
        weight[static_cast<std::size_t>(tau.states[h])] += 1.0 / static_cast<double>(tau.actions.size());
      Kc = 2.0 * static_cast<double>(tau.actions.size());
    }
    // Block s solves (c_s M_s + eps I) d_s = y_s (M_s = diag pi_s - pi_s pi_s^T, or the sampled
    // (1/H) sum psi psi^T, both with norm <= 2 c_s): cond_s <= (2 c_s + eps) / eps. A backward-stable
    // solve of an A x A system is within 4 A u cond_s |d_s|; the inputs c_s (K_c roundings) and
    // pi_s (A + r_theta) perturb the matrix by (K_c + A + r_theta) u 2 c_s, which moves d_s by at most
    // that times |d_s| / eps. tol_s = 2 u (4 A + K_c + A + r_theta) cond_s (|d_s|_inf + |y_s|_inf / eps).
    const auto& th = st.theta[static_cast<std::size_t>(i)];
    for (int s = 0; s < S_; ++s) {
      double dmax = 0, ymax = 0;
      for (int a = 0; a < A_; ++a) {
        dmax = std::max(dmax, std::abs(d[static_cast<std::size_t>(s * A_ + a)]));
        ymax = std::max(ymax, std::abs(y[static_cast<std::size_t>(s * A_ + a)]));
      }
      const auto b = th.begin() + s * A_, e = b + A_;
      const double range = *std::max_element(b, e) - *std::min_element(b, e);
      const double cond = (2 * weight[static_cast<std::size_t>(s)] + tr_.eps) / tr_.eps;
      const double tol = 2 * kU * (5.0 * A_ + Kc + range) * cond * (dmax + ymax / tr_.eps);
      for (int a = 0; a < A_; ++a)
        compare("d", st.t, i, s * A_ + a, rec[static_cast<std::size_t>(s * A_ + a)],
                d[static_cast<std::size_t>(s * A_ + a)], tol);
    }
  }

  void check_theta(const Step& st, const Step& next) {
    // theta^{t+1}_i = sum_j W_ij (theta^t_j + eta d^t_j): n + 2 roundings on
    // m = sum_j |W_ij| (|theta^t_j| + |eta| |d^t_j|).
    for (int i = 0; i < n_; ++i)
      for (int k = 0; k < d_; ++k) {
        double x = 0, mag = 0;
        for (int j = 0; j < n_; ++j) {
          const double w = tr_.W[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
          const double th = st.theta[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
          const double dj = st.d[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
          x += w * (th + tr_.eta * dj);
          mag += std::abs(w) * (std::abs(th) + std::abs(tr_.eta) * std::abs(dj));
        }
        compare("theta", next.t, i, k, next.theta[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)], x,
                2 * kU * (n_ + 2) * mag);
      }
  }

  Trace& tr_;
  AuditReport& rep_;
  int n_ = 0, S_ = 0, A_ = 0, d_ = 0;
  std::shared_ptr<const tabular::SoftmaxParametrization> par_;
  std::vector<std::vector<double>> counts_, expected_;  // per agent, index s*A + a
};

}  // namespace

std::string AuditViolation::text() const {
  std::string s = check + " at t = " + std::to_string(t) + ", agent " + std::to_string(agent);
  if (coordinate >= 0)
    s += ", coordinate " + std::to_string(coordinate) + ": recorded " + format_general(recorded, 17) + ", recomputed " +
         format_general(recomputed, 17) + ", tolerance " + format_general(tolerance, 3);
  if (!detail.empty()) s += ": " + detail;
  return s;
}

AuditReport audit_trace_text(const std::string& text, const std::string& source, const std::string& dir) {
  Trace tr = Reader(source, dir).read(text);
  AuditReport rep;
  rep.trace = source;
  Auditor(tr, rep).run();
  return rep;
}

AuditReport audit_trace(const std::string& path) {
  return audit_trace_text(tabular::read_text_file(path), path, std::filesystem::path(path).parent_path().string());
}

json audit_report_json(const AuditReport& r) {
  json checks = json::array(), viol = json::array();
  for (const auto& c : r.checks)
    checks.push_back({{"check", c.check},
                      {"compared", c.compared},
                      {"violated", c.violated},
                      {"max_ratio", std::isfinite(c.max_ratio) ? json(c.max_ratio) : json("inf")}});
  const auto num = [](double x) { return std::isfinite(x) ? json(x) : json(format_value(x)); };
  for (const auto& v : r.violations)
    viol.push_back({{"check", v.check},
                    {"t", v.t},
                    {"agent", v.agent},
                    {"coordinate", v.coordinate},
                    {"recorded", num(v.recorded)},
                    {"recomputed", num(v.recomputed)},
                    {"tolerance", num(v.tolerance)},
                    {"detail", v.detail},
                    {"text", v.text()}});
  return {{"format", "mdnpg-audit-report-1"},
          {"trace", r.trace},
          {"consistent", r.consistent()},
          {"agents", r.agents},
          {"params", r.params},
          {"iterations", r.iterations},
          {"checks", checks},
          {"violation_count", r.violation_count},
          {"violations", viol},
          {"sampling_test",
           {{"steps", r.sampled_steps},
            {"z", r.sampling_z},
            {"p_value", r.sampling_p},
            {"note",
             "information, not a verdict: Pearson's X^2 of the recorded actions per (agent, state) against the "
             "policies they were drawn from, z = (X^2 - df) / sqrt(2 df), about N(0, 1) when the actions were drawn "
             "from pi_theta_i^t; p one-sided"}}}};
}

}  // namespace mdnpg::verify

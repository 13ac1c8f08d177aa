// The training runs of the experiments through the method registry, and the statistics of a
// figure's series (experiments_parts.hpp).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "experiments_parts.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::verify::experiments_internal {

// The paper's experiments precondition MDNPG with the one-trajectory sampled Fisher (§`section
// experiments`, the sample version of `def fim`), damped by 0.1 as the released code.
const Algorithm kMdnpg{"MDNPG", "mdnpg", {{"sampled-fisher", true}}};
const Algorithm kMdpgt{"MDPGT", "mdpgt", {}};
const Algorithm kEntropyPg{"PG with entropy", "entropy-pg", {{"entropy-weight", 0.01}}};
const Algorithm kMomentumNpg{"momentum NPG", "mdnpg", {{"sampled-fisher", true}}};  // MDNPG with n = 1
const Algorithm kMomentumPg{"momentum PG", "mdpgt", {}};                            // MDPGT with n = 1
const Algorithm kSrvrNpg{"SRVR-NPG", "srvr-npg", {}};  // m = 10, N = 10, B = 1, damped exact Fisher
// Its own defaults (Adam; dual 0.3, value 0.03, lambda 0.01: value_propagation.hpp); the policy step is the RunSpec's
// eta.
const Algorithm kValuePropagation{"value propagation", "value-propagation", {}};
const Algorithm kPpo{"PPO", "ppo", {}};  // 10 epochs, K = 8, eps = 0.2 (lib/BASELINES.md)

std::string RunSpec::config_key() const {
  std::ostringstream os;
  os << std::setprecision(17) << setting->key << "/" << algorithm->label << "/eta=" << step_size << "/beta=" << momentum
     << "/T=" << iterations;
  if (baseline != 0) os << "/b=" << baseline;
  return os.str();
}

namespace {
/// FNV-1a of a configuration key: a stable stream id (no std::hash, which differs between
/// implementations).
std::uint64_t stable_id(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}
}  // namespace

RunOutcome execute(const RunSpec& r, std::uint64_t root_seed) {
  const auto& m = r.setting->models;
  const std::uint64_t seed =
      derive_seed(derive_seed(root_seed, stable_id(r.config_key())), static_cast<std::uint64_t>(r.replicate));
  const auto& method = core::find_method(r.algorithm->method);
  core::MethodValues values = r.algorithm->options;
  values.emplace("momentum", r.momentum);  // used by the methods that take it
  // B = 1, one thread per run (the runs are the parallel unit); b for the methods that use it.
  const core::CommonOptions common{
      .step_size = r.step_size, .iterations = r.iterations, .baseline = r.baseline, .seed = seed};
  const auto res = core::run_method(method.name, m, core::InProcessCommunicator(r.setting->W),
                                    core::initial_parameters(m), common, core::select_options(method, values));
  RunOutcome out;
  for (const auto& rec : res.records) {
    out.values.push_back(rec.value_at_mean);
    out.consensus.push_back(rec.consensus_error);
    out.tracking.push_back(rec.tracking_error);
  }
  if (res.status.diverged) {  // unknown from the breakdown on: NaN (null in the documents, a gap in the plot)
    out.diverged = res.status.text();
    const auto len = static_cast<std::size_t>(r.iterations) + 1;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.values.resize(len, nan);
    out.consensus.resize(len, nan);
    out.tracking.resize(len, nan);
  }
  const Eigen::VectorXd tb = res.theta_final.rowwise().mean();
  out.theta_bar.assign(tb.data(), tb.data() + tb.size());
  return out;
}

// ---- statistics --------------------------------------------------------------------------------

/// Mean and sample standard deviation (n - 1; 0 for one value).
Band band(const std::vector<double>& xs) {
  Band b;
  for (double x : xs) b.mean += x / static_cast<double>(xs.size());
  if (xs.size() > 1) {
    double ss = 0;
    for (double x : xs) ss += (x - b.mean) * (x - b.mean);
    b.sd = std::sqrt(ss / static_cast<double>(xs.size() - 1));
  }
  return b;
}

json series(const std::string& name, const std::vector<const RunOutcome*>& runs, std::vector<double> RunOutcome::*curve,
            BandKind kind) {
  const int T = static_cast<int>(((*runs[0]).*curve).size()) - 1;
  const int stride = std::max(1, (T + 499) / 500);
  int diverged = 0;
  json texts = json::array();
  for (const auto* r : runs)
    if (!r->diverged.empty()) {
      ++diverged;
      texts.push_back(r->diverged);
    }
  const std::string shown =
      diverged == 0 ? name
                    : name + " (" + std::to_string(diverged) + " of " + std::to_string(runs.size()) + " runs diverged)";
  json s = {
      {"name", shown}, {"x", json::array()}, {"mean", json::array()}, {"lo", json::array()}, {"hi", json::array()}};
  if (diverged > 0) s["diverged"] = texts;
  for (int t = 0; t <= T; ++t) {
    if (t % stride != 0 && t != T) continue;
    std::vector<double> v;
    for (const auto* r : runs) v.push_back((r->*curve)[static_cast<std::size_t>(t)]);
    const Band b = band(v);
    s["x"].push_back(t);
    if (kind == BandKind::Sd) {
      s["mean"].push_back(b.mean);
      s["lo"].push_back(b.mean - b.sd);
      s["hi"].push_back(b.mean + b.sd);
    } else {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      auto positive = [](double x) { return x > 0 ? json(x) : json(nullptr); };
      s["mean"].push_back(positive(b.mean));
      s["lo"].push_back(positive(*lo));
      s["hi"].push_back(positive(*hi));
    }
  }
  return s;
}

const char* const kBandNote =
    "y = exact V(thetabar^t) (tabular DP, no sampling), mean over seeds; band lo/hi = mean -/+ 1 sample standard "
    "deviation over seeds.";

}  // namespace mdnpg::verify::experiments_internal

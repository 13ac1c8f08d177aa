// The rate study's controls with known rates and its power analysis (rate_controls.hpp).
#include "mdnpg/verify/rate_controls.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "mdnpg/core/baselines.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/verify/rate_detail.hpp"

namespace mdnpg::verify {

std::vector<RateControlKind> rate_control_kinds() {
  return {{"control: sigma fixed", 0.0, -1.0 / 3.0}, {"control: sigma T^-1/6", 1.0 / 6.0, -2.0 / 3.0}};
}

namespace {
core::AgentModels control_models(const RateStudyOptions& o) {
  RateStudyOptions garnet = o;
  garnet.user = nullptr;  // the controls run on the study's Garnet of agent 0, whatever the instance
  return detail::cell_models(garnet, 1);
}

double norm2(const std::vector<double>& g) {
  double s = 0;
  for (double x : g) s += x * x;
  return s;
}
}  // namespace

std::vector<double> regularized_maximizer(const RateStudyOptions& o, const RateControlOptions& c) {
  const auto models = control_models(o);
  const auto& mdp = models.mdps.front();
  std::vector<double> theta = core::initial_parameters(models);
  // Exact gradient ascent with eta = 1 (J_lambda is smooth with a constant of order 1 on these
  // Garnets); stops at ||grad J_lambda||^2 <= 1e-24, far below any floor the controls measure.
  for (int it = 0; it < kMaximizerIterations; ++it) {
    const tabular::SoftmaxPolicy<double> pi(models.parametrization, theta);
    const auto g = core::exact_entropy_regularized(mdp, pi, c.lambda).regularized_gradient;
    if (norm2(g) <= 1e-24) return theta;
    for (std::size_t j = 0; j < theta.size(); ++j) theta[j] += g[j];
  }
  throw std::runtime_error("rate controls: gradient ascent on J_lambda did not reach ||grad||^2 <= 1e-24");
}

double run_rate_control(const RateStudyOptions& o, const RateControlOptions& c, const RateControlKind& k, int T,
                        std::uint64_t seed, const std::vector<double>& theta0) {
  if (T < 1) throw std::invalid_argument("run_rate_control: T must be >= 1");
  const core::AgentModels models = control_models(o);
  const auto& mdp = models.mdps.front();
  std::vector<double> theta = theta0;
  const double eta = c.c_eta * std::pow(static_cast<double>(T), -1.0 / 3.0);
  const double sigma = c.sigma * std::pow(static_cast<double>(T), -k.sigma_exponent);
  // The control's own stream, apart from the study's algorithms' (derive_seed(seed, 0) is agent 0's).
  Rng rng(derive_seed(seed, 0x636f6e74726f6cULL));  // "control"
  double sum = 0;
  for (int t = 0;; ++t) {
    const tabular::SoftmaxPolicy<double> pi(models.parametrization, theta);
    const auto ex = core::exact_entropy_regularized(mdp, pi, c.lambda);
    sum += norm2(ex.regularized_gradient);
    if (t == T) break;
    for (std::size_t j = 0; j < theta.size(); ++j)
      theta[j] += eta * (ex.regularized_gradient[j] + sigma * rng.normal());
  }
  return sum / static_cast<double>(T + 1);
}

int seeds_to_separate(double sd) {
  if (!(sd >= 0) || !std::isfinite(sd)) throw std::invalid_argument("seeds_to_separate: sd must be finite and >= 0");
  if (sd == 0) return 2;
  // The half-width falls monotonically in S: bisect on [2, kMaxSeedsNeeded].
  auto half = [sd](int S) {
    const boost::math::students_t dist(S - 1);
    return boost::math::quantile(boost::math::complement(dist, 0.025)) * sd / std::sqrt(static_cast<double>(S));
  };
  if (half(2) < kSeparationHalfGap) return 2;
  if (!(half(kMaxSeedsNeeded) < kSeparationHalfGap)) return kMaxSeedsNeeded + 1;
  int lo = 2, hi = kMaxSeedsNeeded;  // half(lo) >= gap > half(hi)
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (half(mid) < kSeparationHalfGap ? hi : lo) = mid;
  }
  return hi;
}

std::vector<RateControlResult> run_rate_controls(const RateStudyOptions& o, const RateControlOptions& c) {
  std::vector<RateControlResult> out;
  const auto start = regularized_maximizer(o, c);
  for (const auto& k : rate_control_kinds()) {
    RateControlResult r;
    r.kind = k;
    r.iterations = o.iterations;
    std::vector<std::pair<std::vector<double>, std::vector<double>>> per_seed;
    for (int s = 0; s < o.seeds; ++s) {
      // The replicate's run seed of the study (rate_study.hpp), so the controls share its seeds.
      const std::uint64_t seed = derive_seed(derive_seed(o.root_seed, kRunStream), static_cast<std::uint64_t>(s));
      std::vector<double> x, y;
      for (int T : o.iterations) {
        x.push_back(T);
        y.push_back(run_rate_control(o, c, k, T, seed, start));
      }
      r.measured.push_back(y);
      per_seed.emplace_back(std::move(x), std::move(y));
    }
    r.estimate = estimate_slope(per_seed);
    const double lo = r.estimate.ci_low, hi = r.estimate.ci_high, claimed = kClaimedExponent;
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      r.verdict = "undetermined (fewer than 2 seeds)";
      r.passed = false;
    } else if (k.expected_exponent > claimed) {  // the slow control: the fit must exclude -2/3
      r.passed = lo > claimed;
      r.verdict = r.passed ? "rejects -2/3, as its known rate -1/3 requires"
                           : "does not reject -2/3 although its rate is -1/3: the study lacks the power";
    } else {  // the fast control: -2/3 must stay inside the CI
      r.passed = lo <= claimed && claimed <= hi;
      r.verdict = r.passed ? "does not reject -2/3, as its known rate -2/3 requires"
                           : "rejects -2/3 although its rate is -2/3: the fit is biased at this T grid";
    }
    const double sd = r.estimate.per_seed_sd;
    r.seeds_needed = std::isfinite(sd) ? seeds_to_separate(sd) : 0;
    out.push_back(std::move(r));
  }
  return out;
}

std::string power_summary(const std::vector<RateControlResult>& controls) {
  bool all = !controls.empty();
  int seeds = 0, needed = 0;
  for (const auto& r : controls) {
    all = all && r.passed;
    seeds = r.estimate.seeds;
    needed = std::max(needed, r.seeds_needed);
  }
  const std::string need =
      needed > kMaxSeedsNeeded ? "more than " + std::to_string(kMaxSeedsNeeded) : std::to_string(needed);
  return all ? "the controls pass: at " + std::to_string(seeds) +
                   " seeds the fit tells a -1/3 rate from a -2/3 one (their spread needs " + need + " seeds)"
             : "the study lacks the power to tell -1/3 from -2/3 at " + std::to_string(seeds) +
                   " seeds (a control failed; the controls' spread needs " + need + " seeds)";
}

}  // namespace mdnpg::verify

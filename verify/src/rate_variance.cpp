// The variance-dominated instance of the rate study (rate_controls.hpp): MDNPG with and without
// variance reduction, and decentralized PG, on the entropy-regularized objective of identical tasks.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mdnpg/core/baselines.hpp"
#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/tabular/text.hpp"
#include "mdnpg/verify/parallel_map.hpp"
#include "mdnpg/verify/rate_controls.hpp"
#include "mdnpg/verify/rate_detail.hpp"

namespace mdnpg::verify {

std::vector<std::pair<std::string, double>> variance_algorithms() {
  return {
      {"mdnpg", -2.0 / 3.0}, {"mdnpg, beta = 1 (no variance reduction)", -1.0 / 3.0}, {"decentralized-pg", -1.0 / 3.0}};
}

namespace {
RateStudyOptions identical_tasks(const RateStudyOptions& o) {
  RateStudyOptions g = o;
  g.user = nullptr;  // the controls' Garnet (agent 0's), whatever the study's instance
  g.same_model = true;
  return g;
}
}  // namespace

double run_variance_cell(const RateStudyOptions& o, const VarianceStudyOptions& v, std::size_t k, int T,
                         std::uint64_t seed, const std::vector<double>& theta0) {
  if (T < 1) throw std::invalid_argument("run_variance_cell: T must be >= 1");
  const RateStudyOptions g = identical_tasks(o);
  const core::AgentModels models = detail::cell_models(g, v.agents);
  const core::InProcessCommunicator comm(detail::cell_mixing_matrix(g, "ring", v.agents));
  const RateSchedule sch = corollary_schedule(v.constants, v.agents, T);
  core::RunControl ctl;
  ctl.keep_iterates = true;
  ctl.exact_every = 0;  // the records are V's; the measured quantity is J_lambda's, computed below
  core::RunResult res;
  if (k == 2) {
    core::EntropyPgOptions e;
    e.step_size = sch.step_size;
    e.entropy_weight = v.lambda;
    e.iterations = T;
    e.seed = seed;
    res = core::run_entropy_regularized_pg(models, comm, theta0, e, ctl);
  } else {
    core::MdnpgOptions m = detail::mdnpg_options(o, RateAlgorithm::Mdnpg);
    m.step_size = sch.step_size;
    m.momentum = k == 0 ? sch.momentum : 1.0;
    m.batch_size = sch.batch_size;
    m.iterations = T;
    m.seed = seed;
    m.entropy_weight = v.lambda;
    res = core::run_mdnpg(models, comm, theta0, m, ctl);
  }
  if (res.status.diverged) return std::numeric_limits<double>::quiet_NaN();
  // mean over t = 0..T and agents of ||grad J_lambda(theta_i^t)||^2 (every agent's task is the same).
  const auto& mdp = models.mdps.front();
  double sum = 0;
  for (const auto& Th : res.theta_history)
    for (Eigen::Index i = 0; i < Th.cols(); ++i) {
      const Eigen::VectorXd c = Th.col(i);
      const tabular::SoftmaxPolicy<double> pi(models.parametrization,
                                              std::vector<double>(c.data(), c.data() + c.size()));
      for (double x : core::exact_entropy_regularized(mdp, pi, v.lambda).regularized_gradient) sum += x * x;
    }
  return sum / static_cast<double>(res.theta_history.size() * static_cast<std::size_t>(v.agents));
}

VarianceStudyResult run_variance_study(const RateStudyOptions& o, const VarianceStudyOptions& v) {
  VarianceStudyResult out;
  out.options = v;
  RateControlOptions c;
  c.lambda = v.lambda;
  const auto start = regularized_maximizer(o, c);  // theta*_lambda of the controls' Garnet
  const std::vector<double> theta0(start.begin(), start.end());
  const auto algs = variance_algorithms();
  const std::size_t A = algs.size(), S = static_cast<std::size_t>(o.seeds), K = o.iterations.size();
  std::vector<double> m(A * S * K);
  parallel_map(m.size(), o.threads, [&](std::size_t j) {
    const std::size_t a = j / (S * K), s = (j / K) % S, t = j % K;
    const std::uint64_t seed = derive_seed(derive_seed(o.root_seed, kRunStream), static_cast<std::uint64_t>(s));
    m[j] = run_variance_cell(o, v, a, o.iterations[t], seed, theta0);
  });
  for (std::size_t a = 0; a < A; ++a) {
    VarianceFit f;
    f.name = algs[a].first;
    f.expected_exponent = algs[a].second;
    f.iterations = o.iterations;
    std::vector<std::pair<std::vector<double>, std::vector<double>>> per_seed;
    for (std::size_t s = 0; s < S; ++s) {
      std::vector<double> x, y;
      for (std::size_t t = 0; t < K; ++t) {
        x.push_back(o.iterations[t]);
        y.push_back(m[(a * S + s) * K + t]);
      }
      f.measured.push_back(y);
      per_seed.emplace_back(std::move(x), std::move(y));
    }
    bool fittable = true;
    for (const auto& row : f.measured)
      for (double y : row) fittable = fittable && std::isfinite(y) && y > 0;
    if (!fittable) {  // a run stopped at a non-finite quantity: no fit, and the summary says so
      f.estimate = f.top_decade = interval_over_seeds({});  // NaN slope and interval
      f.verdict = "undetermined (a run diverged)";
      out.fits.push_back(std::move(f));
      continue;
    }
    f.estimate = estimate_slope(per_seed);
    const int T_max = *std::max_element(o.iterations.begin(), o.iterations.end());
    auto top = per_seed;
    for (auto& [x, y] : top)
      for (std::size_t t = x.size(); t-- > 0;)
        if (10 * x[t] < T_max) {
          x.erase(x.begin() + static_cast<std::ptrdiff_t>(t));
          y.erase(y.begin() + static_cast<std::ptrdiff_t>(t));
        }
    f.top_decade = !top.empty() && top.front().first.size() >= 2 ? estimate_slope(top) : interval_over_seeds({});
    f.verdict = a == 0 ? slope_verdict(f.estimate) : kNoVerdict;
    const double sd = f.estimate.per_seed_sd;
    f.seeds_needed = std::isfinite(sd) ? seeds_to_separate(sd) : 0;
    out.fits.push_back(std::move(f));
  }
  // The paired difference of slopes, seed by seed (common random numbers across the algorithms).
  const auto& b0 = out.fits[0].estimate.per_seed_slopes;
  const auto& b1 = out.fits[1].estimate.per_seed_slopes;
  std::vector<double> diff;
  for (std::size_t s = 0; s < std::min(b0.size(), b1.size()); ++s) diff.push_back(b1[s] - b0[s]);
  out.difference = interval_over_seeds(std::move(diff));
  const auto& d = out.difference;
  out.separate = std::isfinite(d.ci_low) && d.ci_low > 0;
  const auto& f0 = out.fits[0].estimate;
  const auto& f1 = out.fits[1].estimate;
  out.summary = "mdnpg " + format_general(f0.slope, 3) + " [" + format_general(f0.ci_low, 3) + ", " +
                format_general(f0.ci_high, 3) + "], without variance reduction " + format_general(f1.slope, 3) + " [" +
                format_general(f1.ci_low, 3) + ", " + format_general(f1.ci_high, 3) + "]; the difference " +
                format_general(d.slope, 3) + " [" + format_general(d.ci_low, 3) + ", " + format_general(d.ci_high, 3) +
                "] " + (out.separate ? "excludes 0: the slopes separate" : "contains 0: the slopes do not separate") +
                " at " + std::to_string(d.seeds) + " seeds (theory: -2/3 and -1/3)";
  const auto& t0 = out.fits[0].top_decade;
  const auto& t1 = out.fits[1].top_decade;
  if (t0.seeds > 0 && t1.seeds > 0)
    out.summary += "; over the grid's top decade: mdnpg " + format_general(t0.slope, 3) + " [" +
                   format_general(t0.ci_low, 3) + ", " + format_general(t0.ci_high, 3) +
                   "], without variance reduction " + format_general(t1.slope, 3) + " [" +
                   format_general(t1.ci_low, 3) + ", " + format_general(t1.ci_high, 3) + "]";
  return out;
}

}  // namespace mdnpg::verify

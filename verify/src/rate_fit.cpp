// The rate study's log-log slope fits (rate_fit.hpp): OLS per seed, the Student-t interval over
// seeds, the verdict against the claimed exponent, and the fits over a sweep's cells.
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "mdnpg/tabular/text.hpp"
#include "mdnpg/verify/rate_fit.hpp"

namespace mdnpg::verify {

LineFit fit_loglog(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2)
    throw std::invalid_argument("fit_loglog: need >= 2 points of equal-length x, y");
  const auto m = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(x[k] > 0 && y[k] > 0 && std::isfinite(x[k]) && std::isfinite(y[k])))
      throw std::invalid_argument("fit_loglog: x and y must be positive and finite");
    mx += std::log(x[k]) / m;
    my += std::log(y[k]) / m;
  }
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double dx = std::log(x[k]) - mx;
    sxx += dx * dx;
    sxy += dx * (std::log(y[k]) - my);
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_loglog: need >= 2 distinct x");
  const double b = sxy / sxx;
  return {b, my - b * mx};
}

SlopeEstimate interval_over_seeds(std::vector<double> per_seed_slopes, double confidence) {
  SlopeEstimate e;
  e.seeds = static_cast<int>(per_seed_slopes.size());
  e.per_seed_slopes = std::move(per_seed_slopes);
  e.ci_low = e.ci_high = std::numeric_limits<double>::quiet_NaN();
  if (e.per_seed_slopes.empty()) {
    e.slope = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  double ms = 0;
  for (double b : e.per_seed_slopes) ms += b;
  const double S = static_cast<double>(e.seeds);
  e.slope = ms / S;
  if (e.seeds < 2) return e;
  double var = 0;
  for (double b : e.per_seed_slopes) var += (b - e.slope) * (b - e.slope);
  var /= S - 1;
  e.per_seed_sd = std::sqrt(var);
  const boost::math::students_t dist(S - 1);
  const double q = boost::math::quantile(boost::math::complement(dist, (1 - confidence) / 2));
  const double half = q * std::sqrt(var / S);
  e.ci_low = e.slope - half;
  e.ci_high = e.slope + half;
  return e;
}

SlopeEstimate estimate_slope(const std::vector<std::pair<std::vector<double>, std::vector<double>>>& per_seed,
                             double confidence) {
  if (per_seed.empty()) throw std::invalid_argument("estimate_slope: no seeds");
  std::vector<double> slopes;
  double mi = 0;
  for (const auto& [x, y] : per_seed) {
    const auto f = fit_loglog(x, y);
    slopes.push_back(f.slope);
    mi += f.intercept;
  }
  SlopeEstimate e = interval_over_seeds(std::move(slopes), confidence);
  e.intercept = mi / static_cast<double>(per_seed.size());
  return e;
}

std::string slope_verdict(const SlopeEstimate& e, double claimed) {
  if (!std::isfinite(e.ci_low) || !std::isfinite(e.ci_high)) return "undetermined";
  if (e.ci_low > claimed) return "slower than claimed";
  // ci_low <= claimed: a slope at least as steep as claimed is within the CI. If the CI also
  // reaches 0, "no decay" is within it too: the data cannot tell the claim from no decay.
  return e.ci_high >= 0 ? "inconclusive" : "consistent";
}

std::string RateFit::describe() const {
  const auto g = [](double x) { return format_general(x, 4); };
  std::string s = to_string(algorithm) + " " + topology + " slope in ";
  if (kind == "nT")
    s += "nT";
  else if (kind == "T")
    s += "T at n = " + std::to_string(fixed);
  else
    s += "n at T = " + std::to_string(fixed);
  return s + ": " + g(estimate.slope) + " 95% CI [" + g(estimate.ci_low) + ", " + g(estimate.ci_high) + "] (" +
         std::to_string(estimate.seeds) + " seeds, " + std::to_string(points) +
         " cells each; claimed <= -2/3): " + verdict;
}

namespace {
/// The fit of one design over the cells `mine` of (algorithm a, topology): the cells select keeps,
/// at x = x_of(cell); none when fewer than 2 distinct x.
template <class Select, class XOf>
void add_fit(const RateStudyOptions& o, const std::vector<const CellResult*>& mine, RateAlgorithm a,
             const std::string& topo, const std::string& kind, int fixed, Select select, XOf x_of,
             std::vector<RateFit>& fits) {
  std::vector<std::pair<std::vector<double>, std::vector<double>>> per_seed(static_cast<std::size_t>(o.seeds));
  std::set<double> distinct;
  int diverged = 0;
  for (const auto* c : mine) {
    if (!select(*c)) continue;
    diverged += c->diverged.empty() ? 0 : 1;
    auto& [x, y] = per_seed[static_cast<std::size_t>(c->cell.seed_index)];
    x.push_back(x_of(*c));
    y.push_back(c->measured);
    distinct.insert(x_of(*c));
  }
  if (distinct.size() < 2) return;
  RateFit f;
  f.algorithm = a;
  f.topology = topo;
  f.kind = kind;
  f.fixed = fixed;
  f.points = static_cast<int>(per_seed[0].first.size());
  try {
    f.estimate = estimate_slope(per_seed);
    // Verdict words only for the algorithm whose claim the -2/3 is (the Remark after Corollary
    // `corollary` is about MDNPG); the baselines get their slope and CI.
    f.verdict = a == RateAlgorithm::Mdnpg ? slope_verdict(f.estimate) : std::string(kNoVerdict);
  } catch (const std::invalid_argument&) {  // a non-finite or zero measured value
    f.estimate.slope = f.estimate.ci_low = f.estimate.ci_high = std::numeric_limits<double>::quiet_NaN();
    f.estimate.seeds = o.seeds;
    f.verdict = diverged > 0 ? "undetermined (" + std::to_string(diverged) + " of its runs diverged: see the cells)"
                             : "undetermined (a measured value is not positive and finite)";
  }
  fits.push_back(f);
}
}  // namespace

std::vector<RateFit> fit_rates(const RateStudyOptions& o, const std::vector<CellResult>& cells) {
  std::vector<RateFit> fits;
  for (auto a : o.algorithms) {
    for (const auto& topo : o.topologies) {
      // The cells of this (algorithm, topology), the shared n = 1 cells included.
      std::vector<const CellResult*> mine;
      for (const auto& c : cells)
        if (c.cell.algorithm == a && (c.cell.topology == topo || c.cell.topology == "single")) mine.push_back(&c);
      add_fit(
          o, mine, a, topo, "nT", 0, [](const CellResult&) { return true; },
          [](const CellResult& c) { return static_cast<double>(c.cell.agents) * c.cell.iterations; }, fits);
      for (int n : o.agents)
        add_fit(
            o, mine, a, topo, "T", n, [n](const CellResult& c) { return c.cell.agents == n; },
            [](const CellResult& c) { return static_cast<double>(c.cell.iterations); }, fits);
      for (int T : o.iterations)
        add_fit(
            o, mine, a, topo, "n", T, [T](const CellResult& c) { return c.cell.iterations == T; },
            [](const CellResult& c) { return static_cast<double>(c.cell.agents); }, fits);
    }
  }
  return fits;
}

}  // namespace mdnpg::verify

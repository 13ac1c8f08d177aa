// The rate section (sections.hpp) of one rate document: the rate plot and the speedup plot per
// topology, the Fisher heat maps and the table of fits, against the document's claimed exponent.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "sections.hpp"
#include "statistics.hpp"

namespace mdnpg::reports::detail {
namespace {

/// The plain statement of a theorem-schedule study, derived from its cells: the range of the
/// Theorem's step, how the measured quantity changes from the smallest to the largest T at equal
/// (algorithm, topology, n) (ratio of geometric means over seeds), and the count of cells where
/// the Theorem's conditions hold.
std::string theorem_section_text(const std::vector<RateCellRecord>& cells) {
  double eta_lo = std::numeric_limits<double>::infinity(), eta_hi = 0;
  int total = 0, hold = 0;
  std::map<std::tuple<std::string, std::string, int>, std::map<int, std::vector<double>>> by_T;
  for (const auto& c : cells) {
    if (std::isfinite(c.step_size)) {
      eta_lo = std::min(eta_lo, c.step_size);
      eta_hi = std::max(eta_hi, c.step_size);
    }
    if (c.theorem) {
      ++total;
      hold += c.theorem->conditions_hold ? 1 : 0;
    }
    if (c.measured > 0) by_T[{c.algorithm, c.topology, c.agents}][c.iterations].push_back(c.measured);
  }
  double r_lo = std::numeric_limits<double>::infinity(), r_hi = 0;
  int Tmin = 0, Tmax = 0;
  for (const auto& [key, m] : by_T) {
    if (m.size() < 2) continue;
    const double ratio = geometric_mean(m.rbegin()->second) / geometric_mean(m.begin()->second);
    r_lo = std::min(r_lo, ratio);
    r_hi = std::max(r_hi, ratio);
    Tmin = m.begin()->first;
    Tmax = m.rbegin()->first;
  }
  std::string t = "Result: ";
  if (eta_hi > 0)
    t += "the Theorem's step eta is between " + fmt(eta_lo, 3) + " and " + fmt(eta_hi, 3) + " over the cells; ";
  if (r_hi > 0) {
    t += "from T = " + std::to_string(Tmin) + " to T = " + std::to_string(Tmax) +
         " (equal n) the measured quantity changes by a factor between " + fmt(r_lo, 6) + " and " + fmt(r_hi, 6);
    if (r_lo > 0.99 && r_hi < 1.01)
      t += ", i.e. it does not decrease measurably (within 1%)";
    else if (r_hi < 1)
      t += ", i.e. it decreases";
    t += "; ";
  }
  t += "the Theorem's conditions (eta < eta_max and beta_min(eta) <= beta < 1/n, with W_omega = 0) hold in " +
       std::to_string(hold) + " of " + std::to_string(total) + " cells.";
  return t;
}

/// What the figures of one document are drawn from: its cells grouped by (n, T) per (algorithm,
/// topology), its fits, the algorithms and topologies in order of appearance, the largest T.
struct RateData {
  const RateDocument& doc;
  std::vector<std::string> topologies, algorithms;
  int max_T = 0;
  std::string claimed;  ///< exponent_text(doc.claimed_exponent)

  explicit RateData(const RateDocument& d) : doc(d), claimed(exponent_text(d.claimed_exponent)) {
    for (const auto& c : d.cells) {
      if (c.topology != "single" && std::find(topologies.begin(), topologies.end(), c.topology) == topologies.end())
        topologies.push_back(c.topology);
      if (std::find(algorithms.begin(), algorithms.end(), c.algorithm) == algorithms.end())
        algorithms.push_back(c.algorithm);
      max_T = std::max(max_T, c.iterations);
    }
    if (topologies.empty()) topologies.push_back("single");
  }
  /// The positive measured values of (algorithm, topology), the shared n = 1 cells included, by (n, T).
  std::map<std::pair<int, int>, std::vector<double>> groups(const std::string& a, const std::string& t) const {
    std::map<std::pair<int, int>, std::vector<double>> g;
    for (const auto& c : doc.cells)
      if (c.algorithm == a && (c.topology == t || c.topology == "single") && c.measured > 0)
        g[{c.agents, c.iterations}].push_back(c.measured);
    return g;
  }
  const RateFitRecord* find_fit(const std::string& a, const std::string& t, const std::string& kind, int fixed) const {
    for (const auto& f : doc.fits)
      if (f.algorithm == a && f.topology == t && f.kind == kind && (kind == "nT" || f.fixed == fixed)) return &f;
    return nullptr;
  }
};

/// The fitted line exp(intercept) x^slope at the ends of pts, with its slope and CI in the legend.
Series fit_line(const std::string& algorithm, const RateFitRecord& f, const Series& pts, int colour) {
  Series line;
  line.name = algorithm + " fit: slope " + fmt(f.slope, 3) + " [" + fmt(f.ci_low, 3) + ", " + fmt(f.ci_high, 3) + "]";
  line.style = SeriesStyle::Lines;
  line.color = colour;
  for (double x : {pts.x.front(), pts.x.back()}) {
    line.x.push_back(x);
    line.y.push_back(std::exp(f.intercept) * std::pow(x, f.slope));
  }
  return line;
}

/// The dashed reference y0 (x / x0)^claimed from x0 to x1.
Series reference_line(const std::string& name, double x0, double y0, double x1, double claimed) {
  Series ref;
  ref.name = name;
  ref.style = SeriesStyle::Lines;
  ref.dashed = true;
  ref.color = 8;  // black-ish, apart from the algorithms' colours
  ref.x = {x0, x1};
  ref.y = {y0, y0 * std::pow(x1 / x0, claimed)};
  return ref;
}

/// Points with error bars of one algorithm: x_of(n, T) -> geometric mean and 95% CI over seeds,
/// in increasing x, for the groups select(n, T) keeps.
template <class Select, class XOf>
Series seed_points(const RateData& d, const std::string& a, const std::string& t, int colour, Select select, XOf x_of) {
  Series pts;
  pts.name = a;
  pts.color = colour;
  pts.style = SeriesStyle::ErrorBars;
  std::vector<std::pair<double, std::array<double, 3>>> rows;
  for (const auto& [key, ys] : d.groups(a, t)) {
    if (!select(key.first, key.second)) continue;
    double m, lo, hi;
    log_mean_ci(ys, &m, &lo, &hi);
    rows.push_back({x_of(key.first, key.second), {m, lo, hi}});
  }
  std::sort(rows.begin(), rows.end());  // equal x (equal nT, other n): by the mean, then the CI
  for (const auto& [x, v] : rows) {
    pts.x.push_back(x);
    pts.y.push_back(v[0]);
    pts.lo.push_back(v[1]);
    pts.hi.push_back(v[2]);
  }
  return pts;
}

/// The rate plot of topology t: the measured quantity against nT with the fits in nT and the
/// claimed (nT)^claimed anchored at the first fitted line's left end. Empty without points.
Figure rate_figure(const RateData& d, const RateSection& section, const std::string& t) {
  Figure fig;
  fig.name = file_stem(section.prefix + "rate_" + t);
  fig.title = "E||grad V(theta_out)||^2 vs nT (" + t + ")";
  fig.x_label = "nT";
  fig.y_label = "E||grad V(theta_out)||^2";
  fig.log_x = fig.log_y = true;
  double x0 = 0, y0 = 0, xmax = 0;
  int colour = 0;
  for (const auto& a : d.algorithms) {
    ++colour;
    const Series pts = seed_points(
        d, a, t, colour, [](int, int) { return true; }, [](int n, int T) { return static_cast<double>(n) * T; });
    if (pts.x.empty()) continue;
    fig.series.push_back(pts);
    if (const auto* f = d.find_fit(a, t, "nT", 0); f && std::isfinite(f->slope)) {
      const Series line = fit_line(a, *f, pts, colour);
      if (x0 == 0) {
        x0 = line.x.front();
        y0 = line.y.front();
      }
      fig.series.push_back(line);
    }
    xmax = std::max(xmax, pts.x.back());
    if (x0 == 0) {
      x0 = pts.x.front();
      y0 = pts.y.front();
    }
  }
  if (!fig.series.empty())
    fig.series.push_back(reference_line("claimed (nT)^(" + d.claimed + ")", x0, y0, xmax, d.doc.claimed_exponent));
  return fig;
}

/// The speedup plot of topology t: the measured quantity against n at the largest T, with the
/// fits in n at that T and the dashed n^claimed. Empty when fewer than two n have points.
Figure speedup_figure(const RateData& d, const RateSection& section, const std::string& t) {
  Figure sp;
  sp.name = file_stem(section.prefix + "speedup_" + t);
  sp.title = "E||grad V(theta_out)||^2 vs n at T = " + std::to_string(d.max_T) + " (" + t + ")";
  sp.x_label = "n (agents)";
  sp.y_label = "E||grad V(theta_out)||^2";
  sp.log_x = sp.log_y = true;
  double sx0 = 0, sy0 = 0, sxmax = 0;
  int colour = 0;
  for (const auto& a : d.algorithms) {
    ++colour;
    const int max_T = d.max_T;
    const Series pts = seed_points(
        d, a, t, colour, [max_T](int, int T) { return T == max_T; }, [](int n, int) { return static_cast<double>(n); });
    if (pts.x.empty()) continue;
    sp.series.push_back(pts);
    if (sx0 == 0) {
      sx0 = pts.x.front();
      sy0 = pts.y.front();
    }
    sxmax = std::max(sxmax, pts.x.back());
    if (const auto* f = d.find_fit(a, t, "n", d.max_T); f && std::isfinite(f->slope))
      sp.series.push_back(fit_line(a, *f, pts, colour));
  }
  if (!(sxmax > sx0)) return {};
  sp.series.push_back(reference_line("linear speedup n^(" + d.claimed + ")", sx0, sy0, sxmax, d.doc.claimed_exponent));
  return sp;
}

Block figure_block(Figure f, std::string text) {
  Block b;
  b.kind = Block::Kind::Figure;
  b.figure = std::move(f);
  b.text = std::move(text);
  return b;
}

/// The Fisher heat map of one snapshot; the caption states the scale (from the matrix itself:
/// the file's max_abs is the same number, kept for readers).
Block fisher_block(const RateFisherRecord& f, const std::string& name, const std::string& where, bool final_iterate) {
  Block hb;
  hb.kind = Block::Kind::Heatmap;
  hb.heatmap.name = name;
  hb.heatmap.title = "F_0(" + where + ") of agent 0, cell " + f.cell;
  hb.heatmap.x_label = "parameter s*A + a";
  hb.heatmap.y_label = "parameter s*A + a";
  hb.heatmap.matrix = f.matrix;
  double max_abs = 0;
  for (const auto& row : f.matrix)
    for (double v : row)
      if (std::isfinite(v)) max_abs = std::max(max_abs, std::abs(v));
  // 1e-8: far below the O(1/A) entries of a policy with non-negligible randomness and far above
  // rounding (~1e-16), so "nearly deterministic" is not a rounding artefact either way.
  hb.text = "The exact horizon-averaged Fisher matrix (def fim) of agent 0's model at " + where +
            ": max |F_ij| = " + fmt(max_abs, 3);
  if (max_abs < 1e-8)
    hb.text +=
        ": the policy is nearly deterministic, F nearly singular (the damping eps of (F + eps I)^-1 is all "
        "that remains of the preconditioner, which is then ~(1/eps) I).";
  else
    hb.text +=
        "; block diagonal over states (tabular softmax): one A x A block c_s (diag pi_s - pi_s pi_s^T) per state s" +
        std::string(final_iterate ? "." : ", pi_s uniform.");
  return hb;
}

/// Every fit with its CI and verdict.
Block fits_table(const RateData& d, const RateSection& section) {
  const std::string& e = d.claimed;
  Block tb;
  tb.kind = Block::Kind::Table;
  tb.table.id = section.prefix + "rate_fits";
  tb.table.title = "Log-log slopes (95% Student-t CI over seeds) against the claimed " + e +
                   " (a bound). Verdicts: consistent (CI reaches " + e +
                   ", stays below 0), inconclusive (CI contains " + e + " and 0), slower than claimed (CI above " + e +
                   "), undetermined (fewer than 2 seeds)";
  tb.table.columns = {"algorithm", "topology", "slope in", "slope", "95% CI", "seeds", "verdict"};
  for (const auto& f : d.doc.fits)
    tb.table.rows.push_back({f.algorithm, f.topology,
                             f.kind == "nT"  ? "nT"
                             : f.kind == "T" ? "T at n = " + std::to_string(f.fixed)
                                             : "n at T = " + std::to_string(f.fixed),
                             fmt(f.slope), "[" + fmt(f.ci_low) + ", " + fmt(f.ci_high) + "]", std::to_string(f.seeds),
                             f.verdict});
  return tb;
}

/// The controls with known rates and the power analysis (verify/rate_controls.hpp).
void controls_blocks(const RateControlsRecord& c, const RateSection& section, std::vector<Block>& blocks) {
  blocks.push_back(paragraph(
      "Controls with known rates: noisy gradient ascent on the entropy-regularized objective J = V + " + fmt(c.lambda) +
      " G of the study's Garnet, exact gradient plus N(0, sigma_T^2 I) noise, eta = " + fmt(c.c_eta) +
      " T^(-1/3), from the maximizer of J (so the measured (1/(T+1)) sum_t ||grad J(theta^t)||^2 is the noise floor "
      "alone): sigma_T = " +
      fmt(c.sigma) + " gives the rate T^(-1/3), sigma_T = " + fmt(c.sigma) +
      " T^(-1/6) the rate T^(-2/3). On the study's T grid and seeds the fit must reject -2/3 for the first and not "
      "for the second. Result: " +
      c.summary + "."));
  Block tb;
  tb.kind = Block::Kind::Table;
  tb.table.id = section.prefix + "rate_controls";
  tb.table.title =
      "Controls with known rates: slope in T (95% Student-t CI over seeds) and the seeds their spread "
      "needs to separate -1/3 from -2/3";
  tb.table.columns = {"control", "known rate", "slope", "95% CI", "verdict", "seeds needed"};
  for (const auto& x : c.controls)
    tb.table.rows.push_back({x.name, fmt(x.expected_exponent), fmt(x.slope),
                             "[" + fmt(x.ci_low) + ", " + fmt(x.ci_high) + "]", x.verdict,
                             std::to_string(x.seeds_needed)});
  blocks.push_back(tb);
  Block pw;
  pw.kind = Block::Kind::Table;
  pw.table.id = section.prefix + "rate_power";
  pw.table.title =
      "Power analysis of the study's nT fits: the per-seed slope spread and the seeds it needs for a 95% "
      "CI of half-width < 1/6 (half the gap between -1/3 and -2/3)";
  pw.table.columns = {"fit", "per-seed sd", "seeds needed"};
  for (const auto& x : c.power) pw.table.rows.push_back({x.fit, fmt(x.per_seed_sd), std::to_string(x.seeds_needed)});
  blocks.push_back(pw);
}
/// The variance-dominated instance (verify/rate_controls.hpp): the measured quantity of each
/// algorithm against T (geometric mean over seeds), the references T^(-1/3) and T^(-2/3), a
/// table of the fits and the paired difference.
void variance_blocks(const RateVarianceRecord& v, const RateSection& section, std::vector<Block>& blocks) {
  blocks.push_back(paragraph(
      "Variance-dominated instance: " + std::to_string(v.agents) +
      " agents on a ring, all on the controls' Garnet, every estimator the REINFORCE estimator of the "
      "entropy-regularized objective J = V + " +
      fmt(v.lambda) +
      " G (its maximizer is a stochastic policy, so the estimator's variance persists there), started at that "
      "maximizer; one schedule for all: eta = " +
      fmt(v.c_eta) + " n^(2/3) T^(-1/3), beta = min(1, " + fmt(v.c_beta) +
      " n^(1/3) T^(-2/3)) for MDNPG and beta = 1 for MDNPG without variance reduction. Measured: the mean over t "
      "and agents of ||grad J(theta_i^t)||^2, the quantity the Theorem bounds for the objective ascended. Theory: "
      "T^(-2/3) with variance reduction, T^(-1/3) (the SGD floor eta sigma^2) without. Result: " +
      v.summary + "."));
  Figure fig;
  fig.name = file_stem(section.prefix + "rate_variance_dominated");
  fig.title = "Variance-dominated instance: mean ||grad J(theta_i^t)||^2 vs T";
  fig.x_label = "T";
  fig.y_label = "mean_t,i ||grad J(theta_i^t)||^2";
  fig.log_x = fig.log_y = true;
  int colour = 0;
  double y_first = 0;
  for (const auto& f : v.fits) {
    ++colour;
    Series pts;
    pts.name = f.name;
    pts.color = colour;
    for (std::size_t t = 0; t < v.iterations.size(); ++t) {
      double lg = 0;
      int cnt = 0;
      for (const auto& row : f.measured)
        if (t < row.size() && std::isfinite(row[t]) && row[t] > 0) {
          lg += std::log(row[t]);
          ++cnt;
        }
      if (cnt == 0) continue;
      pts.x.push_back(v.iterations[t]);
      pts.y.push_back(std::exp(lg / cnt));
    }
    if (pts.x.empty()) continue;
    if (y_first == 0) y_first = pts.y.front();
    fig.series.push_back(std::move(pts));
  }
  if (!fig.series.empty() && v.iterations.size() >= 2) {
    const double x0 = v.iterations.front(), x1 = v.iterations.back();
    fig.series.push_back(reference_line("T^(-1/3)", x0, y_first, x1, -1.0 / 3.0));
    Series r2 = reference_line("T^(-2/3)", x0, y_first, x1, -2.0 / 3.0);
    r2.color = 7;
    fig.series.push_back(std::move(r2));
    blocks.push_back(figure_block(std::move(fig),
                                  "Variance-dominated instance: the measured quantity against T "
                                  "(log-log), geometric mean over seeds; dashed: T^(-1/3) and "
                                  "T^(-2/3) from the first point."));
  }
  Block tb;
  tb.kind = Block::Kind::Table;
  tb.table.id = section.prefix + "rate_variance_dominated";
  tb.table.title =
      "Variance-dominated instance: slope in T over the grid and over its top decade (95% Student-t CIs over "
      "seeds), theory, and the seeds each spread needs to separate -1/3 from -2/3";
  tb.table.columns = {"algorithm",        "theory",     "slope",   "95% CI",
                      "top-decade slope", "its 95% CI", "verdict", "seeds needed"};
  for (const auto& f : v.fits)
    tb.table.rows.push_back({f.name, fmt(f.expected_exponent), fmt(f.slope),
                             "[" + fmt(f.ci_low) + ", " + fmt(f.ci_high) + "]", fmt(f.top_slope),
                             "[" + fmt(f.top_ci_low) + ", " + fmt(f.top_ci_high) + "]", f.verdict,
                             std::to_string(f.seeds_needed)});
  tb.table.rows.push_back({"difference (without VR) - (mdnpg), paired by seed", "1/3", fmt(v.difference),
                           "[" + fmt(v.difference_ci_low) + ", " + fmt(v.difference_ci_high) + "]", "", "",
                           v.separate ? "the slopes separate" : "the slopes do not separate", ""});
  blocks.push_back(tb);
}
}  // namespace

void rate_blocks(const RateDocument& doc, const RateSection& section, std::vector<Block>& blocks) {
  const RateData d(doc);
  const std::string& e = d.claimed;
  blocks.push_back(heading(section.heading));
  if (std::any_of(doc.cells.begin(), doc.cells.end(), [](const RateCellRecord& c) { return c.theorem.has_value(); }))
    blocks.push_back(paragraph(theorem_section_text(doc.cells)));
  std::string diverged;
  int count = 0;
  for (const auto& c : doc.cells)
    if (c.diverged) {
      if (count++ < 5)
        diverged += (count > 1 ? "; " : "") + c.algorithm + ", " + c.topology + ", n = " + std::to_string(c.agents) +
                    ", T = " + std::to_string(c.iterations) + ", seed " + std::to_string(c.seed_index) + ": " +
                    *c.diverged;
    }
  if (count > 0)
    blocks.push_back(paragraph("Runs that diverged (" + std::to_string(count) + " of " +
                               std::to_string(doc.cells.size()) +
                               " cells; no measured value, the fits using them "
                               "are undetermined): " +
                               diverged + (count > 5 ? "; ..." : "") + "."));
  blocks.push_back(
      paragraph("Measured quantity: " + doc.study.measured + ". Schedule: " + doc.study.schedule +
                ". Points: geometric mean over seeds with the 95% Student-t interval of the mean log; lines: the "
                "least-squares fits (mean over seeds of the per-seed log-log slopes); dashed: the claimed (nT)^(" +
                e + "). A heuristic scaling experiment, not a test of the Corollary (which needs T > 2e9 n^2)."));
  for (const auto& t : d.topologies) {
    Figure fig = rate_figure(d, section, t);
    if (fig.series.empty()) continue;
    blocks.push_back(figure_block(
        std::move(fig), "Rate plot, topology " + t +
                            ": the measured quantity against nT (log-log); a slope whose CI reaches " + e +
                            " and stays below 0 is consistent with the claim, one whose CI contains both " + e +
                            " and 0 is inconclusive (claimed decay and no decay both fit the data)."));
    Figure sp = speedup_figure(d, section, t);
    if (sp.series.empty()) continue;
    blocks.push_back(figure_block(
        std::move(sp), "Speedup plot, topology " + t +
                           ": the measured quantity against n at the largest T; the claim is a decay like n^(" + e +
                           ")."));
  }
  blocks.push_back(fisher_block(doc.fisher, section.prefix + "rate_fisher", "theta^0 (the uniform policy)", false));
  blocks.push_back(
      fisher_block(doc.fisher_final, section.prefix + "rate_fisher_final", "its final iterate theta^{T+1}", true));
  blocks.push_back(fits_table(d, section));
  if (doc.controls) controls_blocks(*doc.controls, section, blocks);
  if (doc.variance) variance_blocks(*doc.variance, section, blocks);
}

}  // namespace mdnpg::reports::detail

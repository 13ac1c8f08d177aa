// The rate study's files (rate_io.hpp): the study fingerprint and cell records of the cell files,
// rate.json as the reports' RateDocument (whose to_json is the one home of its keys), rate.csv.
#include <cmath>

#include "mdnpg/tabular/text.hpp"
#include "mdnpg/verify/rate_io.hpp"
#include "mdnpg/verify/version.hpp"

namespace mdnpg::verify {
using json = nlohmann::json;

reports::RateStudyParameters study_parameters(const RateStudyOptions& o) {
  reports::RateStudyParameters p;
  p.root_seed = o.root_seed;
  p.c_eta = o.constants.c_eta;
  p.c_beta = o.constants.c_beta;
  p.c_batch = o.constants.c_batch;
  p.weights = o.weights;
  p.num_states = o.num_states;
  p.num_actions = o.num_actions;
  p.branching = o.branching;
  p.horizon = o.horizon;
  p.gamma = o.gamma;
  p.damping = o.damping;
  p.entropy_weight = o.entropy_weight;
  p.schedule_kind = to_string(o.schedule);
  p.model = o.user         ? "user: " + o.user->description
            : o.same_model ? "garnet, every agent seed derive_seed(root_seed, 0)"
                           : "garnet, agent i seed derive_seed(root_seed, i)";
  p.same_model = o.same_model;
  return p;
}

json study_fingerprint(const RateStudyOptions& o) { return reports::to_json(study_parameters(o)); }

json cell_code_version() { return {{"cell_format", kCellFormatVersion}, {"mdnpg", version()}}; }

reports::RateCellRecord cell_record(const CellResult& r) {
  reports::RateCellRecord c;
  c.algorithm = to_string(r.cell.algorithm);
  c.topology = r.cell.topology;
  c.agents = r.cell.agents;
  c.iterations = r.cell.iterations;
  c.seed_index = r.cell.seed_index;
  c.run_seed = r.run_seed;
  c.step_size = r.schedule.step_size;
  c.momentum = r.schedule.momentum;
  c.batch_size = r.schedule.batch_size;
  c.rho = r.rho;
  c.measured = r.measured;
  c.final_grad_norm2 = r.final_grad_norm2;
  c.final_value = r.final_value;
  if (!r.diverged.empty()) c.diverged = r.diverged;
  if (r.theorem.computed) {
    const auto& t = r.theorem;
    c.theorem = reports::RateTheoremConditionsRecord{
        t.W_omega,       t.eta_max,         t.eta_below_max,  t.beta_min,       t.beta_max,
        t.beta_in_range, t.corollary_T_min, t.T_at_least_min, t.corollary_beta, t.holds()};
  }
  return c;
}

CellResult cell_result(const reports::RateCellRecord& c) {
  CellResult r;
  r.cell = {parse_rate_algorithm(c.algorithm, "cell"), c.topology, c.agents, c.iterations, c.seed_index};
  r.run_seed = c.run_seed;
  r.schedule = {c.step_size, c.momentum, c.batch_size};
  r.rho = c.rho;
  r.measured = c.measured;
  r.final_grad_norm2 = c.final_grad_norm2;
  r.final_value = c.final_value;
  if (c.diverged) r.diverged = *c.diverged;
  if (c.theorem) {
    const auto& t = *c.theorem;
    r.theorem.computed = true;
    r.theorem.W_omega = t.W_omega;
    r.theorem.eta_max = t.eta_max;
    r.theorem.eta_below_max = t.eta_below_max;
    r.theorem.beta_min = t.beta_min;
    r.theorem.beta_max = t.beta_max;
    r.theorem.beta_in_range = t.beta_in_range;
    r.theorem.corollary_T_min = t.corollary_T_min;
    r.theorem.T_at_least_min = t.T_at_least_min;
    r.theorem.corollary_beta = t.corollary_beta;
  }
  return r;
}

json to_json(const CellResult& r) { return reports::to_json(cell_record(r)); }

CellResult cell_from_json(const json& j) { return cell_result(reports::rate_cell_from_json(j, "cell")); }

namespace {
reports::RateStudyRecord study_record(const RateStudyOptions& o) {
  reports::RateStudyRecord s;
  s.parameters = study_parameters(o);
  for (auto a : o.algorithms) s.algorithms.push_back(to_string(a));
  s.agents = o.agents;
  s.iterations = o.iterations;
  s.topologies = o.topologies;
  s.seeds = o.seeds;
  s.schedule =
      o.schedule == RateScheduleKind::Theorem
          ? "the Corollary's eta = mu_F n^(2/3) / (kappa_F sqrt(L^2 + Phi^2) T^(1/3)), beta = min(1, n^(1/3) "
            "T^(-2/3)), "
            "B = max(1, ceil(T^(1/3) / n^(2/3))) with the Theorem's global constants of each cell's models and W "
            "(mu_F = damping, kappa_F = G/mu_F, nubar^2 <= C_g^2) and W_omega = 0 (its global value is +inf; 0 is the "
            "most favourable value, so this is an optimistic upper bound on the step the Theorem allows)"
          : "eta = c_eta n^(2/3) T^(-1/3), beta = min(1, c_beta n^(1/3) T^(-2/3)), B = max(1, ceil(c_batch T^(1/3) / "
            "n^(2/3)))";
  s.measured = "mean over t = 0..T of (1/n) sum_i ||grad V(theta_i^t)||^2 (exact)";
  return s;
}

reports::RateFitRecord fit_record(const RateFit& f) {
  reports::RateFitRecord j;
  j.algorithm = to_string(f.algorithm);
  j.topology = f.topology;
  j.kind = f.kind;
  j.fixed = f.fixed;
  j.points = f.points;
  j.seeds = f.estimate.seeds;
  j.slope = f.estimate.slope;
  j.intercept = f.estimate.intercept;
  j.ci_low = f.estimate.ci_low;
  j.ci_high = f.estimate.ci_high;
  j.per_seed_slopes = f.estimate.per_seed_slopes;
  j.verdict = f.verdict;
  j.ci_entirely_below_claimed = std::isfinite(f.estimate.ci_high) && f.estimate.ci_high < kClaimedExponent;
  return j;
}

reports::RateTheoremSummaryRecord theorem_record(const std::vector<CellResult>& cells) {
  reports::RateTheoremSummaryRecord t;
  t.W_omega = kTheoremWOmega;
  t.cells = static_cast<int>(cells.size());
  for (const auto& c : cells) {
    t.conditions_hold += c.theorem.holds() ? 1 : 0;
    t.T_at_least_corollary_T_min += c.theorem.T_at_least_min ? 1 : 0;
  }
  t.summary = theorem_summary(cells);
  return t;
}
}  // namespace

reports::RateDocument rate_document(const RateStudyOptions& o, const RateStudyResult& r) {
  reports::RateDocument d;
  d.claimed_exponent = kClaimedExponent;
  d.study = study_record(o);
  for (const auto& c : r.cells) d.cells.push_back(cell_record(c));
  for (const auto& f : r.fits) d.fits.push_back(fit_record(f));
  d.fisher = {r.fisher.cell.id(), "theta^0 = 0 of agent 0 (uniform policy)", r.fisher.matrix, r.fisher.max_abs};
  d.fisher_final = {r.fisher.cell.id(), "theta_0^{T+1}, agent 0's final iterate", r.fisher.matrix_final,
                    r.fisher.max_abs_final};
  if (o.schedule == RateScheduleKind::Theorem) d.theorem = theorem_record(r.cells);
  if (!r.controls.empty()) {
    reports::RateControlsRecord c;
    const RateControlOptions co;
    c.lambda = co.lambda;
    c.c_eta = co.c_eta;
    c.sigma = co.sigma;
    c.summary = power_summary(r.controls);
    for (const auto& x : r.controls)
      c.controls.push_back({x.kind.name, x.kind.expected_exponent, x.estimate.slope, x.estimate.ci_low,
                            x.estimate.ci_high, x.estimate.per_seed_slopes, x.verdict, x.passed, x.seeds_needed});
    // The power analysis of the study's own nT fits: the seeds their measured spread needs.
    for (const auto& f : r.fits) {
      if (f.kind != "nT") continue;
      const double sd = f.estimate.per_seed_sd;
      c.power.push_back({to_string(f.algorithm) + " " + f.topology, sd, std::isfinite(sd) ? seeds_to_separate(sd) : 0});
    }
    d.controls = std::move(c);
  }
  if (!r.variance.fits.empty()) {
    const auto& v = r.variance;
    reports::RateVarianceRecord x;
    x.lambda = v.options.lambda;
    x.c_eta = v.options.constants.c_eta;
    x.c_beta = v.options.constants.c_beta;
    x.agents = v.options.agents;
    x.iterations = o.iterations;
    for (const auto& f : v.fits)
      x.fits.push_back({f.name, f.expected_exponent, f.estimate.slope, f.estimate.ci_low, f.estimate.ci_high,
                        f.estimate.per_seed_slopes, f.top_decade.slope, f.top_decade.ci_low, f.top_decade.ci_high,
                        f.verdict, f.seeds_needed, f.measured});
    x.difference = v.difference.slope;
    x.difference_ci_low = v.difference.ci_low;
    x.difference_ci_high = v.difference.ci_high;
    x.difference_per_seed = v.difference.per_seed_slopes;
    x.separate = v.separate;
    x.summary = v.summary;
    d.variance = std::move(x);
  }
  return d;
}

json to_json(const RateStudyOptions& o, const RateStudyResult& r) { return reports::to_json(rate_document(o, r)); }

std::string to_csv(const RateStudyResult& r) {
  const auto g = [](double x) { return format_general(x, 17); };
  const auto flag = [](bool b) { return b ? "1" : "0"; };
  std::string s =
      "algorithm,topology,agents,iterations,seed_index,run_seed,step_size,momentum,batch_size,rho,measured,final_grad_"
      "norm2,"
      "final_value,eta_max,eta_below_max,beta_min,beta_max,beta_in_range,corollary_T_min,T_at_least_min\n";
  for (const auto& c : r.cells) {
    s += to_string(c.cell.algorithm) + ',' + c.cell.topology + ',' + std::to_string(c.cell.agents) + ',' +
         std::to_string(c.cell.iterations) + ',' + std::to_string(c.cell.seed_index) + ',' +
         std::to_string(c.run_seed) + ',' + g(c.schedule.step_size) + ',' + g(c.schedule.momentum) + ',' +
         std::to_string(c.schedule.batch_size) + ',' + g(c.rho) + ',' + g(c.measured) + ',' + g(c.final_grad_norm2) +
         ',' + g(c.final_value);
    if (c.theorem.computed)
      s += std::string(",") + g(c.theorem.eta_max) + ',' + flag(c.theorem.eta_below_max) + ',' + g(c.theorem.beta_min) +
           ',' + g(c.theorem.beta_max) + ',' + flag(c.theorem.beta_in_range) + ',' + g(c.theorem.corollary_T_min) +
           ',' + flag(c.theorem.T_at_least_min);
    else
      s += ",,,,,,,";
    s += "\n";
  }
  return s;
}

}  // namespace mdnpg::verify

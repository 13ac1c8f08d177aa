// rate.json (rate_document.hpp): the one place of its keys, for the writer (`mdnpg rate`) and
// the reader (the report).
#include "mdnpg/reports/rate_document.hpp"

#include <cmath>

#include "json_reader.hpp"

namespace mdnpg::reports {
using detail::json;
using detail::Reader;

namespace {
/// Non-finite numbers are null (JSON has no NaN or inf).
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json numbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}

json to_json(const RateStudyRecord& s) {
  json j = to_json(s.parameters);
  j["algorithms"] = s.algorithms;
  j["agents"] = s.agents;
  j["iterations"] = s.iterations;
  j["topologies"] = s.topologies;
  j["seeds"] = s.seeds;
  j["schedule"] = s.schedule;
  j["measured"] = s.measured;
  return j;
}

json to_json(const RateTheoremConditionsRecord& t) {
  return {{"W_omega", number(t.W_omega)},
          {"eta_max", number(t.eta_max)},
          {"eta_below_max", t.eta_below_max},
          {"beta_min", number(t.beta_min)},
          {"beta_max", number(t.beta_max)},
          {"beta_in_range", t.beta_in_range},
          {"corollary_T_min", number(t.corollary_T_min)},
          {"T_at_least_min", t.T_at_least_min},
          {"corollary_beta", number(t.corollary_beta)},
          {"conditions_hold", t.conditions_hold}};
}

json to_json(const RateFitRecord& f) {
  return {{"algorithm", f.algorithm},
          {"topology", f.topology},
          {"kind", f.kind},
          {"fixed", f.fixed},
          {"points", f.points},
          {"seeds", f.seeds},
          {"slope", number(f.slope)},
          {"intercept", number(f.intercept)},
          {"ci_low", number(f.ci_low)},
          {"ci_high", number(f.ci_high)},
          {"per_seed_slopes", numbers(f.per_seed_slopes)},
          {"verdict", f.verdict},
          {"ci_entirely_below_claimed", f.ci_entirely_below_claimed}};
}

json to_json(const RateFisherRecord& f) {
  json m = json::array();
  for (const auto& row : f.matrix) m.push_back(numbers(row));
  return {{"cell", f.cell}, {"at", f.at}, {"matrix", m}, {"max_abs", number(f.max_abs)}};
}

json to_json(const RateTheoremSummaryRecord& t) {
  return {{"W_omega", number(t.W_omega)},
          {"cells", t.cells},
          {"conditions_hold", t.conditions_hold},
          {"T_at_least_corollary_T_min", t.T_at_least_corollary_T_min},
          {"summary", t.summary}};
}

// --- reading ----------------------------------------------------------------------------------

RateStudyRecord study_from_json(const Reader& r, const json& j, const std::string& p) {
  RateStudyRecord s;
  RateStudyParameters& q = s.parameters;
  q.root_seed = r.uint64(j, p, "root_seed");
  q.c_eta = r.number_at(j, p, "c_eta");
  q.c_beta = r.number_at(j, p, "c_beta");
  q.c_batch = r.number_at(j, p, "c_batch");
  q.weights = r.str(j, p, "weights");
  q.num_states = r.integer(j, p, "num_states");
  q.num_actions = r.integer(j, p, "num_actions");
  q.branching = r.integer(j, p, "branching");
  q.horizon = r.integer(j, p, "horizon");
  q.gamma = r.number_at(j, p, "gamma");
  q.damping = r.number_at(j, p, "damping");
  q.entropy_weight = r.number_at(j, p, "entropy_weight");
  q.schedule_kind = r.str(j, p, "schedule_kind");
  if (q.schedule_kind != "practical" && q.schedule_kind != "theorem")
    r.fail(p + "/schedule_kind", j.at("schedule_kind"), "\"practical\" or \"theorem\"");
  q.model = r.str(j, p, "model");
  q.same_model = r.flag(j, p, "same_model");
  s.algorithms = r.strings(j, p, "algorithms");
  s.agents = r.integers(j, p, "agents");
  s.iterations = r.integers(j, p, "iterations");
  s.topologies = r.strings(j, p, "topologies");
  s.seeds = r.integer(j, p, "seeds");
  s.schedule = r.str(j, p, "schedule");
  s.measured = r.str(j, p, "measured");
  return s;
}

RateTheoremConditionsRecord conditions_from_json(const Reader& r, const json& j, const std::string& p) {
  if (!j.is_object()) r.fail(p, j, "an object");
  RateTheoremConditionsRecord t;
  t.W_omega = r.number_at(j, p, "W_omega");
  t.eta_max = r.number_at(j, p, "eta_max");
  t.eta_below_max = r.flag(j, p, "eta_below_max");
  t.beta_min = r.number_at(j, p, "beta_min");
  t.beta_max = r.number_at(j, p, "beta_max");
  t.beta_in_range = r.flag(j, p, "beta_in_range");
  t.corollary_T_min = r.number_at(j, p, "corollary_T_min");
  t.T_at_least_min = r.flag(j, p, "T_at_least_min");
  t.corollary_beta = r.number_at(j, p, "corollary_beta");
  t.conditions_hold = r.flag(j, p, "conditions_hold");
  return t;
}

RateCellRecord cell_from_json(const Reader& r, const json& j, const std::string& p) {
  if (!j.is_object()) r.fail(p, j, "an object");
  RateCellRecord c;
  c.algorithm = r.str(j, p, "algorithm");
  c.topology = r.str(j, p, "topology");
  c.agents = r.integer(j, p, "agents");
  c.iterations = r.integer(j, p, "iterations");
  c.seed_index = r.integer(j, p, "seed_index");
  if (!(c.agents >= 1 && c.iterations >= 1)) r.fail(p, j, "agents >= 1 and iterations >= 1");
  c.run_seed = r.uint64(j, p, "run_seed");
  c.step_size = r.number_at(j, p, "step_size");
  c.momentum = r.number_at(j, p, "momentum");
  c.batch_size = r.integer(j, p, "batch_size");
  c.rho = r.number_at(j, p, "rho");
  c.measured = r.number_at(j, p, "measured");
  c.final_grad_norm2 = r.number_at(j, p, "final_grad_norm2");
  c.final_value = r.number_at(j, p, "final_value");
  if (j.contains("theorem")) c.theorem = conditions_from_json(r, j.at("theorem"), p + "/theorem");
  if (j.contains("diverged")) c.diverged = r.str(j, p, "diverged");
  return c;
}

RateFitRecord fit_from_json(const Reader& r, const json& j, const std::string& p) {
  if (!j.is_object()) r.fail(p, j, "an object");
  RateFitRecord f;
  f.algorithm = r.str(j, p, "algorithm");
  f.topology = r.str(j, p, "topology");
  f.kind = r.str(j, p, "kind");
  if (f.kind != "nT" && f.kind != "T" && f.kind != "n") r.fail(p + "/kind", j.at("kind"), "\"nT\", \"T\" or \"n\"");
  f.fixed = r.integer(j, p, "fixed");
  f.points = r.integer(j, p, "points");
  f.seeds = r.integer(j, p, "seeds");
  f.slope = r.number_at(j, p, "slope");
  f.intercept = r.number_at(j, p, "intercept");
  f.ci_low = r.number_at(j, p, "ci_low");
  f.ci_high = r.number_at(j, p, "ci_high");
  f.per_seed_slopes = r.numbers(j, p, "per_seed_slopes");
  f.verdict = r.str(j, p, "verdict");
  f.ci_entirely_below_claimed = r.flag(j, p, "ci_entirely_below_claimed");
  return f;
}

RateFisherRecord fisher_from_json(const Reader& r, const json& j, const std::string& p) {
  if (!j.is_object()) r.fail(p, j, "an object");
  RateFisherRecord f;
  f.cell = r.str(j, p, "cell");
  f.at = r.str(j, p, "at");
  f.matrix = detail::read_matrix(r, r.at(j, p, "matrix"), p + "/matrix", true);
  f.max_abs = r.number_at(j, p, "max_abs");
  return f;
}

RateVarianceRecord variance_from_json(const Reader& r, const json& j, const std::string& p) {
  if (!j.is_object()) r.fail(p, j, "an object");
  RateVarianceRecord v;
  v.lambda = r.number_at(j, p, "lambda");
  v.c_eta = r.number_at(j, p, "c_eta");
  v.c_beta = r.number_at(j, p, "c_beta");
  v.agents = r.integer(j, p, "agents");
  v.iterations = r.integers(j, p, "iterations");
  v.summary = r.str(j, p, "summary");
  v.separate = r.flag(j, p, "separate");
  const auto& d = r.object(j, p, "difference");
  v.difference = r.number_at(d, p + "/difference", "slope");
  v.difference_ci_low = r.number_at(d, p + "/difference", "ci_low");
  v.difference_ci_high = r.number_at(d, p + "/difference", "ci_high");
  v.difference_per_seed = r.numbers(d, p + "/difference", "per_seed_slopes");
  const auto& fs = r.array(j, p, "fits");
  for (std::size_t k = 0; k < fs.size(); ++k) {
    const std::string q = p + "/fits/" + std::to_string(k);
    if (!fs[k].is_object()) r.fail(q, fs[k], "an object");
    RateVarianceFitRecord x;
    x.name = r.str(fs[k], q, "name");
    x.expected_exponent = r.number_at(fs[k], q, "expected_exponent");
    x.slope = r.number_at(fs[k], q, "slope");
    x.ci_low = r.number_at(fs[k], q, "ci_low");
    x.ci_high = r.number_at(fs[k], q, "ci_high");
    x.per_seed_slopes = r.numbers(fs[k], q, "per_seed_slopes");
    x.top_slope = r.number_at(fs[k], q, "top_decade_slope");
    x.top_ci_low = r.number_at(fs[k], q, "top_decade_ci_low");
    x.top_ci_high = r.number_at(fs[k], q, "top_decade_ci_high");
    x.verdict = r.str(fs[k], q, "verdict");
    x.seeds_needed = r.integer(fs[k], q, "seeds_needed");
    x.measured = detail::read_matrix(r, r.at(fs[k], q, "measured"), q + "/measured", false);
    for (std::size_t s = 0; s < x.measured.size(); ++s)
      if (x.measured[s].size() != v.iterations.size())
        r.fail(q + "/measured/" + std::to_string(s), fs[k].at("measured")[s],
               "one value per T of /iterations (" + std::to_string(v.iterations.size()) + ")");
    v.fits.push_back(std::move(x));
  }
  return v;
}

RateControlsRecord controls_from_json(const Reader& r, const json& j, const std::string& p) {
  if (!j.is_object()) r.fail(p, j, "an object");
  RateControlsRecord c;
  c.lambda = r.number_at(j, p, "lambda");
  c.c_eta = r.number_at(j, p, "c_eta");
  c.sigma = r.number_at(j, p, "sigma");
  c.summary = r.str(j, p, "summary");
  const auto& cs = r.array(j, p, "controls");
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const std::string q = p + "/controls/" + std::to_string(k);
    if (!cs[k].is_object()) r.fail(q, cs[k], "an object");
    RateControlRecord x;
    x.name = r.str(cs[k], q, "name");
    x.expected_exponent = r.number_at(cs[k], q, "expected_exponent");
    x.slope = r.number_at(cs[k], q, "slope");
    x.ci_low = r.number_at(cs[k], q, "ci_low");
    x.ci_high = r.number_at(cs[k], q, "ci_high");
    x.per_seed_slopes = r.numbers(cs[k], q, "per_seed_slopes");
    x.verdict = r.str(cs[k], q, "verdict");
    x.passed = r.flag(cs[k], q, "passed");
    x.seeds_needed = r.integer(cs[k], q, "seeds_needed");
    c.controls.push_back(std::move(x));
  }
  const auto& ps = r.array(j, p, "power");
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const std::string q = p + "/power/" + std::to_string(k);
    if (!ps[k].is_object()) r.fail(q, ps[k], "an object");
    c.power.push_back(
        {r.str(ps[k], q, "fit"), r.number_at(ps[k], q, "per_seed_sd"), r.integer(ps[k], q, "seeds_needed")});
  }
  return c;
}

RateTheoremSummaryRecord theorem_summary_from_json(const Reader& r, const json& j, const std::string& p) {
  if (!j.is_object()) r.fail(p, j, "an object");
  RateTheoremSummaryRecord t;
  t.W_omega = r.number_at(j, p, "W_omega");
  t.cells = r.integer(j, p, "cells");
  t.conditions_hold = r.integer(j, p, "conditions_hold");
  t.T_at_least_corollary_T_min = r.integer(j, p, "T_at_least_corollary_T_min");
  t.summary = r.str(j, p, "summary");
  return t;
}
}  // namespace

json to_json(const RateStudyParameters& p) {
  return {{"root_seed", p.root_seed},
          {"c_eta", p.c_eta},
          {"c_beta", p.c_beta},
          {"c_batch", p.c_batch},
          {"weights", p.weights},
          {"num_states", p.num_states},
          {"num_actions", p.num_actions},
          {"branching", p.branching},
          {"horizon", p.horizon},
          {"gamma", p.gamma},
          {"damping", p.damping},
          {"entropy_weight", p.entropy_weight},
          {"schedule_kind", p.schedule_kind},
          {"model", p.model},
          {"same_model", p.same_model}};
}

json to_json(const RateCellRecord& c) {
  json j = {{"algorithm", c.algorithm},
            {"topology", c.topology},
            {"agents", c.agents},
            {"iterations", c.iterations},
            {"seed_index", c.seed_index},
            {"run_seed", c.run_seed},
            {"step_size", number(c.step_size)},
            {"momentum", number(c.momentum)},
            {"batch_size", c.batch_size},
            {"rho", number(c.rho)},
            {"measured", number(c.measured)},
            {"final_grad_norm2", number(c.final_grad_norm2)},
            {"final_value", number(c.final_value)}};
  if (c.theorem) j["theorem"] = to_json(*c.theorem);
  if (c.diverged) j["diverged"] = *c.diverged;
  return j;
}

json to_json(const RateDocument& d) {
  json j = {{"kind", kRateDocumentKind},
            {"claimed_exponent", number(d.claimed_exponent)},
            {"study", to_json(d.study)},
            {"cells", json::array()},
            {"fits", json::array()}};
  for (const auto& c : d.cells) j["cells"].push_back(to_json(c));
  for (const auto& f : d.fits) j["fits"].push_back(to_json(f));
  j["fisher"] = to_json(d.fisher);
  j["fisher_final"] = to_json(d.fisher_final);
  if (d.theorem) j["theorem"] = to_json(*d.theorem);
  if (d.controls) {
    json c = {{"lambda", number(d.controls->lambda)},
              {"c_eta", number(d.controls->c_eta)},
              {"sigma", number(d.controls->sigma)},
              {"summary", d.controls->summary},
              {"controls", json::array()},
              {"power", json::array()}};
    for (const auto& x : d.controls->controls)
      c["controls"].push_back({{"name", x.name},
                               {"expected_exponent", number(x.expected_exponent)},
                               {"slope", number(x.slope)},
                               {"ci_low", number(x.ci_low)},
                               {"ci_high", number(x.ci_high)},
                               {"per_seed_slopes", numbers(x.per_seed_slopes)},
                               {"verdict", x.verdict},
                               {"passed", x.passed},
                               {"seeds_needed", x.seeds_needed}});
    for (const auto& x : d.controls->power)
      c["power"].push_back({{"fit", x.fit}, {"per_seed_sd", number(x.per_seed_sd)}, {"seeds_needed", x.seeds_needed}});
    j["controls"] = std::move(c);
  }
  if (d.variance) {
    const auto& v = *d.variance;
    json x = {{"lambda", number(v.lambda)},
              {"c_eta", number(v.c_eta)},
              {"c_beta", number(v.c_beta)},
              {"agents", v.agents},
              {"iterations", v.iterations},
              {"summary", v.summary},
              {"separate", v.separate},
              {"difference",
               {{"slope", number(v.difference)},
                {"ci_low", number(v.difference_ci_low)},
                {"ci_high", number(v.difference_ci_high)},
                {"per_seed_slopes", numbers(v.difference_per_seed)}}},
              {"fits", json::array()}};
    for (const auto& f : v.fits) {
      json m = json::array();
      for (const auto& row : f.measured) m.push_back(numbers(row));
      x["fits"].push_back({{"name", f.name},
                           {"expected_exponent", number(f.expected_exponent)},
                           {"slope", number(f.slope)},
                           {"ci_low", number(f.ci_low)},
                           {"ci_high", number(f.ci_high)},
                           {"per_seed_slopes", numbers(f.per_seed_slopes)},
                           {"top_decade_slope", number(f.top_slope)},
                           {"top_decade_ci_low", number(f.top_ci_low)},
                           {"top_decade_ci_high", number(f.top_ci_high)},
                           {"verdict", f.verdict},
                           {"seeds_needed", f.seeds_needed},
                           {"measured", std::move(m)}});
    }
    j["variance_dominated"] = std::move(x);
  }
  return j;
}

RateCellRecord rate_cell_from_json(const json& j, const std::string& file, const std::string& path) {
  return cell_from_json(Reader{file}, j, path);
}

RateDocument rate_document_from_json(const json& j, const std::string& file) {
  const Reader r{file};
  if (r.str(j, "", "kind") != kRateDocumentKind) r.fail("/kind", j.at("kind"), "\"rate-study\"");
  RateDocument d;
  d.claimed_exponent = r.number_at(j, "", "claimed_exponent");
  if (!std::isfinite(d.claimed_exponent)) r.fail("/claimed_exponent", j.at("claimed_exponent"), "a finite number");
  d.study = study_from_json(r, r.object(j, "", "study"), "/study");
  const auto& cells = r.array(j, "", "cells");
  for (std::size_t k = 0; k < cells.size(); ++k)
    d.cells.push_back(cell_from_json(r, cells[k], "/cells/" + std::to_string(k)));
  const auto& fits = r.array(j, "", "fits");
  for (std::size_t k = 0; k < fits.size(); ++k)
    d.fits.push_back(fit_from_json(r, fits[k], "/fits/" + std::to_string(k)));
  d.fisher = fisher_from_json(r, r.at(j, "", "fisher"), "/fisher");
  d.fisher_final = fisher_from_json(r, r.at(j, "", "fisher_final"), "/fisher_final");
  if (j.contains("theorem")) d.theorem = theorem_summary_from_json(r, j.at("theorem"), "/theorem");
  if (j.contains("controls")) d.controls = controls_from_json(r, j.at("controls"), "/controls");
  if (j.contains("variance_dominated"))
    d.variance = variance_from_json(r, j.at("variance_dominated"), "/variance_dominated");
  return d;
}

}  // namespace mdnpg::reports

// mdnpg::verify experiments (verify/include/mdnpg/verify/experiments.hpp) at a tiny size: the
// documents follow the pinned figure / table format, the curves start at the exact value of the
// initial policy (computed here independently with tabular::value), table entries are
// tabular::value of the recorded policies, and results do not depend on the thread count, on
// reruns, or on which experiments ran before; invalid options throw InvalidInput.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/tolerance.hpp"
#include "mdnpg/verify/experiments.hpp"

namespace mdnpg::verify {
namespace {
using json = nlohmann::json;

ExperimentOptions tiny(int threads) {
  ExperimentOptions o;
  o.seeds = 2;
  o.iterations = 3;
  o.threads = threads;
  o.root_seed = 11;
  return o;
}

/// All experiments of one runner, by name (computed once per test binary for 2 threads).
const std::map<std::string, ExperimentResult>& all_results() {
  static const auto results = [] {
    std::map<std::string, ExperimentResult> m;
    ExperimentRunner runner(tiny(2));
    for (const auto& n : experiment_names()) m.emplace(n, runner.run(n));
    return m;
  }();
  return results;
}

/// Bound on the rounding of an exact value: a DP over H steps of sums over <= m terms, each
/// entry of size <= H max|r| in total: tol::sum_bound(m H, H max|r|), doubled for the average
/// over agents computed in another order.
double value_tolerance(int H, std::size_t m, double max_abs_reward) {
  return 2.0 * tol::sum_bound(m * static_cast<std::size_t>(H), H * max_abs_reward);
}

double mean_value_at_zero(const std::vector<tabular::TabularMdp>& mdps,
                          const std::shared_ptr<const tabular::SoftmaxParametrization>& param) {
  const tabular::SoftmaxPolicy<double> pi(param,
                                          std::vector<double>(static_cast<std::size_t>(param->num_params()), 0.0));
  double v = 0;
  for (const auto& m : mdps) v += tabular::value(m, pi) / static_cast<double>(mdps.size());
  return v;
}

/// The objects of an experiment's document (one object, or an array of them).
std::vector<json> objects_of(const json& d) {
  if (d.is_array()) return {d.begin(), d.end()};
  return {d};
}

TEST(Experiments, EveryDocumentFollowsThePinnedFormat) {
  for (const auto& [name, r] : all_results()) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(r.summary.empty());
    // Round trip through text: the file's contents parse back to the same document.
    EXPECT_EQ(json::parse(r.document.dump(1)), r.document);
    const auto objs = objects_of(r.document);
    ASSERT_FALSE(objs.empty());
    if (!r.document.is_array()) {
      EXPECT_EQ(r.document.at("id"), name);
    }
    for (const json& d : objs) {
      SCOPED_TRACE(d.at("id").get<std::string>());
      EXPECT_TRUE(d.at("notes").is_string());
      EXPECT_TRUE(d.at("title").is_string());
      if (d.at("kind") == "table") {
        const auto& cols = d.at("columns");
        ASSERT_GE(cols.size(), 2u);
        ASSERT_FALSE(d.at("rows").empty());
        for (const auto& row : d.at("rows")) {
          ASSERT_EQ(row.size(), cols.size());
          EXPECT_TRUE(row[0].is_string());
          for (std::size_t j = 1; j < row.size(); ++j)  // reports/FORMAT.md: string, number, boolean or null
            EXPECT_TRUE(row[j].is_number() || row[j].is_string() || row[j].is_boolean() || row[j].is_null()) << row[j];
        }
        continue;
      }
      if (d.at("kind") == "heatmap") {
        const auto& m = d.at("matrix");
        ASSERT_FALSE(m.empty());
        for (const auto& row : m) EXPECT_EQ(row.size(), m[0].size());
        continue;
      }
      ASSERT_EQ(d.at("kind"), "figure");
      for (const char* k : {"x_label", "y_label"}) EXPECT_TRUE(d.at(k).is_string());
      const bool log_y = d.at("log_y").get<bool>();
      ASSERT_GE(d.at("series").size(), 3u);
      if (!d.at("series")[0].contains("lo")) continue;  // not over seeds (topologies: exact rho per n)
      EXPECT_EQ(d.at("log_x"), false);
      for (const auto& s : d.at("series")) {
        const auto n = s.at("x").size();
        ASSERT_EQ(n, 4u);  // t = 0..T with T = 3
        ASSERT_EQ(s.at("mean").size(), n);
        ASSERT_EQ(s.at("lo").size(), n);
        ASSERT_EQ(s.at("hi").size(), n);
        for (std::size_t t = 0; t < n; ++t) {
          EXPECT_EQ(s["x"][t].get<int>(), static_cast<int>(t));
          if (s["mean"][t].is_null()) continue;  // a log axis: 0 is not drawn
          if (log_y) {
            EXPECT_GT(s["mean"][t].get<double>(), 0.0);
          }
          EXPECT_LE(s["lo"][t].get<double>(), s["mean"][t].get<double>());
          EXPECT_LE(s["mean"][t].get<double>(), s["hi"][t].get<double>());
        }
        // Two seeds and stochastic estimators: the band is not degenerate after the first step.
        EXPECT_LT(s["lo"][n - 1].get<double>(), s["hi"][n - 1].get<double>()) << s.at("name");
      }
    }
  }
}

/// The object with `id` in an experiment's document.
const json& object_with_id(const std::string& experiment, const std::string& id) {
  for (const auto& d : all_results().at(experiment).document)
    if (d.at("id") == id) return d;
  throw std::out_of_range("no object " + id + " in " + experiment);
}

TEST(Experiments, TopologiesGiveTheClosedFormRhoOfEachFamily) {
  // Max-degree weights W = I - L/(d_max + 1). Closed forms (Laplacian spectra):
  //   ring (n >= 3): W = (I + A)/3, rho = 1/3 + (2/3) cos(2 pi / n) (n odd: also the negative end is smaller);
  //   star (n >= 3): L has eigenvalues 0, 1 (n - 2 times), n and d_max = n - 1, so rho = 1 - 1/n;
  //   the star on 2 nodes is K_2: W = J/2, rho = 0;
  //   complete: W = J/n, rho = 0.
  // Tolerance: the dense SVD's backward error on an n x n matrix of norm <= 1, 64 n eps.
  const double pi = std::acos(-1.0);
  const auto& fig = object_with_id("topologies", "rho_by_topology");
  std::map<std::string, std::function<double(int)>> closed = {
      {"ring",
       [&](int n) {
         return std::max(1.0 / 3 + 2.0 / 3 * std::cos(2 * pi / n),
                         std::abs(1.0 / 3 + 2.0 / 3 * std::cos(pi * (n - (n % 2)) / n)));
       }},
      {"star", [](int n) { return n == 2 ? 0.0 : 1.0 - 1.0 / n; }},
      {"complete", [](int) { return 0.0; }}};
  int checked = 0;
  for (const auto& s : fig.at("series")) {
    const std::string name = s.at("name");
    if (!closed.count(name)) continue;
    for (std::size_t k = 0; k < s.at("x").size(); ++k) {
      const int n = s["x"][k].get<int>();
      EXPECT_NEAR(s["mean"][k].get<double>(), closed[name](n), 64 * n * 2.2e-16) << name << " n=" << n;
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);
  // Negative control: the ring's values are not the star's (the comparison can fail).
  const auto& ring = fig.at("series")[0];
  ASSERT_EQ(ring.at("name"), "ring");
  EXPECT_GT(std::abs(ring["mean"][3].get<double>() - closed["star"](ring["x"][3].get<int>())), 1e-3);
  // 1 - rho^2 is the same spectrum: consistent with rho for every point.
  const auto& gap = object_with_id("topologies", "gap_by_topology");
  for (std::size_t f = 0; f < fig.at("series").size(); ++f)
    for (std::size_t k = 0; k < fig["series"][f]["x"].size(); ++k) {
      const double rho = fig["series"][f]["mean"][k].get<double>();
      EXPECT_NEAR(gap["series"][f]["mean"][k].get<double>(), 1 - rho * rho, 1e-12);
    }
}

TEST(Experiments, ConsensusErrorsFollowTheTopology) {
  const auto& cons = object_with_id("consensus_tracking", "consensus_error");
  const auto& track = object_with_id("consensus_tracking", "tracking_error");
  for (const json* f : {&cons, &track}) {
    ASSERT_EQ(f->at("series").size(), 3u);
    EXPECT_TRUE(f->at("log_y").get<bool>());
    const auto& ring = f->at("series")[0];
    const auto& dense = f->at("series")[1];
    EXPECT_EQ(ring.at("name").get<std::string>().rfind("ring", 0), 0u);
    EXPECT_EQ(dense.at("name").get<std::string>().rfind("fully connected", 0), 0u);
    // theta^0 is common: the consensus error at t = 0 is exactly 0 (not drawn).
    if (f == &cons) {
      EXPECT_TRUE(ring["mean"][0].is_null());
    }
    for (std::size_t t = 1; t < ring["x"].size(); ++t) {
      // W = J/n makes every agent's iterate and tracker the average: what is left is rounding,
      // relative size <= (n eps)^2 ~ 1e-30 of the ring's genuine disagreement; 1e-12 leaves
      // room for growth of the iterates (a comparison of regimes, not a tolerance).
      const double d = dense["mean"][t].is_null() ? 0.0 : dense["mean"][t].get<double>();
      EXPECT_LT(d, 1e-12 * ring["mean"][t].get<double>()) << "t=" << t;
    }
  }
}

TEST(Experiments, CurvesStartAtTheExactValueOfTheUniformPolicy) {
  const auto mt = tabular::gridworld_multitask(tabular::RewardScale::Paper);
  const double v_multi = mean_value_at_zero(mt.tasks(), mt.parametrization());
  const auto single = tabular::gridworld(tabular::gridworld_paper_map(), tabular::RewardScale::Paper);
  const double v_single = mean_value_at_zero({single}, tabular::SoftmaxParametrization::tabular(100, 4));
  ExperimentRunner runner(tiny(1));
  const auto& st = runner.settings();
  tabular::CoopNavOptions c;
  c.num_agents = st.coop_agents;
  c.rows = st.coop_rows;
  c.cols = st.coop_cols;
  c.seed = 0;
  const auto cm = tabular::cooperative_navigation(c);
  std::vector<tabular::TabularMdp> coop;
  for (int i = 0; i < cm.num_agents(); ++i) coop.push_back(cm.agent(i));
  const double v_coop = mean_value_at_zero(coop, cm.parametrization());
  const auto car = tabular::mountain_car({});
  const double v_car = mean_value_at_zero({car}, tabular::SoftmaxParametrization::tabular(car.num_states(), 3));
  // GridWorld: H = 100, S A = 400 entries (deterministic moves), |r| <= 10.72; coop: H = 20.
  const double tol_grid = value_tolerance(100, 400, 10.72);
  const double tol_coop = value_tolerance(20, static_cast<std::size_t>(coop[0].num_states()) * 125 * 8, 1.0);
  const std::map<std::string, std::pair<double, double>> expected = {
      {"multitask_ring", {v_multi, tol_grid}},
      {"multitask_dense", {v_multi, tol_grid}},
      {"multitask_bipartite", {v_multi, tol_grid}},
      {"multitask_beta", {v_multi, tol_grid}},
      {"single_agent", {v_single, tol_grid}},
      {"coop_nav", {v_coop, tol_coop}},
      // MountainCar: H = 200, 145 states x 3 actions with at most 16 successors (4 x 4 lattice), |r| <= 1.
      {"single_agent_mountaincar",
       {v_car, value_tolerance(200, static_cast<std::size_t>(car.num_states()) * 3 * 16, 1.0)}}};
  EXPECT_LT(v_multi, -1.0);  // the uniform policy loses value in every grid (obstacles, distance)
  for (const auto& [name, ev] : expected) {
    SCOPED_TRACE(name);
    for (const auto& s : all_results().at(name).document.at("series")) {
      EXPECT_NEAR(s["mean"][0].get<double>(), ev.first, ev.second) << s.at("name");
      EXPECT_EQ(s["lo"][0].get<double>(), s["hi"][0].get<double>());  // every seed starts at theta^0 = 0
    }
  }
}

TEST(Experiments, TableEntriesAreExactValuesOfTheRecordedPolicies) {
  const auto& r = all_results().at("generalization");
  const auto mt = tabular::gridworld_multitask(tabular::RewardScale::Paper);
  const auto& rows = r.document.at("rows");
  ASSERT_EQ(rows.size(), 9u);  // Agent 1..5, MDNPG (two steps), MDPGT, PG with entropy (Table `tab: task`)
  for (const auto& row : rows) {
    const std::string name = row[0];
    SCOPED_TRACE(name);
    const auto& pols = r.policies.at(name);
    ASSERT_EQ(pols.size(), 2u);
    double sum = 0;
    for (int j = 0; j < 5; ++j) {
      double v = 0;
      for (const auto& theta : pols)
        v += tabular::value(mt.task(j), tabular::SoftmaxPolicy<double>(mt.parametrization(), theta)) / 2.0;
      // The same DP on the same policy: only the order of the seed average differs.
      EXPECT_NEAR(row[static_cast<std::size_t>(j + 1)].get<double>(), v, value_tolerance(100, 400, 10.72));
      sum += v;
    }
    EXPECT_NEAR(row[6].get<double>(), sum, 5 * value_tolerance(100, 400, 10.72));
  }
  // The learned policies moved away from theta^0 = 0.
  double norm = 0;
  for (double x : r.policies.at("MDNPG eta=0.0003")[0]) norm += x * x;
  EXPECT_GT(norm, 0.0);
}

TEST(Experiments, IdenticalForOneThreadAndRerunsAndOrder) {
  // A fresh runner with one thread, experiments in another order than all_results() used:
  // same documents (the table's ring runs are recomputed here, not shared).
  ExperimentRunner runner(tiny(1));
  for (const char* n : {"generalization", "coop_nav", "multitask_beta", "single_agent"}) {
    SCOPED_TRACE(n);
    const auto r = runner.run(n);
    EXPECT_EQ(r.document, all_results().at(n).document);
    EXPECT_EQ(r.summary, all_results().at(n).summary);
  }
  // The ring runs of the figure and the table's MDNPG row are the same runs.
  const auto again = runner.run("multitask_ring");
  EXPECT_EQ(again.document, all_results().at("multitask_ring").document);
}

TEST(Experiments, AnotherRootSeedGivesOtherCurves) {
  auto o = tiny(2);
  o.root_seed = 12;
  ExperimentRunner runner(o);
  const auto r = runner.run("single_agent");
  const auto& a = r.document.at("series")[0].at("mean");
  const auto& b = all_results().at("single_agent").document.at("series")[0].at("mean");
  EXPECT_EQ(a[0], b[0]);  // same theta^0
  EXPECT_NE(a[3], b[3]);
}

TEST(Experiments, InvalidOptionsThrowInvalidInputNamingTheOption) {
  auto expect_invalid = [](ExperimentOptions o, const std::string& field) {
    try {
      ExperimentRunner r(o);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), field);
    }
  };
  auto o = tiny(1);
  o.threads = 0;
  expect_invalid(o, "--threads");
  o = tiny(1);
  o.seeds = -2;
  expect_invalid(o, "--seeds");
  o = tiny(1);
  o.only = "nosuch";
  expect_invalid(o, "--only");
  o = tiny(1);
  o.iterations = -1;
  expect_invalid(o, "--iterations");
}

TEST(Experiments, SizesResolveToDocumentedSettings) {
  ExperimentOptions o;
  const auto reduced = settings_for(o);
  EXPECT_EQ(reduced.seeds, 3);
  EXPECT_EQ(reduced.multitask_iterations, 100);
  o.size = ExperimentSize::Paper;
  const auto paper = settings_for(o);
  EXPECT_EQ(paper.seeds, 5);  // the paper's five random instances
  EXPECT_GT(paper.multitask_iterations, reduced.multitask_iterations);
  EXPECT_GE(paper.betas.size(), reduced.betas.size());
}

}  // namespace
}  // namespace mdnpg::verify

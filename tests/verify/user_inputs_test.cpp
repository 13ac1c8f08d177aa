// The user's models and graph (verify/user_inputs.hpp) and the collaborative model format
// (tabular/model_io.hpp): what is read, and every refusal with the file and field it names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/model_io.hpp"
#include "mdnpg/verify/user_inputs.hpp"

namespace mdnpg::verify {
namespace {

std::string dir() {
  static const std::string d = [] {
    const auto p = std::filesystem::path(testing::TempDir()) / "mdnpg_user_inputs";
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return d;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// A 2-state, `A`-action model: action a moves to state a % 2, reward `r` everywhere.
std::string model(int A, double r = 0.5, int H = 3) {
  std::string P = "[", R = "[";
  for (int s = 0; s < 2; ++s) {
    P += s ? ",[" : "[";
    R += s ? ",[" : "[";
    for (int a = 0; a < A; ++a) {
      P += std::string(a ? "," : "") + (a % 2 == 0 ? "[1,0]" : "[0,1]");
      R += std::string(a ? "," : "") + std::to_string(r);
    }
    P += "]";
    R += "]";
  }
  return "{\"num_states\": 2, \"num_actions\": " + std::to_string(A) + ", \"transitions\": " + P +
         "], \"rewards\": " + R +
         "], \"initial_distribution\": [1, 0], \"gamma\": 0.9, \"horizon\": " + std::to_string(H) + "}";
}

/// Expects InvalidInput whose message contains every fragment.
template <class F>
void expect_refused(F f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    for (const auto& s : fragments) EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
  }
}

TEST(UserModels, RepeatedMdpFilesOneAgentEach) {
  ModelSources s;
  s.mdp_files = {write("a.json", model(2, 0.1)), write("b.json", model(2, -0.3)), write("c.json", model(2, 0.7))};
  const auto u = load_user_models(s);
  ASSERT_EQ(u.models.mdps.size(), 3u);
  EXPECT_EQ(u.models.parametrization->num_params(), 4);
  EXPECT_DOUBLE_EQ(u.models.mdps[1].expected_reward(0, 0), -0.3);  // agent order = flag order
  EXPECT_EQ(u.files, s.mdp_files);
  ASSERT_EQ(u.digests.size(), 3u);
  EXPECT_NE(u.digests[0].find(" sha256:"), std::string::npos);
  EXPECT_NE(u.digests[0], u.digests[1]);  // different contents, different digests
}

TEST(UserModels, ListFileResolvesRelativePathsAndCassandra) {
  write("la.json", model(2));
  write("lb.pomdp",
        "discount: 0.9\nvalues: reward\nstates: 2\nactions: 2\nstart: 1 0\nT: 0 : 0 : 0 1\n"
        "T: 0 : 1 : 1 1\nT: 1 : 0 : 0 1\nT: 1 : 1 : 1 1\nR: * : * : * : * 0.25\n");
  ModelSources s;
  s.models_list = write("list.json", R"({"models": ["la.json", {"cassandra": "lb.pomdp", "horizon": 3}]})");
  const auto u = load_user_models(s);
  ASSERT_EQ(u.models.mdps.size(), 2u);
  EXPECT_EQ(u.models.mdps[1].horizon(), 3);
  EXPECT_EQ(u.digests.size(), 3u);  // the list and both models
  s.models_list = write("list2.json", R"({"models": [{"cassandra": "lb.pomdp"}]})");
  expect_refused([&] { load_user_models(s); }, {"list2.json", "models", "[0]", "horizon"});
  s.models_list = write("list3.json", R"({"models": []})");
  expect_refused([&] { load_user_models(s); }, {"list3.json", "non-empty"});
  s.models_list = write("list4.json", R"({"models": ["nowhere.json"]})");
  expect_refused([&] { load_user_models(s); }, {"nowhere.json"});
}

TEST(UserModels, RefusesMismatchedSizesAndSourceMistakes) {
  ModelSources s;
  s.mdp_files = {write("m2.json", model(2)), write("m3.json", model(3))};
  expect_refused([&] { load_user_models(s); }, {"m3.json", "num_actions", "3", "= 2", "m2.json"});
  ModelSources none;
  expect_refused([&] { load_user_models(none); }, {"0 given", "exactly one model source"});
  ModelSources two;
  two.mdp_files = {write("m2b.json", model(2))};
  two.collaborative = "x.json";
  expect_refused([&] { load_user_models(two); }, {"2 given"});
  ModelSources cass;
  cass.cassandra_files = {"lb.pomdp"};
  expect_refused([&] { load_user_models(cass); }, {"--horizon", "required with --cassandra"});
  ModelSources bad;
  bad.mdp_files = {write("bad.json", R"({"num_states": 2, "num_actions": 1, "transitions": [[[0.5, 0.4]], [[1, 0]]],
     "rewards": [[0], [0]], "initial_distribution": [1, 0], "gamma": 0.9, "horizon": 2})")};
  expect_refused([&] { load_user_models(bad); }, {"bad.json", "transitions"});
}

TEST(UserGraph, MatrixRowsSizeAndEdges) {
  GraphSource g;
  g.matrix_file = write("W.json", R"({"W": [[0.5, 0.5, 0], [0.5, 0.25, 0.25], [0, 0.25, 0.75]]})");
  const auto w = load_user_graph(g, 3);
  EXPECT_EQ(w.W.rows(), 3);
  EXPECT_DOUBLE_EQ(w.W.coeff(2, 2), 0.75);
  EXPECT_EQ(w.scheme, "given");
  expect_refused([&] { load_user_graph(g, 4); }, {"W.json", "3 x 3", "n = 4"});
  // A row sum of 0.999 is refused (naming the row); 1 - 1e-16 (rounding) is accepted.
  g.matrix_file = write("Wbad.json", R"({"W": [[0.5, 0.5], [0.5, 0.499]]})");
  expect_refused([&] { load_user_graph(g, 2); }, {"Wbad.json", "[1]", "row sum 0.999"});
  g.matrix_file = write("Wround.json", R"({"W": [[0.1, 0.2, 0.7], [0.3, 0.3, 0.4], [0.6, 0.5, -0.1]]})");
  expect_refused([&] { load_user_graph(g, 3); }, {"Wround.json", "-0.1"});  // negative entry
  g.allow_negative = true;
  EXPECT_EQ(load_user_graph(g, 3).W.rows(), 3);  // 0.1 + 0.2 + 0.7 rounds within n 2^-52
  GraphSource e;
  e.edges_file = write("path.edges", "0 1\n1 2\n");
  e.weights = "metropolis";
  const auto p = load_user_graph(e, 3);
  EXPECT_DOUBLE_EQ(p.W.coeff(0, 1), 1.0 / 3.0);  // metropolis: 1 / (1 + max(deg 1, deg 2))
  expect_refused([&] { load_user_graph(e, 2); }, {"path.edges"});
  GraphSource both = e;
  both.matrix_file = "W.json";
  expect_refused([&] { load_user_graph(both, 3); }, {"exactly one graph source"});
}

TEST(CollaborativeModel, ReadsJointDynamicsAndAgentRewards) {
  // 1 state, agents with 2 and 3 actions (6 joint actions), agent rewards r_1 = a, r_2 = -a.
  const std::string text = R"({"format": "mdnpg-collaborative-1", "num_states": 1, "action_sizes": [2, 3],
    "transitions": [[[1], [1], [1], [1], [1], [1]]],
    "agent_rewards": [[[0, 0.2, 0.4, 0.6, 0.8, 1]], [[0, -0.2, -0.4, -0.6, -0.8, -1]]],
    "initial_distribution": [1], "gamma": 0.5, "horizon": 2})";
  const auto cm = tabular::parse_collaborative_json(text, "coop.json");
  ASSERT_EQ(cm.num_agents(), 2);
  EXPECT_EQ(cm.num_joint_actions(), 6);
  EXPECT_EQ(cm.parametrization()->num_params(), 5);  // 2 + 3 product-softmax logits
  EXPECT_DOUBLE_EQ(cm.agent(0).expected_reward(0, 3), 0.6);
  EXPECT_DOUBLE_EQ(cm.agent(1).expected_reward(0, 3), -0.6);
  EXPECT_DOUBLE_EQ(cm.team().expected_reward(0, 3), 0.0);  // (1/n) sum_i r_i
  const auto refused = [&](const std::string& from, const std::string& to, std::initializer_list<std::string> f) {
    std::string t = text;
    const auto k = t.find(from);
    ASSERT_NE(k, std::string::npos) << from;
    t.replace(k, from.size(), to);
    expect_refused([&] { tabular::parse_collaborative_json(t, "coop.json"); }, f);
  };
  refused("\"action_sizes\": [2, 3]", "\"action_sizes\": [2, 2]", {"coop.json", "transitions"});
  refused("\"action_sizes\": [2, 3]", "\"action_sizes\": [2, 0]", {"action_sizes", "[1]", "1 <= A_j"});
  {  // an agent with one action (A_j = 1) is accepted (mutation b01016be refused it)
    std::string t = text;
    const std::string from = "\"action_sizes\": [2, 3]";
    t.replace(t.find(from), from.size(), "\"action_sizes\": [1, 6]");
    const auto one = tabular::parse_collaborative_json(t, "coop.json");
    EXPECT_EQ(one.num_agents(), 2);
    EXPECT_EQ(one.parametrization()->num_params(), 7);
  }
  refused("mdnpg-collaborative-1", "mdnpg-collaborative-2", {"format"});
  refused(", [[0, -0.2, -0.4, -0.6, -0.8, -1]]]", "]", {"agent_rewards", "one reward table per agent (2)"});
  refused("[[0, -0.2, -0.4, -0.6, -0.8, -1]]", "[[0, -0.2, -0.4]]", {"coop.json agent_rewards[1]", "rewards"});
  refused("\"gamma\": 0.5", "\"gamma\": 0.5, \"rewards\": [[0]]", {"rewards", "absent in the collaborative format"});
  ModelSources s;
  s.collaborative = write("coop.json", text);
  const auto u = load_user_models(s);
  EXPECT_EQ(u.models.mdps.size(), 2u);
  EXPECT_EQ(u.models.parametrization->kind(), tabular::PolicyKind::ProductSoftmax);
}

}  // namespace
}  // namespace mdnpg::verify

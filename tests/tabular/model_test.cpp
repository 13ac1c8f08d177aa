// Model construction and validation, and the model file formats (JSON and Cassandra): one test
// per class of invalid input, each checking the message names the field, index and constraint.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/model_io.hpp"
#include "mdnpg/tabular/multi_agent.hpp"
#include "support/models.hpp"

namespace mdnpg::tabular {
namespace {

// A valid 2-state, 2-action model in the pinned JSON format, with one field replaceable.
std::string model_json(const std::string& transitions = "[[[0.5,0.5],[1,0]],[[0,1],[0.25,0.75]]]",
                       const std::string& rewards = "[[1,-1],[0.5,0]]", const std::string& rho = "[1,0]",
                       const std::string& gamma = "0.9", const std::string& horizon = "3") {
  return R"({"name":"m","num_states":2,"num_actions":2,"transitions":)" + transitions + R"(,"rewards":)" + rewards +
         R"(,"initial_distribution":)" + rho + R"(,"gamma":)" + gamma + R"(,"horizon":)" + horizon + "}";
}

// Expects parse_mdp_json to throw InvalidInput whose field/index/constraint contain the given text.
void expect_rejected(const std::string& text, const std::string& field, const std::string& index,
                     const std::string& constraint_part) {
  try {
    parse_mdp_json(text, "bad.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.source(), "bad.json");
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_NE(e.index().find(index), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(constraint_part), std::string::npos) << e.what();
  }
}

TEST(ModelTest, ValidJsonModelParsesWithSparseStorage) {
  const auto m = parse_mdp_json(model_json(), "ok.json");
  EXPECT_EQ(m.num_states(), 2);
  EXPECT_EQ(m.num_entries(), 6);  // the two zero entries are not stored
  EXPECT_EQ(m.transition_probability(1, 1, 1), 0.75);
  EXPECT_EQ(m.transition_probability(0, 1, 1), 0.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(0, 0), 1.0);
  EXPECT_FALSE(m.reward_depends_on_next_state());
  EXPECT_TRUE(m.reward_range().within_paper_range());
}

TEST(ModelTest, RejectsRowsThatDoNotSumToOne) {
  expect_rejected(model_json("[[[0.5,0.4],[1,0]],[[0,1],[0.25,0.75]]]"), "transitions row sum", "[0][0]", "= 1 within");
}
TEST(ModelTest, RejectsNegativeAndOutOfRangeProbabilities) {
  expect_rejected(model_json("[[[1.5,-0.5],[1,0]],[[0,1],[0.25,0.75]]]"), "transitions", "[0][0][0]", "in [0, 1]");
}
TEST(ModelTest, RejectsNonNumbersAndNonFiniteNumbers) {
  expect_rejected(model_json("[[[\"NaN\",0.5],[1,0]],[[0,1],[0.25,0.75]]]"), "transitions", "[0][0][0]", "a number");
  expect_rejected(model_json("[[[0.5,0.5],[1,0]],[[0,1],[0.25,0.75]]]", "[[1,1e999],[0.5,0]]"), "", "",
                  "");                                       // overflow: rejected by the parser or as non-finite
  EXPECT_NO_THROW(parse_mdp_json(model_json(), "ok.json"));  // the unmodified model is accepted
}
TEST(ModelTest, RejectsWrongShapes) {
  expect_rejected(model_json("[[[0.5,0.5],[1,0]]]"), "transitions", "", "length 2");
  expect_rejected(model_json("[[[0.5,0.5,0],[1,0]],[[0,1],[0.25,0.75]]]"), "transitions", "[0][0]", "length 2");
  expect_rejected(model_json("[[[0.5,0.5],[1,0]],[[0,1],[0.25,0.75]]]", "[[1,-1,3],[0.5,0]]"), "rewards", "[0]",
                  "length 2");
}
TEST(ModelTest, RejectsBadInitialDistributionGammaAndHorizon) {
  const std::string P = "[[[0.5,0.5],[1,0]],[[0,1],[0.25,0.75]]]", R = "[[1,-1],[0.5,0]]";
  expect_rejected(model_json(P, R, "[0.7,0.7]"), "initial_distribution", "sum", "= 1 within");
  expect_rejected(model_json(P, R, "[1]"), "initial_distribution", "", "length 2");
  expect_rejected(model_json(P, R, "[1.2,-0.2]"), "initial_distribution", "[0]", "in [0, 1]");
  expect_rejected(model_json(P, R, "[1,0]", "1.5"), "gamma", "", "0 <= gamma <= 1");
  expect_rejected(model_json(P, R, "[1,0]", "0.9", "0"), "horizon", "", "horizon >= 1");
  expect_rejected(model_json(P, R, "[1,0]", "0.9", "2.5"), "horizon", "", "an integer");
  expect_rejected("{\"num_states\":2}", "num_actions", "", "required key");
}

TEST(ModelTest, TheRowSumToleranceIsTheDerivedOne) {
  // 1 - 8 k u with k = 2 entries passes; 1 - 32 k u fails (tol::probability_sum(2) = 16 u).
  const double u = tol::kUnitRoundoff;
  MdpBuilder ok(1, 1, "t");
  ok.add(0, 0, 0, 0.5, 0).initial_distribution({1}).gamma(0.5).horizon(1);
  EXPECT_THROW(
      MdpBuilder(1, 1, "t").add(0, 0, 0, 1 - 64 * u, 0).initial_distribution({1}).gamma(0.5).horizon(1).build(),
      InvalidInput);
  EXPECT_NO_THROW(
      MdpBuilder(1, 1, "t").add(0, 0, 0, 1 - 4 * u, 0).initial_distribution({1}).gamma(0.5).horizon(1).build());
}

// S A = 46341^2 = 2147488281 > 2^31 - 1: refused by the size check itself, before any allocation or
// memory estimate (the memory check would refuse it too, at 56 S A bytes = 120 GB, but with another
// message: the test asserts the field and the constraint, so a broken overflow test is seen,
// mutation b909423b). One below the limit in S A passes the size check and meets the memory check.
TEST(ModelTest, StateActionCountsBeyond32BitsAreRefusedByName) {
  try {
    MdpBuilder b(46341, 46341, "big");
    ADD_FAILURE() << "accepted S A = 46341^2";
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("num_states*num_actions"), std::string::npos) << what;
    EXPECT_NE(what.find("fits in 32 bits"), std::string::npos) << what;
    EXPECT_NE(what.find("2147488281"), std::string::npos) << what;
  }
  try {
    MdpBuilder b(46340, 46340, "big");  // 2147395600 <= 2^31 - 1, 120 GB: the memory check refuses it
    ADD_FAILURE() << "accepted 120 GB of rows";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).find("fits in 32 bits"), std::string::npos) << e.what();
  }
}

TEST(ModelTest, RejectsIndicesOutOfRangeAndDuplicates) {
  EXPECT_THROW(MdpBuilder(2, 1, "t").add(0, 0, 2, 1, 0).initial_distribution({1, 0}).gamma(0.5).horizon(1).build(),
               InvalidInput);
  EXPECT_THROW(MdpBuilder(2, 1, "t")
                   .add(0, 0, 0, 0.5, 0)
                   .add(0, 0, 0, 0.5, 0)
                   .add(1, 0, 0, 1, 0)
                   .initial_distribution({1, 0})
                   .gamma(0.5)
                   .horizon(1)
                   .build(),
               InvalidInput);
  EXPECT_THROW(MdpBuilder(0, 1, "t"), InvalidInput);
}

TEST(ModelTest, RewardRangeIsReportedAgainstThePapersInterval) {
  const auto m = parse_mdp_json(model_json("[[[0.5,0.5],[1,0]],[[0,1],[0.25,0.75]]]", "[[3,-1],[0.5,0]]"), "r.json");
  EXPECT_EQ(m.reward_range().max, 3.0);
  EXPECT_FALSE(m.reward_range().within_paper_range());
}

TEST(ModelTest, RewardsOnTheNextStateAndSparseFormRoundTrip) {
  const std::string R3 = "[[[1,2],[0.5,0]],[[0,-1],[0.25,0.75]]]";
  const auto m = parse_mdp_json(model_json("[[[0.5,0.5],[1,0]],[[0,1],[0.25,0.75]]]", R3), "r3.json");
  EXPECT_TRUE(m.reward_depends_on_next_state());
  EXPECT_DOUBLE_EQ(m.expected_reward(0, 0), 1.5);
  for (int limit : {500, 0}) {  // dense and sparse written forms
    const auto back = parse_mdp_json(write_mdp_json(m, limit), "round.json");
    const auto p = tabular_softmax<double>(2, 2, {0.3, -0.2, 1.0, 0.0});
    EXPECT_EQ(value(back, p), value(m, p));  // bit-identical: same numbers, same order
    EXPECT_EQ(back.num_entries(), m.num_entries());
  }
}

TEST(ModelTest, ThetaFileIsCheckedAgainstTheModel) {
  EXPECT_EQ(parse_theta_json("{\"theta\": [[1,2],[3,4]]}", "t.json", 2, 2)[3], 4.0);
  EXPECT_THROW(parse_theta_json("{\"theta\": [[1,2]]}", "t.json", 2, 2), InvalidInput);
  EXPECT_THROW(parse_theta_json("{\"theta\": [[1,2],[3,\"x\"]]}", "t.json", 2, 2), InvalidInput);
  EXPECT_THROW(parse_theta_json("{\"th\": []}", "t.json", 2, 2), InvalidInput);
  EXPECT_THROW(read_theta_json("/nonexistent/theta.json", 2, 2), InvalidInput);
}

TEST(CassandraTest, ParsesTheMdpSubsetWithWildcardsAndOverrides) {
  const std::string text = R"(# a two-state MDP
discount: 0.9
values: reward
states: left right
actions: stay go
start: 0.25 0.75
T: stay identity
T: go : left : right 1.0
T: go : right
0.5 0.5
R: * : * : * 0
R: go : left : * 1.5
R: go : right : left -1  # overrides the wildcard line above
)";
  const auto m = parse_cassandra(text, "two.mdp", 4);
  EXPECT_EQ(m.num_states(), 2);
  EXPECT_EQ(m.num_actions(), 2);
  EXPECT_EQ(m.gamma(), 0.9);
  EXPECT_EQ(m.horizon(), 4);
  EXPECT_EQ(m.transition_probability(0, 0, 0), 1.0);
  EXPECT_EQ(m.transition_probability(0, 1, 1), 1.0);
  EXPECT_EQ(m.transition_probability(1, 1, 0), 0.5);
  EXPECT_EQ(m.transition_reward(0, 1, 1), 1.5);
  EXPECT_EQ(m.transition_reward(1, 1, 0), -1.0);
  EXPECT_EQ(m.initial_distribution()[1], 0.75);
  // The same model in JSON gives the same exact value (negative control: a different reward does not).
  const auto js = parse_mdp_json(R"({"num_states":2,"num_actions":2,"transitions":[[[1,0],[0,1]],[[0,1],[0.5,0.5]]],
    "rewards":[[[0,0],[0,1.5]],[[0,0],[-1,0]]],"initial_distribution":[0.25,0.75],"gamma":0.9,"horizon":4})",
                                 "same.json");
  const auto p = tabular_softmax<double>(2, 2, {0.1, 0.4, -0.3, 0.2});
  EXPECT_EQ(value(m, p), value(js, p));
  EXPECT_NE(value(m.with_reward_scale(2.0), p), value(js, p));
}

TEST(CassandraTest, CostsAreNegatedAndStartCanNameAState) {
  const auto m = parse_cassandra(
      "discount: 1\nvalues: cost\nstates: 2\nactions: 1\nstart: 1\nT: 0 identity\nR: 0 : 1 : 1 2\n", "c.mdp", 1);
  EXPECT_EQ(m.initial_distribution()[1], 1.0);
  EXPECT_EQ(m.transition_reward(0, 0, 0), 0.0);
  EXPECT_EQ(m.transition_reward(1, 0, 1), -2.0);
}

TEST(CassandraTest, ErrorsNameTheLine) {
  const auto expect_line = [](const std::string& text, const std::string& line, const std::string& part) {
    try {
      parse_cassandra(text, "bad.mdp", 3);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(line), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_line("discount: 0.9\nstates: 2\nactions: 1\nT: 0 : 0 : 5 1\n", "line 4", "an index in 0..1");
  // Fuzz findings (tests/fuzz/corpus/cassandra/finding-*): a second declaration of the states
  // (the names of the first outlived it: a heap overflow at start:), repeated names.
  expect_line("discount: 1\nvalues: cost\nstates: count\nstates: 1\nactions: 1\nstart: 1\n", "line 4", "declared once");
  expect_line("discount: 0.9\nstates: 2\nactions: 1\nactions: 2\n", "line 4", "declared once");
  expect_line("discount: 0.9\nstates: a b a\nactions: 1\n", "line 2", "distinct names");
  // "start:" as the last token: the value is read at the last token, never past the end
  // (mutation 3099d2ce read t_[size]; ASan sees it, and the message names the last line).
  expect_line("discount: 0.9\nstates: 2\nactions: 1\nstart:", "line 4", "");
  // 1e15 table entries: refused by the memory limit before allocating.
  EXPECT_THROW(parse_cassandra("discount: 0.9\nstates: 100000\nactions: 100000\nT: 0 : 0 : 0 1\n", "big.mdp", 3),
               InvalidInput);
  expect_line("discount: 0.9\nstates: 2\nactions: 1\nT: 0 : 0 : 1 abc\n", "line 4", "a number");
  expect_line("discount: 0.9\nstates: 2\nactions: 1\nT: 0 identity\nobservations: 2\n", "line 5", "observations");
  expect_line("states: 2\nactions: 1\nT: 0 identity\n", "discount", "required");
  expect_line("discount: 0.9\nstates: 2\nactions: 1\nT: 0 : 0\n0.5 0.4\nT: 0 : 1 : 1 1\n", "set on line(s) 4",
              "= 1 within");
  expect_line("discount: 0.9\nstates: 2\nactions: 1\nT: 0 : 0 : 0 1\n", "state 1) never set",
              "= 1 within");  // row of state 1 missing
  expect_line("discount: 0.9\nstates: 2\nactions: 2\nT: * identity\nT: 1 : 0 : 1 1.5\n", "line 5: T: 1 : 0 : 1",
              "in [0, 1]");
  EXPECT_THROW(parse_cassandra("discount: 0.9\nstates: 1\nactions: 1\nT: 0 identity\n", "h.mdp", 0), InvalidInput);
}

TEST(MultiAgentTest, MultiTaskNeedsCommonStateAndActionSpaces) {
  const auto a = test::random_tiny_mdp(1, {.S = 3, .A = 2});
  const auto b = test::random_tiny_mdp(2, {.S = 3, .A = 2});
  EXPECT_NO_THROW(MultiTaskModel({a, b}));
  EXPECT_THROW(MultiTaskModel({a, test::random_tiny_mdp(3, {.S = 4, .A = 2})}), InvalidInput);
  EXPECT_THROW(MultiTaskModel({a, b.with_gamma(0.5)}), InvalidInput);
}

TEST(MultiAgentTest, CollaborativeTeamValueIsTheMeanOfAgentValues) {
  const auto joint = test::random_tiny_mdp(5, {.S = 2, .A = 4, .H = 3});
  std::vector<std::vector<double>> r(2, std::vector<double>(static_cast<std::size_t>(joint.num_entries())));
  Rng rng(5);
  for (auto& ri : r)
    for (auto& x : ri) x = rng.uniform(-1, 1);
  const CollaborativeModel cm(joint, {2, 2}, r);
  const SoftmaxPolicy<double> p(cm.parametrization(), test::random_theta(5, 8));
  // V = (1/n) sum_i V_i (eq. `eq: marl1`), by linearity of the DP in r: rounding ~ H S A u.
  EXPECT_NEAR(value(cm.team(), p), 0.5 * (value(cm.agent(0), p) + value(cm.agent(1), p)), 1e-14);
  EXPECT_EQ(cm.joint_action({1, 0}), 2);
  EXPECT_EQ(cm.local_actions(3), (std::vector<int>{1, 1}));
  EXPECT_THROW(CollaborativeModel(joint, {2, 3}, r), InvalidInput);  // 2 x 3 != 4 joint actions
  // An agent with one action is an agent (A_j >= 1, mutation cf275a11 refused A_j = 1).
  const CollaborativeModel one(joint, {1, 4}, r);
  EXPECT_EQ(one.num_agents(), 2);
  EXPECT_EQ(one.parametrization()->num_params(), 2 * (1 + 4));
  EXPECT_THROW(CollaborativeModel(joint, {0, 4}, r), InvalidInput);
}

TEST(ModelTest, IntegerFieldsAcceptFloatsUpTo9e15) {
  // An integer written as a float is read exactly up to 9e15 (below 2^53): num_states = 9e15 passes
  // the integer reading and is refused by the size check (mutation b4014dd7 refused it as "an
  // integer"); 9.1e15 is not an integer this reader accepts.
  const auto constraint_of = [](const std::string& text) {
    try {
      parse_mdp_json(text, "big.json");
    } catch (const InvalidInput& e) {
      return e.constraint();
    }
    return std::string("accepted");
  };
  std::string t = model_json();
  t.replace(t.find("\"num_states\":2"), 14, "\"num_states\":9e15");
  EXPECT_NE(constraint_of(t), "an integer") << constraint_of(t);
  EXPECT_NE(constraint_of(t), "accepted");
  std::string u = model_json();
  u.replace(u.find("\"num_states\":2"), 14, "\"num_states\":9.1e15");
  EXPECT_EQ(constraint_of(u), "an integer");
}
TEST(ModelTest, RejectsInvalidJson) {
  try {
    parse_mdp_json("{\n\"num_states\": 2,,\n}", "broken.json");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mdnpg::tabular

// How a run ends (lib/include/mdnpg/core/run_status.hpp): a run whose iterates become non-finite
// stops at that iteration with a status naming the iteration, the agent and the quantity, keeps
// only finite records, and ends on the last finite iterate; every registered method validates
// theta^0. Negative controls: the same runs on sane inputs complete with every record finite.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mdnpg/core/methods.hpp"
#include "mdnpg/core/run_status.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"

namespace mdnpg::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

AgentModels tiny_models(int n, double reward_scale) {
  AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(test::random_tiny_mdp(40 + static_cast<std::uint64_t>(i),
                                           {.S = 3, .A = 2, .H = 4, .reward_scale = reward_scale}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  return m;
}

/// W mixing that writes `bad` into entry (1, agent) of its output from its `after`-th call on:
/// a fault injected into exactly one agent's parameters at a known point of the run.
class FaultyCommunicator final : public Communicator {
 public:
  FaultyCommunicator(const Eigen::MatrixXd& W, int after, int agent, double bad)
      : inner_(W), after_(after), agent_(agent), bad_(bad) {}
  int num_agents() const override { return inner_.num_agents(); }
  void mix(Eigen::MatrixXd& X) const override {
    inner_.mix(X);
    if (++calls_ >= after_) X(1, agent_) = bad_;
  }
  const Eigen::SparseMatrix<double, Eigen::RowMajor>* mixing_matrix() const override { return inner_.mixing_matrix(); }

 private:
  InProcessCommunicator inner_;
  int after_, agent_;
  double bad_;
  mutable int calls_ = 0;
};

void expect_finite_records(const RunResult& r, const std::string& what) {
  for (const auto& rec : r.records)
    for (double x : {rec.value_at_mean, rec.grad_norm2_avg, rec.grad_norm2_at_mean, rec.consensus_error,
                     rec.direction_norm2, rec.step_norm2})
      EXPECT_TRUE(std::isfinite(x)) << what << " t = " << rec.t;
  EXPECT_TRUE(r.theta_final.allFinite()) << what;
}

TEST(RunStatusTest, FirstNonFiniteNamesQuantityAgentAndComponentInScanOrder) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 4), b = Eigen::MatrixXd::Zero(3, 4);
  EXPECT_FALSE(first_non_finite(7, {{"a", &a}, {"b", &b}}).diverged);  // negative control
  b(2, 1) = kInf;
  b(0, 3) = kNaN;
  a(1, 2) = -kInf;
  auto s = first_non_finite(7, {{"a", &a}, {"b", &b}});
  EXPECT_TRUE(s.diverged);
  EXPECT_EQ(s.iteration, 7);
  EXPECT_EQ(s.quantity, "a");  // the quantities are scanned in the order given
  EXPECT_EQ(s.agent, 2);
  EXPECT_EQ(s.component, 1);
  EXPECT_EQ(s.text(), "diverged at t = 7: agent 2, a[1] = -inf");
  a(1, 2) = 0;
  s = first_non_finite(7, {{"a", &a}, {"b", &b}});
  EXPECT_EQ(s.agent, 1);  // agent by agent: (2, 1) before (0, 3)
  EXPECT_EQ(s.component, 2);
  // The JSON form reads back, and anything else is refused with the field named.
  const auto back = status_from_json(status_json(s), "t.json");
  EXPECT_EQ(back.text(), s.text());
  EXPECT_FALSE(status_from_json(status_json(RunStatus{}), "t.json").diverged);
  auto j = status_json(s);
  j["value"] = "1.5";
  EXPECT_THROW(status_from_json(j, "t.json"), InvalidInput);
  j = status_json(s);
  j["agent"] = -2;
  EXPECT_THROW(status_from_json(j, "t.json"), InvalidInput);
  EXPECT_THROW(status_from_json(nlohmann::json::array(), "t.json"), InvalidInput);
  EXPECT_THROW(status_from_json({{"state", "exploded"}}, "t.json"), InvalidInput);
}

/// A model whose returns or gradient estimates could not be represented is refused when built.
TEST(RunStatusTest, ModelsWhoseValuesOverflowAreRefused) {
  // max|r| <= 1e150 (the draws are uniform in [-scale, scale]), H = 4: (2 H^2 max|r|)^2 <= 1.03e303.
  EXPECT_NO_THROW(test::random_tiny_mdp(1, {.H = 4, .reward_scale = 1e150}));
  try {
    test::random_tiny_mdp(1, {.H = 4, .reward_scale = 1e300});  // the square overflows
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("(2 H^2 max|r|)^2 finite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(test::random_tiny_mdp(1, {.H = 4, .reward_scale = 1e150}).with_horizon(1 << 30), InvalidInput);
}

/// Every registered method: a NaN entry in theta^0 is refused before anything runs.
TEST(RunStatusTest, EveryMethodValidatesThetaZero) {
  for (const auto& m : methods()) {
    const int n = m.single_agent ? 1 : 3;
    const auto models = tiny_models(n, 1.0);
    const InProcessCommunicator comm(n == 1 ? Eigen::MatrixXd::Ones(1, 1) : test::ring_W(n));
    auto theta0 = initial_parameters(models);
    const CommonOptions common{.step_size = 0.01, .iterations = 2};
    EXPECT_NO_THROW(run_method(m.name, models, comm, theta0, common)) << m.name;  // negative control
    theta0[3] = kNaN;
    try {
      run_method(m.name, models, comm, theta0, common);
      ADD_FAILURE() << m.name << " ran from a NaN theta^0";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("theta0[3]"), std::string::npos) << m.name << ": " << e.what();
    }
  }
}

/// Every registered method (value propagation with its SGD step: Adam's normalised step cannot
/// overflow), on a model with rewards of 1e150 (representable: (2 H^2 max|r|)^2 = 1e303) and a step
/// of 1e10: the iterates or their squared norms overflow, the run stops with a diverged status and
/// only finite records; the same method on rewards of size 1 and a step of 0.01 completes all
/// T + 1 iterations with every record finite.
TEST(RunStatusTest, EveryMethodStopsWhenItsQuantitiesOverflow) {
  for (const auto& m : methods()) {
    SCOPED_TRACE(m.name);
    const int n = m.single_agent ? 1 : 3;
    const InProcessCommunicator comm(n == 1 ? Eigen::MatrixXd::Ones(1, 1) : test::ring_W(n));
    const CommonOptions common{.step_size = 0.01, .iterations = 4};
    const auto sane = tiny_models(n, 1.0);
    const auto ok = run_method(m.name, sane, comm, initial_parameters(sane), common);
    EXPECT_FALSE(ok.status.diverged) << m.name << ": " << ok.status.text();
    EXPECT_EQ(ok.records.size(), 5u) << m.name;
    expect_finite_records(ok, m.name);
    const auto huge = tiny_models(n, 1e150);
    MethodValues values;
    if (m.name == "value-propagation") values["optimizer"] = std::string("sgd");
    const auto bad =
        run_method(m.name, huge, comm, initial_parameters(huge), {.step_size = 1e10, .iterations = 4}, values);
    EXPECT_TRUE(bad.status.diverged) << m.name;
    EXPECT_EQ(static_cast<int>(bad.records.size()), bad.status.iteration) << m.name;
    EXPECT_EQ(bad.completed_iterations, bad.status.iteration) << m.name;
    EXPECT_FALSE(bad.status.quantity.empty()) << m.name;
    expect_finite_records(bad, m.name);
  }
}

/// A fault injected into agent 2's parameters by the k-th mixing step stops the decentralized
/// methods at the iteration that mixing belongs to, naming agent 2, with t records before it.
TEST(RunStatusTest, InjectedFaultStopsAtItsIterationAndAgent) {
  const int n = 4;
  const auto models = tiny_models(n, 1.0);
  for (const char* name : {"mdnpg", "mdpgt", "exact-gt"}) {
    // MDNPG's loop mixes y^1 before t = 0, then theta^{t+1} and y^{t+2} at each t: call 2t + 2
    // is theta^{t+1}'s. The fault at call 6 is in theta^3, found at t = 2 as "theta^{t+1}".
    const FaultyCommunicator comm(test::ring_W(n), 6, 2, kInf);
    const auto r = run_method(name, models, comm, initial_parameters(models), {.step_size = 0.01, .iterations = 10});
    ASSERT_TRUE(r.status.diverged) << name;
    EXPECT_EQ(r.status.iteration, 2) << name;
    EXPECT_EQ(r.status.agent, 2) << name;
    EXPECT_EQ(r.status.component, 1) << name;
    EXPECT_EQ(r.status.quantity, "theta^{t+1}") << name;
    EXPECT_EQ(r.records.size(), 2u) << name;
    expect_finite_records(r, name);
  }
  // The same fault one call later lands in y^{t+2}, the tracker: found at t = 3.
  const FaultyCommunicator comm(test::ring_W(n), 7, 2, kNaN);
  const auto r = run_method("mdnpg", models, comm, initial_parameters(models), {.step_size = 0.01, .iterations = 10});
  ASSERT_TRUE(r.status.diverged);
  EXPECT_EQ(r.status.iteration, 3);
  EXPECT_EQ(r.status.quantity, "y^{t+1} (tracker)");
}

}  // namespace
}  // namespace mdnpg::core

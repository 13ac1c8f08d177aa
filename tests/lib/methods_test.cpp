// The method registry (lib/include/mdnpg/core/methods.hpp): every registered method run through
// the registry gives bit for bit the records of its direct run_* call; every option is
// validated, with its name in the message (a bad value per option, and the default as the
// negative control); unknown methods, options and values of the wrong type are rejected with
// the list of what exists; the defaults are the implementations' own.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "mdnpg/core/baselines.hpp"
#include "mdnpg/core/methods.hpp"
#include "mdnpg/core/value_propagation.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"

namespace mdnpg::core {
namespace {

AgentModels tiny_method_models(int n) {
  AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(test::random_tiny_mdp(40 + static_cast<std::uint64_t>(i), {.S = 3, .A = 2, .H = 4}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  return m;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

void expect_same_records(const RunResult& a, const RunResult& b, const std::string& what) {
  ASSERT_EQ(a.records.size(), b.records.size()) << what;
  for (std::size_t t = 0; t < a.records.size(); ++t) {
    const auto &x = a.records[t], &y = b.records[t];
    EXPECT_EQ(x.t, y.t) << what;
    for (const auto& [fx, fy, name] :
         {std::tuple{x.value_at_mean, y.value_at_mean, "value_at_mean"},
          {x.grad_norm2_avg, y.grad_norm2_avg, "grad_norm2_avg"},
          {x.grad_norm2_at_mean, y.grad_norm2_at_mean, "grad_norm2_at_mean"},
          {x.consensus_error, y.consensus_error, "consensus"},
          {x.tracking_error, y.tracking_error, "tracking"},
          {x.direction_norm2, y.direction_norm2, "direction"},
          {x.mean_direction_norm2, y.mean_direction_norm2, "mean_direction"},
          {x.estimator_error, y.estimator_error, "estimator"},
          {x.mean_estimator_error, y.mean_estimator_error, "mean_estimator"},
          {x.step_norm2, y.step_norm2, "step"},
          {x.tracker_identity_residual, y.tracker_identity_residual, "tracker_identity"},
          {x.mean_update_identity_residual, y.mean_update_identity_residual, "mean_update_identity"},
          {x.omega_mean, y.omega_mean, "omega_mean"}})
      EXPECT_TRUE(same_bits(fx, fy)) << what << " t " << t << " " << name << ": " << fx << " vs " << fy;
  }
  EXPECT_EQ(a.theta_final, b.theta_final) << what;
  EXPECT_EQ(a.completed_iterations, b.completed_iterations) << what;
}

// The options of the comparison: none at its default, so that every value must reach the run.
const CommonOptions kCommon{
    .step_size = 0.05, .iterations = 6, .batch_size = 2, .baseline = 0.1, .seed = 7, .threads = 2};

MethodValues registry_values(const std::string& name) {
  if (name == "mdnpg")
    return {
        {"momentum", 0.3}, {"preconditioner", "damped"}, {"damping", 0.05}, {"sampled-fisher", true}, {"clip", 5.0}};
  if (name == "mdpgt") return {{"momentum", 0.3}, {"clip", 5.0}};
  if (name == "exact-npg") return {{"preconditioner", "pinv"}, {"sampled-fisher", false}};
  if (name == "noisy-npg") return {{"noise-sigma", 0.2}, {"damping", 0.05}, {"sampled-fisher", true}};
  if (name == "entropy-pg") return {{"entropy-weight", 0.02}};
  if (name == "centralized-npg") return {{"damping", 0.05}};
  if (name == "srvr-npg") return {{"epoch-length", 3}, {"reference-batch", 4}, {"damping", 0.05}, {"clip", 5.0}};
  if (name == "ppo") return {{"ppo-epochs", 3}, {"ppo-trajectories", 4}, {"ppo-clip", 0.3}};
  if (name == "value-propagation")
    return {{"dual-step-size", 0.2},
            {"value-step-size", 0.05},
            {"entropy-weight", 0.02},
            {"dual-steps", 2},
            {"optimizer", "sgd"}};
  return {};
}

/// The direct run_* call equivalent to the registry's method `name` with kCommon and registry_values(name).
RunResult direct(const std::string& name, const AgentModels& m, const Communicator& comm, const std::vector<double>& th,
                 const RunControl& ctl) {
  const CommonOptions& c = kCommon;
  MdnpgOptions o;
  o.step_size = c.step_size;
  o.iterations = c.iterations;
  o.batch_size = c.batch_size;
  o.baseline = c.baseline;
  o.seed = c.seed;
  o.threads = c.threads;
  if (name == "mdnpg") {
    o.momentum = 0.3;
    o.preconditioner.damping = 0.05;
    o.sampled_fisher = true;
    o.importance.clip = 5.0;
    return run_mdnpg(m, comm, th, o, ctl);
  }
  if (name == "mdpgt") {
    o.momentum = 0.3;
    o.importance.clip = 5.0;
    o.preconditioner.kind = PreconditionerKind::Identity;
    return run_mdnpg(m, comm, th, o, ctl);
  }
  if (name == "exact-npg") {
    o.gradient = GradientSource::Exact;
    o.preconditioner.kind = PreconditionerKind::FisherPseudoInverse;
    return run_mdnpg(m, comm, th, o, ctl);
  }
  if (name == "exact-gt") {
    o.gradient = GradientSource::Exact;
    o.preconditioner.kind = PreconditionerKind::Identity;
    return run_mdnpg(m, comm, th, o, ctl);
  }
  if (name == "noisy-npg") {
    o.gradient = GradientSource::ExactPlusNoise;
    o.noise_sigma = 0.2;
    o.preconditioner.damping = 0.05;
    o.sampled_fisher = true;
    return run_mdnpg(m, comm, th, o, ctl);
  }
  if (name == "entropy-pg")
    return run_entropy_regularized_pg(m, comm, th,
                                      {.step_size = c.step_size,
                                       .entropy_weight = 0.02,
                                       .batch_size = c.batch_size,
                                       .iterations = c.iterations,
                                       .baseline = c.baseline,
                                       .seed = c.seed},
                                      ctl);
  if (name == "centralized-pg")
    return run_centralized_exact(
        m, th, {.method = CentralizedMethod::PolicyGradient, .step_size = c.step_size, .iterations = c.iterations},
        ctl);
  if (name == "centralized-npg") {
    CentralizedExactOptions co{.step_size = c.step_size, .iterations = c.iterations};
    co.preconditioner.damping = 0.05;
    return run_centralized_exact(m, th, co, ctl);
  }
  if (name == "srvr-npg") {
    SrvrNpgOptions so{.step_size = c.step_size,
                      .epoch_length = 3,
                      .reference_batch = 4,
                      .minibatch = c.batch_size,
                      .iterations = c.iterations,
                      .baseline = c.baseline};
    so.preconditioner.damping = 0.05;
    so.importance.clip = 5.0;
    so.seed = c.seed;
    return run_srvr_npg(m, th, so, ctl);
  }
  if (name == "ppo")
    return run_ppo_clip(m, th,
                        {.step_size = c.step_size,
                         .epochs = 3,
                         .num_trajectories = 4,
                         .clip = 0.3,
                         .iterations = c.iterations,
                         .seed = c.seed},
                        ctl);
  if (name == "value-propagation") {
    ValuePropagationOptions vo;
    vo.policy_step_size = c.step_size;
    vo.dual_step_size = 0.2;
    vo.value_step_size = 0.05;
    vo.entropy_weight = 0.02;
    vo.dual_steps = 2;
    vo.optimizer = ValuePropagationOptimizer::Sgd;
    vo.batch_size = c.batch_size;
    vo.iterations = c.iterations;
    vo.seed = c.seed;
    vo.threads = c.threads;
    return run_value_propagation(m, comm, th, vo, ctl);
  }
  ADD_FAILURE() << "no direct call for method " << name << " (add one to this test)";
  return {};
}

TEST(MethodRegistry, EveryMethodGivesTheRecordsOfItsDirectCall) {
  ASSERT_EQ(methods().size(), 11u);
  for (const auto& e : methods()) {
    const auto m = tiny_method_models(e.single_agent ? 1 : 3);
    const InProcessCommunicator comm(e.single_agent ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(1, 1))
                                                    : test::ring_W(3));
    const auto theta0 = initial_parameters(m);
    int calls = 0;
    RunControl ctl;
    ctl.on_iteration = [&](const IterationRecord&, const IterationState&) { ++calls; };
    const auto via = run_method(e.name, m, comm, theta0, kCommon, registry_values(e.name), ctl);
    EXPECT_EQ(calls, kCommon.iterations + 1) << e.name << ": the RunControl reaches the run";
    expect_same_records(via, direct(e.name, m, comm, theta0, {}), e.name);
    // Negative control: another seed (or, for the deterministic methods, another eta) changes the run.
    CommonOptions other = kCommon;
    const bool seeded = std::find(e.common.begin(), e.common.end(), "seed") != e.common.end() &&
                        e.name != "exact-npg" && e.name != "exact-gt";
    if (seeded)
      other.seed += 1;
    else
      other.step_size = 0.07;
    EXPECT_NE(run_method(e.name, m, comm, theta0, other, registry_values(e.name)).theta_final, via.theta_final)
        << e.name;
  }
}

TEST(MethodRegistry, ExactRecordsAtACadenceLeaveTheRunUnchanged) {
  // RunControl::exact_every: K = 3 and K = 0 against K = 1 for every method. The iterates and the
  // non-exact fields are bit-identical; the exact fields are those of K = 1 at t = 0, 3, 6, ...
  // and at T, NaN elsewhere (every t for K = 0).
  const auto exact_fields = [](const IterationRecord& r) {
    return std::vector<double>{r.value_at_mean, r.grad_norm2_avg, r.grad_norm2_at_mean, r.estimator_error,
                               r.mean_estimator_error};
  };
  for (const auto& e : methods()) {
    const auto m = tiny_method_models(e.single_agent ? 1 : 3);
    const InProcessCommunicator comm(e.single_agent ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(1, 1))
                                                    : test::ring_W(3));
    const auto theta0 = initial_parameters(m);
    const auto run_with = [&](int K) {
      RunControl ctl;
      ctl.exact_every = K;
      return run_method(e.name, m, comm, theta0, kCommon, registry_values(e.name), ctl);
    };
    const RunResult every = run_with(1);
    ASSERT_FALSE(every.status.diverged) << e.name;
    for (int K : {3, 0}) {
      SCOPED_TRACE(e.name + ", K = " + std::to_string(K));
      const RunResult r = run_with(K);
      ASSERT_FALSE(r.status.diverged);
      EXPECT_EQ(r.theta_final, every.theta_final);
      ASSERT_EQ(r.records.size(), every.records.size());
      for (std::size_t t = 0; t < r.records.size(); ++t) {
        const auto &x = r.records[t], &y = every.records[t];
        const bool want_exact = K > 0 && (x.t % K == 0 || x.t == kCommon.iterations);
        EXPECT_EQ(x.exact, want_exact) << "t " << x.t;
        const auto fx = exact_fields(x), fy = exact_fields(y);
        for (std::size_t k = 0; k < fx.size(); ++k) {
          if (want_exact)
            EXPECT_TRUE(same_bits(fx[k], fy[k])) << "t " << x.t << " field " << k;
          else
            EXPECT_TRUE(std::isnan(fx[k])) << "t " << x.t << " field " << k << " = " << fx[k];
        }
        for (const auto& [a, b] : {std::pair{x.consensus_error, y.consensus_error},
                                   {x.direction_norm2, y.direction_norm2},
                                   {x.step_norm2, y.step_norm2},
                                   {x.omega_mean, y.omega_mean}})
          EXPECT_TRUE(same_bits(a, b)) << "t " << x.t;
      }
    }
  }
}

TEST(MethodRegistry, OwnOptionValuesReachTheRun) {
  // Negative control of the comparison above: the same call with an option at another value
  // gives another run, so the registry does not drop the values.
  const auto m3 = tiny_method_models(3), m1 = tiny_method_models(1);
  const InProcessCommunicator ring(test::ring_W(3)), one(Eigen::MatrixXd::Identity(1, 1));
  for (const auto& [name, option, value] : {std::tuple{"mdnpg", "momentum", OptionValue(0.9)},
                                            {"mdnpg", "damping", OptionValue(0.5)},
                                            {"mdnpg", "sampled-fisher", OptionValue(false)},
                                            {"mdpgt", "momentum", OptionValue(0.9)},
                                            {"exact-npg", "preconditioner", OptionValue("damped")},
                                            {"noisy-npg", "noise-sigma", OptionValue(0.5)},
                                            {"entropy-pg", "entropy-weight", OptionValue(0.5)},
                                            {"centralized-npg", "damping", OptionValue(0.5)},
                                            {"srvr-npg", "epoch-length", OptionValue(2)},
                                            {"srvr-npg", "reference-batch", OptionValue(7)},
                                            {"ppo", "ppo-epochs", OptionValue(5)},
                                            {"ppo", "ppo-trajectories", OptionValue(2)},
                                            {"ppo", "ppo-clip", OptionValue(1e-6)},
                                            {"value-propagation", "dual-step-size", OptionValue(0.6)},
                                            {"value-propagation", "value-step-size", OptionValue(0.5)},
                                            {"value-propagation", "entropy-weight", OptionValue(0.3)},
                                            {"value-propagation", "dual-steps", OptionValue(4)},
                                            {"value-propagation", "optimizer", OptionValue("adam")}}) {
    const bool single = find_method(name).single_agent;
    const auto& m = single ? m1 : m3;
    const Communicator& comm = single ? static_cast<const Communicator&>(one) : ring;
    auto values = registry_values(name);
    const auto a = run_method(name, m, comm, initial_parameters(m), kCommon, values);
    values[option] = value;
    const auto b = run_method(name, m, comm, initial_parameters(m), kCommon, values);
    EXPECT_NE(a.theta_final, b.theta_final) << name << " --" << option;
  }
}

/// A value outside each option's constraint (every constrained option must have one here).
std::map<std::string, OptionValue> bad_values() {
  return {{"step-size", -1.0},
          {"iterations", -1},
          {"batch", 0},
          {"baseline", INFINITY},
          {"threads", 0},
          {"momentum", 1.5},
          {"preconditioner", "nosuch"},
          {"damping", -1.0},
          {"clip", -0.5},
          {"noise-sigma", -1.0},
          {"entropy-weight", -0.1},
          {"epoch-length", 0},
          {"reference-batch", 0},
          {"ppo-epochs", 0},
          {"ppo-trajectories", 0},
          {"ppo-clip", 1.5},
          {"dual-step-size", 0.0},
          {"value-step-size", -1.0},
          {"dual-steps", 0},
          {"optimizer", "nosuch"}};
}

CommonOptions with_common(const std::string& name, const OptionValue& v) {
  CommonOptions c;
  if (name == "step-size") c.step_size = std::get<double>(v);
  if (name == "iterations") c.iterations = std::get<int>(v);
  if (name == "batch") c.batch_size = std::get<int>(v);
  if (name == "baseline") c.baseline = std::get<double>(v);
  if (name == "threads") c.threads = std::get<int>(v);
  return c;
}

void expect_rejected(const std::function<void()>& f, const std::string& option, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << what << ": no InvalidInput for a bad " << option;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << what << ": " << e.what();
  }
}

TEST(MethodRegistry, EveryOptionIsValidatedNamingIt) {
  const auto bad = bad_values();
  for (const auto& spec : option_specs()) {
    const bool constrained = !spec.constraint.empty();
    ASSERT_EQ(constrained, bad.count(spec.name) == 1)
        << spec.name << ": a constrained option needs a bad value in this test";
    if (!constrained) continue;
    const auto& common = common_option_names();
    const bool is_common = std::find(common.begin(), common.end(), spec.name) != common.end();
    int checked = 0;
    for (const auto& e : methods()) {
      const bool has = is_common || std::find(e.options.begin(), e.options.end(), spec.name) != e.options.end();
      if (!has) continue;
      ++checked;
      const CommonOptions c = is_common ? with_common(spec.name, bad.at(spec.name)) : CommonOptions{};
      const MethodValues v = is_common ? MethodValues{} : MethodValues{{spec.name, bad.at(spec.name)}};
      expect_rejected([&] { configure_method(e.name, c, v); }, spec.name, e.name);
      // Negative control: the default passes.
      const MethodValues ok = is_common ? MethodValues{} : MethodValues{{spec.name, spec.default_value}};
      EXPECT_NO_THROW(configure_method(e.name, CommonOptions{}, ok)) << e.name << " " << spec.name;
    }
    EXPECT_GT(checked, 0) << spec.name << " is used by no method";
  }
  // NaN fails every numeric constraint.
  expect_rejected([] { validate(CommonOptions{.step_size = NAN}, "test"); }, "step-size", "NaN eta");
  expect_rejected([] { configure_method("mdnpg", {}, {{"momentum", NAN}}); }, "momentum", "NaN beta");
  expect_rejected([] { validate(CommonOptions{.threads = 257}, "test"); }, "threads", "257 threads");
  // ... and 256, the largest count allowed, passes (mutation b4df6a14, <= to <, survived without it).
  EXPECT_NO_THROW(validate(CommonOptions{.threads = 256}, "test"));
  // The direct calls validate with the same specs.
  expect_rejected([] { validate(MdnpgOptions{.momentum = 2}, 1); }, "momentum", "MdnpgOptions");
  expect_rejected([] { validate(PpoOptions{.num_trajectories = 0}); }, "ppo-trajectories", "PpoOptions");
  expect_rejected([] { validate(SrvrNpgOptions{.reference_batch = 0}); }, "reference-batch", "SrvrNpgOptions");
  expect_rejected([] { validate(SrvrNpgOptions{.minibatch = 0}); }, "batch", "SrvrNpgOptions");
}

TEST(MethodRegistry, UnknownNamesAndWrongTypesAreRejectedWithTheList) {
  try {
    find_method("nosuch");
    ADD_FAILURE() << "no InvalidInput for an unknown method";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.value(), "nosuch");
    for (const auto& n : method_names())
      EXPECT_NE(e.constraint().find(n), std::string::npos) << n << " missing: " << e.what();
  }
  EXPECT_THROW(configure_method("nosuch", {}), InvalidInput);
  // An option the method does not have: the message lists the method's options.
  try {
    configure_method("ppo", {}, {{"momentum", 0.5}});
    ADD_FAILURE() << "no InvalidInput for an option of another method";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.value(), "momentum");
    for (const auto& o : find_method("ppo").options) EXPECT_NE(e.constraint().find(o), std::string::npos) << e.what();
  }
  EXPECT_THROW(configure_method("exact-gt", {}, {{"momentum", 0.5}}), InvalidInput);
  // Values of the wrong type name the option; an integer is taken for a real.
  expect_rejected(
      [] {
        configure_method("srvr-npg", {}, {{"epoch-length", 2.5}});
      },
      "epoch-length", "real for an integer");
  expect_rejected(
      [] {
        configure_method("mdnpg", {}, {{"sampled-fisher", 1}});
      },
      "sampled-fisher", "integer for a flag");
  expect_rejected(
      [] {
        configure_method("mdnpg", {}, {{"preconditioner", 1.0}});
      },
      "preconditioner", "real for a choice");
  EXPECT_EQ(std::get<double>(configure_method("mdnpg", {}, {{"momentum", 1}}).values().at("momentum")), 1.0);
  EXPECT_THROW(option_spec("nosuch"), InvalidInput);
  // select_options keeps a method's own options and refuses a name the registry does not know.
  const auto sel = select_options(find_method("mdpgt"), {{"momentum", 0.5}, {"damping", 0.05}, {"ppo-clip", 0.1}});
  EXPECT_EQ(sel, (MethodValues{{"momentum", 0.5}}));
  expect_rejected([] { select_options(find_method("mdpgt"), {{"momentun", 0.5}}); }, "momentun", "a misspelt option");
}

TEST(MethodRegistry, EntriesAreConsistentAndDefaultsAreTheImplementations) {
  std::set<std::string> names, spec_names;
  for (const auto& s : option_specs()) EXPECT_TRUE(spec_names.insert(s.name).second) << "option " << s.name << " twice";
  const auto& common = common_option_names();
  for (const auto& e : methods()) {
    EXPECT_TRUE(names.insert(e.name).second) << "method " << e.name << " twice";
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_TRUE(e.prepare) << e.name;
    for (const auto& c : e.common)
      EXPECT_NE(std::find(common.begin(), common.end(), c), common.end()) << e.name << " " << c;
    for (const auto& o : e.options) {
      EXPECT_EQ(spec_names.count(o), 1u) << e.name << " " << o;
      EXPECT_EQ(std::find(common.begin(), common.end(), o), common.end()) << e.name << ": " << o << " is common";
    }
    // Configured with nothing given, every option has its spec's default.
    const auto c = configure_method(e.name, e.defaults);
    EXPECT_EQ(c.values().size(), e.options.size()) << e.name;
    for (const auto& o : e.options) EXPECT_EQ(c.values().at(o), option_spec(o).default_value) << e.name << " " << o;
  }
  EXPECT_EQ(method_names(),
            (std::vector<std::string>{"mdnpg", "mdpgt", "exact-npg", "exact-gt", "noisy-npg", "entropy-pg",
                                      "centralized-pg", "centralized-npg", "srvr-npg", "ppo", "value-propagation"}));
  // The defaults are the implementations' own (the outputs of mdnpg run and the experiments rest on them).
  const CommonOptions c;
  const MdnpgOptions m;
  EXPECT_EQ(c.step_size, m.step_size);
  EXPECT_EQ(c.iterations, m.iterations);
  EXPECT_EQ(c.batch_size, m.batch_size);
  EXPECT_EQ(c.baseline, m.baseline);
  EXPECT_EQ(c.seed, m.seed);
  EXPECT_EQ(c.threads, m.threads);
  EXPECT_EQ(find_method("ppo").defaults.step_size, PpoOptions{}.step_size);
  EXPECT_EQ(find_method("ppo").defaults.step_size, 0.01);
  EXPECT_EQ(std::get<double>(option_spec("momentum").default_value), 0.2);
  EXPECT_EQ(std::get<double>(option_spec("damping").default_value), 0.1);
  EXPECT_EQ(std::get<double>(option_spec("entropy-weight").default_value), EntropyPgOptions{}.entropy_weight);
  EXPECT_EQ(std::get<int>(option_spec("epoch-length").default_value), 10);
  EXPECT_EQ(std::get<int>(option_spec("ppo-trajectories").default_value), 8);
  // The common options a method does not use are its defaults in the configured call.
  const auto ppo = configure_method("ppo", CommonOptions{.batch_size = 4, .baseline = 0.5, .threads = 3});
  EXPECT_EQ(ppo.common().batch_size, 1);
  EXPECT_EQ(ppo.common().baseline, 0.0);
  EXPECT_EQ(ppo.common().threads, 1);
  EXPECT_TRUE(find_method("mdnpg").exact_detail);
  EXPECT_FALSE(find_method("ppo").exact_detail);
  EXPECT_TRUE(find_method("centralized-npg").centralized);
}

TEST(MethodRegistry, SingleAgentMethodsRefuseSeveralAgents) {
  const auto m = tiny_method_models(2);
  const InProcessCommunicator comm(Eigen::MatrixXd::Constant(2, 2, 0.5));
  for (const auto& e : methods()) {
    if (e.single_agent) {
      EXPECT_THROW(run_method(e.name, m, comm, initial_parameters(m), e.defaults), InvalidInput) << e.name;
    }
  }
}

TEST(MethodRegistry, ValuePropagationNeedsAPositiveEntropyWeight) {
  // The shared spec admits lambda = 0 (entropy-pg without the regularizer); value propagation's
  // policy step is 2 lambda rho psi, so its entry refuses it, naming the option.
  expect_rejected(
      [] {
        configure_method("value-propagation", {}, {{"entropy-weight", 0.0}});
      },
      "entropy-weight", "value propagation with lambda = 0");
  EXPECT_NO_THROW(configure_method("value-propagation", {}, {{"entropy-weight", 1e-3}}));
  // Its policy step is the common step size, with its own default.
  EXPECT_EQ(find_method("value-propagation").defaults.step_size, ValuePropagationOptions{}.policy_step_size);
}

}  // namespace
}  // namespace mdnpg::core

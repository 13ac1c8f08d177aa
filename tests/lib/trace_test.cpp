// Traces: round trip at both levels, an interrupted run reads as complete up to a marked
// iteration, a corrupted block is rejected.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>

#include "mdnpg/core/trace.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/models.hpp"

namespace mdnpg::core {
namespace {

struct Run {
  std::string path;
  RunResult res;
  std::vector<IterationState> states;
};

Run run_with_trace(TraceLevel level, const std::string& name, bool finish = true) {
  AgentModels m;
  for (int i = 0; i < 3; ++i)
    m.mdps.push_back(test::random_tiny_mdp(7 + static_cast<std::uint64_t>(i), {.S = 3, .A = 2, .H = 4}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  Eigen::MatrixXd W = Eigen::MatrixXd::Constant(3, 3, 1.0 / 3);
  Run r;
  // The process id keeps two suites running at once (a mutation run beside a build) apart.
  r.path = (std::filesystem::temp_directory_path() / ("mdnpg-trace-test-" + name + "-" + std::to_string(::getpid())))
               .string();
  TraceWriter w(r.path, {{"test", name}}, level, 6, 3, 4, 2);
  RunControl ctl;
  ctl.on_iteration = [&](const IterationRecord& rec, const IterationState& st) {
    w.append(rec, &st);
    r.states.push_back(st);
  };
  ctl.exact_detail = level == TraceLevel::Exact;
  MdnpgOptions o;
  o.iterations = 8;
  o.seed = 5;
  o.batch_size = 2;
  r.res = run_mdnpg(m, InProcessCommunicator(W), initial_parameters(m), o, ctl);
  if (finish) w.finish();
  return r;
}

TEST(TraceTest, RoundTripAtBothLevels) {
  for (auto level : {TraceLevel::Summary, TraceLevel::Full, TraceLevel::Exact}) {
    const auto r = run_with_trace(level, "level" + std::to_string(static_cast<int>(level)) + ".trace");
    const auto t = read_trace(r.path);
    EXPECT_TRUE(t.complete);
    EXPECT_EQ(t.last_iteration, 8);
    ASSERT_EQ(t.rows.size(), 9u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) EXPECT_EQ(t.rows[k], trace_values(r.res.records[k]));  // bit-exact
    if (level != TraceLevel::Summary) {
      ASSERT_EQ(t.states.size(), 9u);
      EXPECT_EQ(t.states[4].theta, r.states[4].theta);
      EXPECT_EQ(t.states[4].y, r.states[4].y);
      ASSERT_EQ(t.states[4].trajectories.size(), 3u);
      EXPECT_EQ(t.states[4].trajectories[2].states, r.states[4].trajectories[2].states);
      EXPECT_EQ(t.states[4].trajectories[2].rewards, r.states[4].trajectories[2].rewards);
      EXPECT_EQ(t.states[4].omega, r.states[4].omega);
      ASSERT_EQ(t.states[0].initial_batch.size(), 3u);  // the whole initial minibatch, B = 2 per agent
      ASSERT_EQ(t.states[0].initial_batch[1].size(), 2u);
      EXPECT_EQ(t.states[0].initial_batch[1][1].actions, r.states[0].initial_batch[1][1].actions);
      EXPECT_EQ(t.states[0].trajectories[1].states, r.states[0].initial_batch[1][0].states);
    }
    if (level == TraceLevel::Exact) {
      EXPECT_EQ(t.states[4].exact.agent, r.states[4].exact.agent);
      EXPECT_EQ(t.states[4].exact.grad_at_mean, r.states[4].exact.grad_at_mean);
      EXPECT_EQ(t.states[4].exact.expected_next_tracking_error, r.states[4].exact.expected_next_tracking_error);
      EXPECT_GT(t.states[4].exact.agent(0, 2), 0.0);  // Var(g) > 0
    }
    EXPECT_NE(trace_to_csv(t).find("consensus_error"), std::string::npos);
    std::filesystem::remove(r.path);
  }
}

TEST(TraceTest, InterruptedRunIsCompleteUpToAMarkedIteration) {
  const auto r = run_with_trace(TraceLevel::Summary, "cut.trace");
  const auto size = std::filesystem::file_size(r.path);
  // Cut inside the 6th block and drop the end marker: iterations 0..4 survive.
  const std::size_t block = 12 + trace_columns().size() * 8 + 8;
  const std::size_t header = size - 9 * block - 12;
  std::filesystem::resize_file(r.path, header + 5 * block + block / 2);
  const auto t = read_trace(r.path);
  EXPECT_FALSE(t.complete);
  EXPECT_EQ(t.last_iteration, 4);
  EXPECT_NE(trace_to_csv(t).find("INCOMPLETE"), std::string::npos);
  std::filesystem::remove(r.path);
}

/// Crash safety: the trace of a run cut at every byte (as a kill at any point of the writing
/// leaves it) reads back, never throws past the header, and is complete up to the last whole
/// block; only the whole file reads as complete, with the run's status. Both levels.
TEST(TraceTest, CutAtAnyByteReadsBackUpToTheLastWholeBlock) {
  for (const auto level : {TraceLevel::Summary, TraceLevel::Full}) {
    const auto r = run_with_trace(level, "every-cut.trace");
    std::ifstream f(r.path, std::ios::binary);
    const std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::uint32_t header_len;
    std::memcpy(&header_len, all.data() + 8, 4);
    const std::size_t header_end = 12 + header_len;
    // The block starts, from the ITER markers the writer put after the header.
    std::vector<std::size_t> block_end;
    for (std::size_t pos = all.find("ITER", header_end); pos != std::string::npos; pos = all.find("ITER", pos + 1)) {
      std::uint64_t plen;
      std::memcpy(&plen, all.data() + pos + 4, 8);
      if (pos + 12 + plen + 8 <= all.size()) block_end.push_back(pos + 12 + plen + 8);
      pos += 12 + plen + 7;
    }
    ASSERT_EQ(block_end.size(), 9u);  // t = 0..8
    const auto cut_path = r.path + ".cut";
    for (std::size_t len = 0; len <= all.size(); ++len) {
      {
        std::ofstream o(cut_path, std::ios::binary | std::ios::trunc);
        o.write(all.data(), static_cast<std::streamsize>(len));
      }
      if (len < header_end) {
        EXPECT_THROW(read_trace(cut_path), InvalidInput) << "cut at " << len;  // no header: exit 2
        continue;
      }
      Trace t;
      ASSERT_NO_THROW(t = read_trace(cut_path)) << "cut at " << len;
      const auto whole = std::count_if(block_end.begin(), block_end.end(), [&](std::size_t e) { return e <= len; });
      ASSERT_EQ(static_cast<long>(t.rows.size()), whole) << "cut at " << len;
      EXPECT_EQ(t.last_iteration, whole - 1) << "cut at " << len;
      EXPECT_EQ(t.complete, len == all.size()) << "cut at " << len;
    }
    std::filesystem::remove(cut_path);
    std::filesystem::remove(r.path);
  }
}

/// A diverged run's status is kept by the trace (the STAT block) and read back; a trace without
/// a status block (an older writer) reads as completed.
TEST(TraceTest, StatusRoundTrip) {
  const auto path =
      (std::filesystem::temp_directory_path() / ("mdnpg-trace-test-status-" + std::to_string(::getpid()))).string();
  {
    TraceWriter w(path, {{"test", "status"}}, TraceLevel::Summary, 6, 3);
    w.finish(RunStatus{true, 3, 1, 4, "d^t (direction)", std::numeric_limits<double>::infinity()});
  }
  const auto t = read_trace(path);
  EXPECT_TRUE(t.complete);
  EXPECT_TRUE(t.status.diverged);
  EXPECT_EQ(t.status.text(), "diverged at t = 3: agent 1, d^t (direction)[4] = inf");
  EXPECT_NE(trace_to_csv(t).find("# status: diverged at t = 3"), std::string::npos);
  {
    TraceWriter w(path, {{"test", "status"}}, TraceLevel::Summary, 6, 3);
    w.finish();
  }
  EXPECT_FALSE(read_trace(path).status.diverged);  // negative control
  std::filesystem::remove(path);
}

TEST(TraceTest, CorruptedBlockIsRejected) {
  const auto r = run_with_trace(TraceLevel::Summary, "bad.trace");
  {
    std::fstream f(r.path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-40, std::ios::end);  // inside the last block's payload
    f.put('\x7f');
  }
  EXPECT_THROW(read_trace(r.path), InvalidInput);
  std::filesystem::remove(r.path);
  EXPECT_THROW(read_trace("/nonexistent/x.trace"), InvalidInput);
}

// The reader refuses a header whose iteration blocks would exceed 2^50 bytes (they could not be
// addressed, and the size arithmetic would overflow): at d = n = 1, H = (2^22 - 1)/3, B = 2^25 a
// full-level block is 2^47 + 15 doubles plus the 64 of the header's allowance, just over 2^47
// doubles: refused, naming the sizes; at B = 2^25 - 1 it is 2^22 doubles below and accepted (an
// empty trace). Mutation 5cd60d1d (the allowance's sign) survived every other test.
TEST(TraceTest, HeaderSizesAtTheAddressableLimitAreRefusedJustAboveIt) {
  // The writer's own header (it writes nothing else until an iteration is appended).
  auto header_only = [](int B) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("mdnpg-trace-test-limit-" + std::to_string(B) + "-" + std::to_string(::getpid())))
                                 .string();
    { TraceWriter w(path, nlohmann::json::object(), TraceLevel::Full, 1, 1, 1398101, B); }
    return path;
  };
  const auto huge = header_only(1 << 25);
  try {
    read_trace(huge);
    ADD_FAILURE() << "a header of 2^50 + 632 bytes per block was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("iteration blocks of at most 2^50 bytes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("d, n, H, B = 1, 1, 1398101, 33554432"), std::string::npos) << e.what();
  }
  std::filesystem::remove(huge);
  const auto large = header_only((1 << 25) - 1);
  const auto t = read_trace(large);
  std::filesystem::remove(large);
  EXPECT_EQ(t.B, (1 << 25) - 1);
  EXPECT_TRUE(t.rows.empty());
}

}  // namespace
}  // namespace mdnpg::core

#include "mdnpg/core/trace.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/json_input.hpp"
#include "mdnpg/tabular/model_io.hpp"

namespace mdnpg::core {
namespace {
constexpr char kMagic[8] = {'M', 'D', 'N', 'P', 'G', 'T', 'R', '1'};

std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}
template <class X>
void put(std::string& buf, const X& x) {
  buf.append(reinterpret_cast<const char*>(&x), sizeof(X));
}
void put_matrix(std::string& buf, const Eigen::MatrixXd& M) {
  buf.append(reinterpret_cast<const char*>(M.data()), static_cast<std::size_t>(M.size()) * sizeof(double));
}

/// A header size: an integer >= lo and < 2^31.
int header_int(const nlohmann::json& h, const char* key, int lo, const std::string& path) {
  const auto& v = h.at(key);
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > std::numeric_limits<int>::max())
    throw InvalidInput(path, "trace header", key, v.dump().substr(0, 40),
                       "an integer in [" + std::to_string(lo) + ", 2^31)");
  return v.get<int>();
}

/// An iteration, state or action stored as a double: a whole number in [0, 2^31).
int index_entry(double x, const std::string& path, std::size_t pos) {
  if (!(x >= 0 && x < 2147483648.0) || x != std::floor(x))
    throw InvalidInput(path, "trace block", "[byte " + std::to_string(pos) + "]", format_value(x),
                       "an iteration, state or action index (a whole number >= 0)");
  return static_cast<int>(x);
}
}  // namespace

const std::vector<std::string>& trace_columns() {
  static const std::vector<std::string> c{"t",
                                          "value_at_mean",
                                          "grad_norm2_avg",
                                          "grad_norm2_at_mean",
                                          "consensus_error",
                                          "tracking_error",
                                          "direction_norm2",
                                          "mean_direction_norm2",
                                          "estimator_error",
                                          "mean_estimator_error",
                                          "step_norm2",
                                          "tracker_identity_residual",
                                          "mean_update_identity_residual",
                                          "omega_mean"};
  return c;
}

std::vector<double> trace_values(const IterationRecord& r) {
  return {static_cast<double>(r.t),
          r.value_at_mean,
          r.grad_norm2_avg,
          r.grad_norm2_at_mean,
          r.consensus_error,
          r.tracking_error,
          r.direction_norm2,
          r.mean_direction_norm2,
          r.estimator_error,
          r.mean_estimator_error,
          r.step_norm2,
          r.tracker_identity_residual,
          r.mean_update_identity_residual,
          r.omega_mean};
}

TraceWriter::TraceWriter(const std::string& path, const nlohmann::json& config, TraceLevel level, int d, int n, int H,
                         int B)
    : f_(path, std::ios::binary | std::ios::trunc),
      path_(path),
      level_(level),
      d_(d),
      n_(n),
      H_(H),
      B_(std::max(1, B)) {
  if (!f_) throw InvalidInput(path, "trace file", "", "cannot be created", "a writable path");
  const std::uint32_t one = 1;
  const bool little = *reinterpret_cast<const unsigned char*>(&one) == 1;
  const nlohmann::json h = {{"config", config},
                            {"columns", trace_columns()},
                            {"level", level == TraceLevel::Exact  ? "exact"
                                      : level == TraceLevel::Full ? "full"
                                                                  : "summary"},
                            {"d", d},
                            {"n", n},
                            {"H", H},
                            {"B", std::max(1, B)},
                            {"byte_order", little ? "little" : "big"}};
  const std::string hs = h.dump();
  f_.write(kMagic, 8);
  const auto len = static_cast<std::uint32_t>(hs.size());
  f_.write(reinterpret_cast<const char*>(&len), 4);
  f_.write(hs.data(), static_cast<std::streamsize>(hs.size()));
  f_.flush();
}

void TraceWriter::append(const IterationRecord& r, const IterationState* state) {
  std::string payload;
  for (double x : trace_values(r)) put(payload, x);
  if (level_ != TraceLevel::Summary) {
    if (!state || state->theta.rows() != d_ || state->theta.cols() != n_)
      throw InvalidInput(path_, "trace state", "", "missing or of the wrong size", "d x n matrices at level full");
    put_matrix(payload, state->theta);
    put_matrix(payload, state->v);
    put_matrix(payload, state->y);
    put_matrix(payload, state->d);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto put_tau = [&](const Trajectory* tau) {
      const bool has = tau && static_cast<int>(tau->actions.size()) == H_;
      for (int h = 0; h <= H_; ++h)
        put(payload, has ? static_cast<double>(tau->states[static_cast<std::size_t>(h)]) : nan);
      for (int h = 0; h < H_; ++h)
        put(payload, has ? static_cast<double>(tau->actions[static_cast<std::size_t>(h)]) : nan);
      for (int h = 0; h < H_; ++h) put(payload, has ? tau->rewards[static_cast<std::size_t>(h)] : nan);
    };
    const int per = blocks_ == 0 ? B_ : 1;  // the t = 0 block carries the whole initial minibatch
    for (int i = 0; i < n_; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      put(payload, ui < state->omega.size() ? state->omega[ui] : nan);
      for (int b = 0; b < per; ++b) {
        const Trajectory* tau = nullptr;
        if (per > 1) {
          if (ui < state->initial_batch.size() && static_cast<std::size_t>(b) < state->initial_batch[ui].size())
            tau = &state->initial_batch[ui][static_cast<std::size_t>(b)];
        } else if (ui < state->trajectories.size()) {
          tau = &state->trajectories[ui];
        }
        put_tau(tau);
      }
    }
  }
  if (level_ == TraceLevel::Exact) {
    const auto& e = state->exact;
    if (e.grad_local.rows() != d_ || e.grad_global.cols() != n_ || e.agent.rows() != n_)
      throw InvalidInput(path_, "trace exact detail", "", "missing", "RunControl::exact_detail at level exact");
    put_matrix(payload, e.grad_local);
    put_matrix(payload, e.grad_global);
    put_matrix(payload, e.grad_at_mean);
    put_matrix(payload, e.agent);
    put(payload, e.value_at_mean_next);
    put(payload, e.expected_next_tracking_error);
  }
  std::string block("ITER");
  put(block, static_cast<std::uint64_t>(payload.size()));
  block += payload;
  put(block, fnv1a(payload.data(), payload.size()));
  f_.write(block.data(), static_cast<std::streamsize>(block.size()));
  f_.flush();  // an interrupted run keeps every finished iteration
  ++blocks_;
  if (!f_) throw InvalidInput(path_, "trace file", "", "write failed", "writable to the end (disk full?)");
}

void TraceWriter::finish(const RunStatus& status) {
  const std::string js = status_json(status).dump();
  const auto len = static_cast<std::uint32_t>(js.size());
  const std::uint64_t sum = fnv1a(js.data(), js.size());
  f_.write("STAT", 4);
  f_.write(reinterpret_cast<const char*>(&len), 4);
  f_.write(js.data(), static_cast<std::streamsize>(js.size()));
  f_.write(reinterpret_cast<const char*>(&sum), 8);
  f_.write("DONE", 4);
  f_.write(reinterpret_cast<const char*>(&blocks_), 8);
  f_.flush();
  f_.close();
}

namespace {
/// The header of a trace into t (config, level, d, n, H, B); returns its length in bytes.
std::size_t read_header(const std::string& all, const std::string& path, Trace& t) {
  std::uint32_t len;
  std::memcpy(&len, all.data() + 8, 4);
  if (12 + static_cast<std::size_t>(len) > all.size())
    throw InvalidInput(path, "trace header", "[byte 8]", "length " + std::to_string(len), "within the file");
  nlohmann::json h;
  try {
    h = parse_json_limited(all.substr(12, len), path);
    t.config = h.at("config");
    const auto lv = h.at("level").get<std::string>();
    t.level = lv == "exact" ? TraceLevel::Exact : lv == "full" ? TraceLevel::Full : TraceLevel::Summary;
    t.d = header_int(h, "d", 1, path);
    t.n = header_int(h, "n", 1, path);
    t.H = header_int(h, "H", 0, path);
    t.B = header_int(h, "B", 1, path);
    // The block sizes below are products of d, n, H and B: sizes whose blocks could not be
    // addressed (over 2^50 bytes) cannot be a trace and would overflow that arithmetic.
    const double block_doubles = (4.0 * t.d * t.n + t.n * (1.0 + t.B * (3.0 * t.H + 1))) + 2.0 * t.d * t.n + t.d +
                                 static_cast<double>(t.n) * kAgentDetailColumns + 64;
    if (block_doubles * 8 > 0x1p50)
      throw InvalidInput(path, "trace header", "",
                         "d, n, H, B = " + std::to_string(t.d) + ", " + std::to_string(t.n) + ", " +
                             std::to_string(t.H) + ", " + std::to_string(t.B),
                         "iteration blocks of at most 2^50 bytes");
    if (h.at("columns").get<std::vector<std::string>>() != trace_columns())
      throw InvalidInput(path, "trace header", "", "columns", "the columns of this mdnpg version");
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(path, std::string("trace header is not valid (") + e.what() + ")");
  }
  return len;
}
}  // namespace

Trace read_trace(const std::string& path) { return parse_trace(tabular::read_text_file(path), path); }

Trace parse_trace(const std::string& all, const std::string& path) {
  if (all.size() < 12 || std::memcmp(all.data(), kMagic, 8) != 0)
    throw InvalidInput(path, "trace header", "[byte 0]", "not MDNPGTR1", "an mdnpg trace file");
  Trace t;
  const std::size_t len = read_header(all, path, t);
  const std::size_t ncol = trace_columns().size();
  const std::size_t mat = static_cast<std::size_t>(t.d) * static_cast<std::size_t>(t.n);
  const std::size_t tau_len = 3 * static_cast<std::size_t>(t.H) + 1;  // states, actions, rewards
  const auto full_len = [&](int per) {
    return 4 * mat + static_cast<std::size_t>(t.n) * (1 + static_cast<std::size_t>(per) * tau_len);
  };
  const std::size_t exact_len =
      2 * mat + static_cast<std::size_t>(t.d) + static_cast<std::size_t>(t.n) * kAgentDetailColumns + 2;
  const auto expected = [&](int per) {
    return (ncol + (t.level != TraceLevel::Summary ? full_len(per) : 0) +
            (t.level == TraceLevel::Exact ? exact_len : 0)) *
           sizeof(double);
  };
  std::size_t pos = 12 + len;
  while (pos < all.size()) {
    if (all.size() - pos >= 8 && all.compare(pos, 4, "STAT") == 0) {
      std::uint32_t slen;
      std::memcpy(&slen, all.data() + pos + 4, 4);
      if (all.size() - pos - 8 < static_cast<std::size_t>(slen) + 8) break;  // cut inside the status: interrupted
      const char* p = all.data() + pos + 8;
      std::uint64_t sum;
      std::memcpy(&sum, p + slen, 8);
      if (sum != fnv1a(p, slen))
        throw InvalidInput(path, "trace status", "[byte " + std::to_string(pos) + "]", "checksum mismatch",
                           "an intact block (the file is corrupted)");
      try {
        t.status = status_from_json(parse_json_limited(std::string(p, slen), path), path);
      } catch (const nlohmann::json::exception& e) {
        throw InvalidInput(path, "trace status", "[byte " + std::to_string(pos) + "]", e.what(), "a status JSON");
      }
      pos += 8 + static_cast<std::size_t>(slen) + 8;
      continue;
    }
    if (all.size() - pos >= 12 && all.compare(pos, 4, "DONE") == 0) {
      std::uint64_t count;
      std::memcpy(&count, all.data() + pos + 4, 8);
      if (count != t.rows.size() || pos + 12 != all.size())
        throw InvalidInput(
            path, "trace end marker", "[byte " + std::to_string(pos) + "]", std::to_string(count) + " blocks",
            "the number of iteration blocks read (" + std::to_string(t.rows.size()) + ") at the end of the file");
      t.complete = true;
      break;
    }
    const int per = t.rows.empty() ? t.B : 1;
    const std::size_t expect = expected(per);
    if (all.size() - pos < 12 + expect + 8) break;  // cut inside the last block: an interrupted run
    if (all.compare(pos, 4, "ITER") != 0)
      throw InvalidInput(path, "trace block", "[byte " + std::to_string(pos) + "]", "no ITER marker",
                         "an iteration block");
    std::uint64_t plen, sum;
    std::memcpy(&plen, all.data() + pos + 4, 8);
    if (plen != expect)
      throw InvalidInput(path, "trace block", "[byte " + std::to_string(pos) + "]", "payload " + std::to_string(plen),
                         "payload of " + std::to_string(expect) + " bytes");
    const char* p = all.data() + pos + 12;
    std::memcpy(&sum, p + plen, 8);
    if (sum != fnv1a(p, plen))
      throw InvalidInput(path, "trace block", "[byte " + std::to_string(pos) + "]", "checksum mismatch",
                         "an intact block (the file is corrupted)");
    std::vector<double> row(ncol);
    std::memcpy(row.data(), p, ncol * sizeof(double));
    if (t.level != TraceLevel::Summary) {
      IterationState st;
      st.t = index_entry(row[0], path, pos);
      const char* m = p + ncol * sizeof(double);
      const auto take = [&m](Eigen::MatrixXd& M, Eigen::Index r, Eigen::Index c) {
        M.resize(r, c);
        std::memcpy(M.data(), m, static_cast<std::size_t>(r * c) * sizeof(double));
        m += static_cast<std::size_t>(r * c) * sizeof(double);
      };
      for (Eigen::MatrixXd* M : {&st.theta, &st.v, &st.y, &st.d}) take(*M, t.d, t.n);
      Eigen::MatrixXd agents;
      take(agents, static_cast<Eigen::Index>(1 + static_cast<std::size_t>(per) * tau_len), t.n);
      if (per > 1) st.initial_batch.resize(static_cast<std::size_t>(t.n));
      for (int i = 0; i < t.n; ++i) {
        st.omega.push_back(agents(0, i));
        for (int b = 0; b < per; ++b) {
          const Eigen::Index o0 = 1 + static_cast<Eigen::Index>(static_cast<std::size_t>(b) * tau_len);
          if (std::isnan(agents(o0, i))) continue;
          Trajectory tau;
          for (int hh = 0; hh <= t.H; ++hh) tau.states.push_back(index_entry(agents(o0 + hh, i), path, pos));
          for (int hh = 0; hh < t.H; ++hh) tau.actions.push_back(index_entry(agents(o0 + 1 + t.H + hh, i), path, pos));
          for (int hh = 0; hh < t.H; ++hh) tau.rewards.push_back(agents(o0 + 1 + 2 * t.H + hh, i));
          if (b == 0) st.trajectories.push_back(tau);
          if (per > 1) st.initial_batch[static_cast<std::size_t>(i)].push_back(std::move(tau));
        }
      }
      if (t.level == TraceLevel::Exact) {
        take(st.exact.grad_local, t.d, t.n);
        take(st.exact.grad_global, t.d, t.n);
        {
          Eigen::MatrixXd g;
          take(g, t.d, 1);
          st.exact.grad_at_mean = g.col(0);
        }
        take(st.exact.agent, t.n, kAgentDetailColumns);
        std::memcpy(&st.exact.value_at_mean_next, m, 8);
        std::memcpy(&st.exact.expected_next_tracking_error, m + 8, 8);
      }
      t.states.push_back(std::move(st));
    }
    t.rows.push_back(std::move(row));
    pos += 12 + plen + 8;
  }
  t.last_iteration = t.rows.empty() ? -1 : index_entry(t.rows.back()[0], path, pos);
  return t;
}

std::string trace_to_csv(const Trace& t) {
  std::string s =
      "# " + t.config.dump() +
      (t.complete ? "" : " (INCOMPLETE: interrupted after iteration " + std::to_string(t.last_iteration) + ")") + "\n";
  if (t.status.diverged) s += "# status: " + t.status.text() + "\n";
  const auto& cols = trace_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) s += (i ? "," : "") + cols[i];
  s += "\n";
  char buf[64];
  for (const auto& r : t.rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.17g", r[i]);
      s += (i ? "," : "");
      s += buf;
    }
    s += "\n";
  }
  return s;
}

namespace {
nlohmann::json columns_json(const Eigen::MatrixXd& M) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    j.push_back(std::vector<double>(M.col(c).data(), M.col(c).data() + M.rows()));
  return j;
}
nlohmann::json trajectory_json(const Trajectory& tau) {
  return {{"states", tau.states}, {"actions", tau.actions}, {"rewards", tau.rewards}};
}
}  // namespace

std::string trace_to_json(const Trace& t) {
  nlohmann::json j = {{"config", t.config},
                      {"complete", t.complete},
                      {"status", status_json(t.status)},
                      {"last_iteration", t.last_iteration},
                      {"level", t.level == TraceLevel::Exact  ? "exact"
                                : t.level == TraceLevel::Full ? "full"
                                                              : "summary"},
                      {"d", t.d},
                      {"n", t.n},
                      {"H", t.H},
                      {"B", t.B},
                      {"columns", trace_columns()},
                      {"rows", t.rows}};
  if (t.level != TraceLevel::Summary) {
    nlohmann::json states = nlohmann::json::array();
    for (const auto& st : t.states) {
      nlohmann::json s = {{"t", st.t},
                          {"theta", columns_json(st.theta)},
                          {"v", columns_json(st.v)},
                          {"y", columns_json(st.y)},
                          {"d", columns_json(st.d)},
                          {"omega", st.omega},
                          {"trajectories", nlohmann::json::array()}};
      for (const auto& tau : st.trajectories) s["trajectories"].push_back(trajectory_json(tau));
      if (!st.initial_batch.empty()) {
        s["initial_batch"] = nlohmann::json::array();
        for (const auto& agent : st.initial_batch) {
          nlohmann::json a = nlohmann::json::array();
          for (const auto& tau : agent) a.push_back(trajectory_json(tau));
          s["initial_batch"].push_back(a);
        }
      }
      if (t.level == TraceLevel::Exact) {
        const auto& e = st.exact;
        s["exact"] = {
            {"grad_local", columns_json(e.grad_local)},
            {"grad_global", columns_json(e.grad_global)},
            {"grad_at_mean", std::vector<double>(e.grad_at_mean.data(), e.grad_at_mean.data() + e.grad_at_mean.size())},
            {"agent_columns",
             {"lambda_min_F", "lambda_max_F", "var_g", "var_omega", "trace_cov_v_next", "expected_increment2",
              "expected_error2"}},
            {"agent", columns_json(e.agent.transpose())},
            {"value_at_mean_next", e.value_at_mean_next},
            {"expected_next_tracking_error", e.expected_next_tracking_error}};
      }
      states.push_back(std::move(s));
    }
    j["states"] = std::move(states);
  }
  return j.dump() + "\n";
}

}  // namespace mdnpg::core

#include "mdnpg/tabular/model_io.hpp"
#include "mdnpg/tabular/json_input.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mdnpg/tabular/detail/index.hpp"
#include "mdnpg/tabular/error.hpp"

namespace mdnpg::tabular {
using json = nlohmann::json;
namespace {
using detail::uz;

json parse_json(const std::string& text, const std::string& source) {
  try {
    return parse_json_limited(text, source);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based byte offset; give the line and column too.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw InvalidInput(source, "not valid JSON at line " + std::to_string(line) + ", column " + std::to_string(col) +
                                   " (" + e.what() + ")");
  } catch (const json::exception& e) {  // e.g. out_of_range 406: a number that overflows a double
    throw InvalidInput(source, std::string("not a valid JSON file (") + e.what() + ")");
  }
}

const json& require(const json& obj, const char* key, const std::string& source) {
  if (!obj.is_object()) throw InvalidInput(source, "(top level)", "", brief_json(obj), "a JSON object");
  auto it = obj.find(key);
  if (it == obj.end()) throw InvalidInput(source, key, "", "missing", "required key");
  return *it;
}

double number(const json& j, const std::string& source, const std::string& field, const std::string& index) {
  if (!j.is_number()) throw InvalidInput(source, field, index, brief_json(j), "a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw InvalidInput(source, field, index, format_value(x), "finite");
  return x;
}

long long integer(const json& j, const std::string& source, const std::string& field) {
  if (j.is_number_integer()) {
    if (j.is_number_unsigned() && j.get<unsigned long long>() > 1ULL << 53)
      throw InvalidInput(source, field, "", brief_json(j), "an integer below 2^53");
    return j.get<long long>();
  }
  if (!j.is_number_float()) throw InvalidInput(source, field, "", brief_json(j), "an integer");
  const double x = j.get<double>();
  if (!(std::floor(x) == x && std::abs(x) <= 9.0e15))
    throw InvalidInput(source, field, "", brief_json(j), "an integer");
  return static_cast<long long>(x);
}

const json& array_of(const json& j, std::size_t n, const std::string& source, const std::string& field,
                     const std::string& index, const std::string& what) {
  if (!j.is_array()) throw InvalidInput(source, field, index, brief_json(j), "an array (" + what + ")");
  if (j.size() != n)
    throw InvalidInput(source, field, index, "an array of " + std::to_string(j.size()),
                       "length " + std::to_string(n) + " (" + what + ")");
  return j;
}

int size_field(const json& root, const char* key, const std::string& source) {
  const long long v = integer(require(root, key, source), source, key);
  if (v < 1 || v > 100'000'000) throw InvalidInput(source, key, "", std::to_string(v), "1 <= value <= 1e8");
  return static_cast<int>(v);
}
}  // namespace

std::string read_text_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InvalidInput(path, "file", "", "cannot be opened", "an existing, readable file");
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

TabularMdp parse_mdp_json(const std::string& text, const std::string& source) {
  const json root = parse_json(text, source);
  if (!root.is_object()) throw InvalidInput(source, "(top level)", "", brief_json(root), "a JSON object");
  const int S = size_field(root, "num_states", source);
  const int A = size_field(root, "num_actions", source);
  std::string name = source;
  if (auto it = root.find("name"); it != root.end()) {
    if (!it->is_string()) throw InvalidInput(source, "name", "", brief_json(*it), "a string");
    name = it->get<std::string>();
  }
  MdpBuilder b(S, A, source);
  const bool sparse = root.contains("sparse_transitions");
  if (sparse) {
    if (root.contains("transitions") || root.contains("rewards"))
      throw InvalidInput(source, "sparse_transitions", "", "given with transitions/rewards",
                         "either sparse_transitions or transitions + rewards");
    const json& st = root["sparse_transitions"];
    if (!st.is_array())
      throw InvalidInput(source, "sparse_transitions", "", brief_json(st), "an array of [s, a, s', p, r]");
    for (std::size_t k = 0; k < st.size(); ++k) {
      const std::string ix = format_index({static_cast<long long>(k)});
      array_of(st[k], 5, source, "sparse_transitions", ix, "[s, a, s', p, r]");
      const double s = number(st[k][0], source, "sparse_transitions", ix + "[0]");
      const double a = number(st[k][1], source, "sparse_transitions", ix + "[1]");
      const double t = number(st[k][2], source, "sparse_transitions", ix + "[2]");
      for (double v : {s, a, t})
        if (v != std::floor(v) || std::abs(v) > 2e9)
          throw InvalidInput(source, "sparse_transitions", ix, brief_json(st[k]), "integer indices s, a, s'");
      b.add(static_cast<int>(s), static_cast<int>(a), static_cast<int>(t),
            number(st[k][3], source, "sparse_transitions", ix + "[3]"),
            number(st[k][4], source, "sparse_transitions", ix + "[4]"));
    }
    b.field_names("sparse_transitions", "sparse_transitions");
  } else {
    const json& P = require(root, "transitions", source);
    const json& R = require(root, "rewards", source);
    array_of(R, uz(S), source, "rewards", "", "S rows");
    array_of(P, uz(S), source, "transitions", "", "S x A x S");
    // r(s,a) or r(s,a,s'), decided by the depth of the first entry.
    bool sas = false;
    if (R[0].is_array() && !R[0].empty() && R[0][0].is_array()) sas = true;
    for (int s = 0; s < S; ++s) {
      array_of(P[uz(s)], uz(A), source, "transitions", format_index({s}), "A x S per state");
      array_of(R[uz(s)], uz(A), source, "rewards", format_index({s}), sas ? "A x S per state" : "A per state");
      for (int a = 0; a < A; ++a) {
        array_of(P[uz(s)][uz(a)], uz(S), source, "transitions", format_index({s, a}), "S next states");
        if (sas) array_of(R[uz(s)][uz(a)], uz(S), source, "rewards", format_index({s, a}), "S next states");
        const double rsa = sas ? 0.0 : number(R[uz(s)][uz(a)], source, "rewards", format_index({s, a}));
        for (int t = 0; t < S; ++t) {
          const double p = number(P[uz(s)][uz(a)][uz(t)], source, "transitions", format_index({s, a, t}));
          const double r = sas ? number(R[uz(s)][uz(a)][uz(t)], source, "rewards", format_index({s, a, t})) : rsa;
          b.add(s, a, t, p, r);
        }
      }
    }
  }
  const json& rho = require(root, "initial_distribution", source);
  array_of(rho, uz(S), source, "initial_distribution", "", "S entries");
  std::vector<double> rho0(uz(S));
  for (int s = 0; s < S; ++s) rho0[uz(s)] = number(rho[uz(s)], source, "initial_distribution", format_index({s}));
  const double gamma = number(require(root, "gamma", source), source, "gamma", "");
  const long long H = integer(require(root, "horizon", source), source, "horizon");
  if (H < 1 || H > 100'000'000) throw InvalidInput(source, "horizon", "", std::to_string(H), "integer horizon >= 1");
  return b.initial_distribution(std::move(rho0)).gamma(gamma).horizon(static_cast<int>(H)).name(name).build();
}

TabularMdp read_mdp_json(const std::string& path) { return parse_mdp_json(read_text_file(path), path); }

CollaborativeModel parse_collaborative_json(const std::string& text, const std::string& source) {
  const json root = parse_json(text, source);
  const json& format = require(root, "format", source);
  if (format != "mdnpg-collaborative-1")
    throw InvalidInput(source, "format", "", brief_json(format), "\"mdnpg-collaborative-1\"");
  const json& sizes = require(root, "action_sizes", source);
  if (!sizes.is_array() || sizes.empty() || sizes.size() > 64)
    throw InvalidInput(source, "action_sizes", "", brief_json(sizes), "an array of 1 to 64 action counts A_j >= 1");
  std::vector<int> action_sizes;
  long long joint = 1;
  for (std::size_t j = 0; j < sizes.size(); ++j) {
    const long long a = integer(sizes[j], source, "action_sizes" + format_index({static_cast<long long>(j)}));
    if (a < 1 || a > 100'000)
      throw InvalidInput(source, "action_sizes", format_index({static_cast<long long>(j)}), std::to_string(a),
                         "1 <= A_j <= 100000");
    joint *= a;
    if (joint > 100'000'000)
      throw InvalidInput(source, "action_sizes", "", "product above 1e8", "prod_j A_j <= 1e8 joint actions");
    action_sizes.push_back(static_cast<int>(a));
  }
  for (const char* key : {"rewards", "sparse_transitions", "num_actions"})
    if (root.contains(key))
      throw InvalidInput(source, key, "", "given",
                         "absent in the collaborative format (agent_rewards holds the rewards, action_sizes the "
                         "actions, transitions the dense joint dynamics)");
  const json& rewards = require(root, "agent_rewards", source);
  if (!rewards.is_array() || rewards.size() != action_sizes.size())
    throw InvalidInput(source, "agent_rewards", "", brief_json(rewards),
                       "an array of one reward table per agent (" + std::to_string(action_sizes.size()) + ")");
  // Agent i's model: the pinned model with the joint dynamics and rewards r_i, validated by the
  // pinned reader (every agent parses the same transitions, so their stored entries coincide).
  json agent = root;
  agent.erase("format");
  agent.erase("action_sizes");
  agent.erase("agent_rewards");
  agent["num_actions"] = joint;
  std::vector<TabularMdp> agents;
  std::vector<std::vector<double>> entry_rewards;
  for (std::size_t i = 0; i < rewards.size(); ++i) {
    agent["rewards"] = rewards[i];
    agents.push_back(
        parse_mdp_json(agent.dump(), source + " agent_rewards" + format_index({static_cast<long long>(i)})));
    entry_rewards.push_back(agents.back().entry_rewards());
  }
  std::string name = source;
  if (auto it = root.find("name"); it != root.end() && it->is_string()) name = it->get<std::string>();
  return CollaborativeModel(agents[0], std::move(action_sizes), std::move(entry_rewards), name);
}

CollaborativeModel read_collaborative_json(const std::string& path) {
  return parse_collaborative_json(read_text_file(path), path);
}

std::string write_mdp_json(const TabularMdp& mdp, int dense_limit) {
  const int S = mdp.num_states(), A = mdp.num_actions();
  json j;
  j["name"] = mdp.name();
  j["num_states"] = S;
  j["num_actions"] = A;
  if (S <= dense_limit) {
    const bool sas = mdp.reward_depends_on_next_state();
    json P = json::array(), R = json::array();
    for (int s = 0; s < S; ++s) {
      json Ps = json::array(), Rs = json::array();
      for (int a = 0; a < A; ++a) {
        std::vector<double> row(uz(S), 0.0), rrow(uz(S), 0.0);
        for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k) {
          row[uz(mdp.next_state(k))] = mdp.probability(k);
          rrow[uz(mdp.next_state(k))] = mdp.reward(k);
        }
        Ps.push_back(row);
        if (sas)
          Rs.push_back(rrow);
        else
          Rs.push_back(mdp.row_end(s, a) > mdp.row_begin(s, a) ? mdp.reward(mdp.row_begin(s, a)) : 0.0);
      }
      P.push_back(Ps);
      R.push_back(Rs);
    }
    j["transitions"] = P;
    j["rewards"] = R;
  } else {
    json st = json::array();
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a)
        for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
          st.push_back({s, a, mdp.next_state(k), mdp.probability(k), mdp.reward(k)});
    j["sparse_transitions"] = st;
  }
  j["initial_distribution"] = mdp.initial_distribution();
  j["gamma"] = mdp.gamma();
  j["horizon"] = mdp.horizon();
  return j.dump(1) + "\n";
}

std::vector<double> parse_theta_json(const std::string& text, const std::string& source, int S, int A) {
  const json root = parse_json(text, source);
  const json& th = require(root, "theta", source);
  array_of(th, uz(S), source, "theta", "", "S x A, one row per state of the model");
  std::vector<double> theta(uz(S) * uz(A));
  for (int s = 0; s < S; ++s) {
    array_of(th[uz(s)], uz(A), source, "theta", format_index({s}), "A entries per state");
    for (int a = 0; a < A; ++a)
      theta[uz(s) * uz(A) + uz(a)] = number(th[uz(s)][uz(a)], source, "theta", format_index({s, a}));
  }
  return theta;
}

std::vector<double> read_theta_json(const std::string& path, int S, int A) {
  return parse_theta_json(read_text_file(path), path, S, A);
}

TabularMdp read_cassandra(const std::string& path, int horizon) {
  return parse_cassandra(read_text_file(path), path, horizon);
}

}  // namespace mdnpg::tabular

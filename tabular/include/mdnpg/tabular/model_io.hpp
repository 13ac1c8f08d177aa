// Model files: the JSON model format pinned in README.md (read and write), tabular
// softmax parameter files, and Cassandra's MDP text format (cassandra.cpp). Every error names
// the file, the field (or line), the index, the value and the violated constraint.
#pragma once

#include <string>
#include <vector>

#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/multi_agent.hpp"

namespace mdnpg::tabular {

/// Reads the pinned JSON model:
///   {"name": "...", "num_states": S, "num_actions": A,
///    "transitions": S x A x S,  "rewards": S x A (r(s,a)) or S x A x S (r(s,a,s')),
///    "initial_distribution": S, "gamma": g, "horizon": H}
/// or, instead of "transitions"/"rewards", the sparse form
///    "sparse_transitions": [[s, a, s', P(s'|s,a), r(s,a,s')], ...].
/// `source` names the text in messages (the file name).
TabularMdp parse_mdp_json(const std::string& text, const std::string& source);
TabularMdp read_mdp_json(const std::string& path);
/// Writes the dense pinned form (rewards S x A when they do not depend on s', else S x A x S);
/// above `dense_limit` states the sparse form.
std::string write_mdp_json(const TabularMdp& mdp, int dense_limit = 500);

/// The collaborative model format "mdnpg-collaborative-1" (README.md, "Your own models"): n agents
/// acting jointly on one state, each with its own reward, under the product softmax policy of
/// eq. `eq: pi1`:
///   {"format": "mdnpg-collaborative-1", "name": "...", "num_states": S, "action_sizes": [A_1, ..., A_n],
///    "transitions": S x A x S over joint actions (A = prod_j A_j, a = (a_1, ..., a_n) row-major,
///    a_n fastest), "agent_rewards": [r_1, ..., r_n], each S x A (r_i(s,a)) or S x A x S,
///    "initial_distribution": S, "gamma": g, "horizon": H}.
/// Agent i's model is the pinned model with "rewards" = r_i, validated as parse_mdp_json validates
/// it (messages name "<source> agent_rewards[i]" for agent i's table).
CollaborativeModel parse_collaborative_json(const std::string& text, const std::string& source);
CollaborativeModel read_collaborative_json(const std::string& path);

/// Reads {"theta": [[theta(s,a) for a] for s]} and checks it is S x A and finite.
std::vector<double> parse_theta_json(const std::string& text, const std::string& source, int S, int A);
std::vector<double> read_theta_json(const std::string& path, int S, int A);

/// Cassandra's MDP format (the MDP subset of the POMDP file format): `discount:`, `values:
/// reward|cost`, `states:` (count or names), `actions:` (count or names), `start:` (a
/// distribution, a state, `uniform`), `T:` (single entries, rows, matrices, `identity`,
/// `uniform`) and `R:` (a : s : s' [: o] value) lines, with `*` wildcards; later lines
/// override earlier ones, as in the format. The format has no horizon: it is an argument.
TabularMdp parse_cassandra(const std::string& text, const std::string& source, int horizon);
TabularMdp read_cassandra(const std::string& path, int horizon);

/// Whole file as text; throws InvalidInput naming the path when it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace mdnpg::tabular

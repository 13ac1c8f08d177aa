// mdnpg.TabularMdp: the finite-horizon MDP <S, A, P, r, gamma, H, rho0> of tabular/mdp.hpp.
//
// The constructor from arrays reads them exactly as tabular::parse_mdp_json reads the pinned JSON
// model file (README.md) whose "num_states" is transitions.shape[0], "num_actions"
// transitions.shape[1] and whose arrays are the given ones: the same checks in the same order
// with the same messages (an array is seen as the nested JSON list it would be written as), then
// the same tabular::MdpBuilder. So an invalid model raises ValueError with the message
// `mdnpg exact --mdp` prints for that file (after "mdnpg exact: error: "), with `source` in
// place of the file name. The one difference: a NaN or infinity can be passed here but cannot be
// written in a JSON file; it is refused with the reader's "finite" message.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "mdnpg/tabular/detail/index.hpp"
#include "mdnpg/tabular/model_io.hpp"

namespace mdnpg::python {
namespace {

using tabular::MdpBuilder;
using tabular::TabularMdp;
using json = nlohmann::json;
using tabular::detail::uz;

/// A NumArray seen as the nested JSON array it would be written as: below its last dimension an
/// element is an array, at it a number.
struct Node {
  const NumArray* a;
  std::size_t depth = 0, offset = 0;

  bool is_array() const { return depth < a->ndim(); }
  std::size_t size() const { return a->shape[depth]; }
  Node operator[](std::size_t i) const {
    std::size_t stride = 1;
    for (std::size_t k = depth + 1; k < a->ndim(); ++k) stride *= a->shape[k];
    return {a, depth + 1, offset + i * stride};
  }
  double number() const { return a->data[offset]; }
  json to_json() const {
    if (!is_array()) return json(number());
    json j = json::array();
    for (std::size_t i = 0; i < size(); ++i) j.push_back((*this)[i].to_json());
    return j;
  }
};

// The helpers of tabular/src/model_io.cpp, on a Node instead of a parsed document.
std::string brief(const Node& j) {
  std::string s = j.to_json().dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

double number(const Node& j, const std::string& source, const std::string& field, const std::string& index) {
  if (j.is_array()) throw InvalidInput(source, field, index, brief(j), "a number");
  const double x = j.number();
  if (!std::isfinite(x)) throw InvalidInput(source, field, index, format_value(x), "finite");
  return x;
}

void array_of(const Node& j, std::size_t n, const std::string& source, const std::string& field,
              const std::string& index, const std::string& what) {
  if (!j.is_array()) throw InvalidInput(source, field, index, brief(j), "an array (" + what + ")");
  if (j.size() != n)
    throw InvalidInput(source, field, index, "an array of " + std::to_string(j.size()),
                       "length " + std::to_string(n) + " (" + what + ")");
}

int size_field(std::size_t v, const char* key, const std::string& source) {
  if (v < 1 || v > 100'000'000) throw InvalidInput(source, key, "", std::to_string(v), "1 <= value <= 1e8");
  return static_cast<int>(v);
}

/// The transitions and rewards of the dense form, added to `b` (the reader's loop).
void add_dense_rows(MdpBuilder& b, const Node& P, const Node& R, int S, int A, const std::string& source) {
  array_of(R, uz(S), source, "rewards", "", "S rows");
  array_of(P, uz(S), source, "transitions", "", "S x A x S");
  // r(s,a) or r(s,a,s'), decided by the depth of the first entry.
  const bool sas = R[0].is_array() && R[0].size() > 0 && R[0][0].is_array();
  for (int s = 0; s < S; ++s) {
    const Node Ps = P[uz(s)], Rs = R[uz(s)];
    array_of(Ps, uz(A), source, "transitions", format_index({s}), "A x S per state");
    array_of(Rs, uz(A), source, "rewards", format_index({s}), sas ? "A x S per state" : "A per state");
    for (int a = 0; a < A; ++a) {
      const Node Psa = Ps[uz(a)], Rsa = Rs[uz(a)];
      array_of(Psa, uz(S), source, "transitions", format_index({s, a}), "S next states");
      if (sas) array_of(Rsa, uz(S), source, "rewards", format_index({s, a}), "S next states");
      const double rsa = sas ? 0.0 : number(Rsa, source, "rewards", format_index({s, a}));
      for (int t = 0; t < S; ++t) {
        const double p = number(Psa[uz(t)], source, "transitions", format_index({s, a, t}));
        const double r = sas ? number(Rsa[uz(t)], source, "rewards", format_index({s, a, t})) : rsa;
        b.add(s, a, t, p, r);
      }
    }
  }
}

TabularMdp make_mdp(const NumArray& P, const NumArray& R, const NumArray& rho, double gamma, long long horizon,
                    const std::optional<std::string>& name, const std::string& source) {
  // A file states S and A; here they are the first two dimensions of P.
  if (P.ndim() < 2)
    throw InvalidInput(source, "transitions", "", "an array of shape " + P.shape_text(),
                       "an S x A x S array (S = transitions.shape[0], A = transitions.shape[1])");
  const int S = size_field(P.shape[0], "num_states", source);
  const int A = size_field(P.shape[1], "num_actions", source);
  MdpBuilder b(S, A, source);
  add_dense_rows(b, Node{&P}, Node{&R}, S, A, source);
  const Node r0{&rho};
  array_of(r0, uz(S), source, "initial_distribution", "", "S entries");
  std::vector<double> rho0(uz(S));
  for (int s = 0; s < S; ++s) rho0[uz(s)] = number(r0[uz(s)], source, "initial_distribution", format_index({s}));
  if (!std::isfinite(gamma)) throw InvalidInput(source, "gamma", "", format_value(gamma), "finite");
  if (horizon < 1 || horizon > 100'000'000)
    throw InvalidInput(source, "horizon", "", std::to_string(horizon), "integer horizon >= 1");
  return b.initial_distribution(std::move(rho0))
      .gamma(gamma)
      .horizon(static_cast<int>(horizon))
      .name(name.value_or(source))
      .build();
}

/// Dense (S, A, S) arrays of P(s'|s,a) (what == 0) or r(s,a,s') (what == 1); zero off the support.
NumArray dense_sas(const TabularMdp& m, int what) {
  const auto S = uz(m.num_states()), A = uz(m.num_actions());
  if (S * A * S > (std::size_t{1} << 28))
    throw InvalidInput(m.name(), what ? "rewards" : "transitions", "", std::to_string(S * A * S) + " entries",
                       "at most 2^28 entries as a dense S x A x S array (use sparse_transitions())");
  std::vector<double> out(S * A * S, 0.0);
  for (int s = 0; s < m.num_states(); ++s)
    for (int a = 0; a < m.num_actions(); ++a)
      for (auto k = m.row_begin(s, a); k < m.row_end(s, a); ++k)
        out[(uz(s) * A + uz(a)) * S + uz(m.next_state(k))] = what ? m.reward(k) : m.probability(k);
  return NumArray(std::move(out), {S, A, S});
}

/// The rewards as the model file writes them: r(s,a) (S x A) unless they depend on s'.
NumArray rewards_array(const TabularMdp& m) {
  if (m.reward_depends_on_next_state()) return dense_sas(m, 1);
  const auto S = uz(m.num_states()), A = uz(m.num_actions());
  std::vector<double> out(S * A, 0.0);
  for (int s = 0; s < m.num_states(); ++s)
    for (int a = 0; a < m.num_actions(); ++a)
      if (m.row_end(s, a) > m.row_begin(s, a)) out[uz(s) * A + uz(a)] = m.reward(m.row_begin(s, a));
  return matrix_array(std::move(out), S, A);
}

NumArray expected_rewards(const TabularMdp& m) {
  const auto S = uz(m.num_states()), A = uz(m.num_actions());
  std::vector<double> out(S * A);
  for (int s = 0; s < m.num_states(); ++s)
    for (int a = 0; a < m.num_actions(); ++a) out[uz(s) * A + uz(a)] = m.expected_reward(s, a);
  return matrix_array(std::move(out), S, A);
}

/// The stored entries, (num_entries, 5): s, a, s', P(s'|s,a), r(s,a,s') (the sparse file form).
NumArray sparse_entries(const TabularMdp& m) {
  std::vector<double> out;
  out.reserve(uz(m.num_entries()) * 5);
  for (int s = 0; s < m.num_states(); ++s)
    for (int a = 0; a < m.num_actions(); ++a)
      for (auto k = m.row_begin(s, a); k < m.row_end(s, a); ++k)
        out.insert(out.end(), {double(s), double(a), double(m.next_state(k)), m.probability(k), m.reward(k)});
  return matrix_array(std::move(out), uz(m.num_entries()), 5);
}

std::string repr(const TabularMdp& m) {
  return "<mdnpg.TabularMdp '" + m.name() + "': S = " + std::to_string(m.num_states()) +
         ", A = " + std::to_string(m.num_actions()) + ", gamma = " + json(m.gamma()).dump() +
         ", H = " + std::to_string(m.horizon()) + ">";
}

constexpr const char* kClassDoc = R"doc(A finite-horizon discounted MDP <S, A, P, r, gamma, H, rho0> (paper section 1,
eqs. `eq: rleq1`, `dist of tau`): S states, A actions, transitions P(s'|s,a), rewards r(s,a) or
r(s,a,s'), discount gamma in [0, 1], horizon H >= 1 (a trajectory has H actions and H + 1 states)
and initial distribution rho0 (the paper's rho(s0)). Immutable; stored sparsely (the entries of
positive probability).

TabularMdp(transitions, rewards, initial_distribution, gamma, horizon, name=None, source="TabularMdp")
    transitions           array (S, A, S), P(s'|s,a); S and A are its first two dimensions
    rewards               array (S, A) r(s,a) or (S, A, S) r(s,a,s')
    initial_distribution  array (S,), rho0
    gamma, horizon        the discount gamma and the horizon H
    name                  the model's name (default: `source`)
    source                names the model in error messages

Validated by the exact layer's own reader and builder (tabular::MdpBuilder): each row of P and
rho0 sums to 1 (within 8 k u for k entries), probabilities in [0, 1], everything finite,
gamma in [0, 1], H >= 1. An invalid model raises mdnpg.InvalidInput (a ValueError) with the
message `mdnpg exact --mdp FILE` prints for the same model written as FILE, `source` in place of
the file name.)doc";

void register_properties(py::class_<TabularMdp>& c) {
  c.def_property_readonly("num_states", &TabularMdp::num_states, "S, the number of states.")
      .def_property_readonly("num_actions", &TabularMdp::num_actions, "A, the number of actions.")
      .def_property_readonly(
          "num_params", [](const TabularMdp& m) { return m.num_states() * m.num_actions(); },
          "d = S * A, the length of a tabular softmax theta (index s*A + a).")
      .def_property_readonly("gamma", &TabularMdp::gamma, "The discount gamma in [0, 1].")
      .def_property_readonly("horizon", &TabularMdp::horizon,
                             "The horizon H >= 1: a trajectory has H actions and H + 1 states.")
      .def_property_readonly("name", &TabularMdp::name, "The model's name.")
      .def_property_readonly("num_entries", &TabularMdp::num_entries,
                             "The number of stored transition entries (P(s'|s,a) > 0).")
      .def_property_readonly(
          "initial_distribution",
          [](const TabularMdp& m) { return NumArray(m.initial_distribution(), {uz(m.num_states())}); },
          "rho0, the initial-state distribution (the paper's rho(s0)), shape (S,).")
      .def_property_readonly(
          "transitions", [](const TabularMdp& m) { return dense_sas(m, 0); },
          "P(s'|s,a) as a dense array of shape (S, A, S).")
      .def_property_readonly("rewards", &rewards_array,
                             "The rewards as the model file holds them: r(s,a), shape (S, A), or r(s,a,s'), shape\n"
                             "(S, A, S), when some row's rewards depend on s' (0 where P(s'|s,a) = 0).")
      .def_property_readonly("expected_rewards", &expected_rewards,
                             "rbar(s,a) = sum_s' P(s'|s,a) r(s,a,s'), shape (S, A) (NOTATION.md B3).")
      .def_property_readonly("reward_depends_on_next_state", &TabularMdp::reward_depends_on_next_state,
                             "True when some row (s, a) has rewards that differ across s'.")
      .def_property_readonly(
          "reward_range",
          [](const TabularMdp& m) {
            const auto r = m.reward_range();
            return py::make_tuple(r.min, r.max);
          },
          "(min, max) of the rewards on entries of positive probability; the paper assumes [-1, 1].");
}

}  // namespace

void register_mdp(py::module_& m) {
  py::class_<TabularMdp> c(m, "TabularMdp", kClassDoc);
  c.def(py::init(&make_mdp), py::arg("transitions"), py::arg("rewards"), py::arg("initial_distribution"),
        py::arg("gamma"), py::arg("horizon"), py::kw_only(), py::arg("name") = py::none(),
        py::arg("source") = "TabularMdp", py::call_guard<py::gil_scoped_release>(),
        "Builds and validates the MDP (see the class documentation).");
  c.def_static(
      "from_json", [](const std::filesystem::path& path) { return tabular::read_mdp_json(path.string()); },
      py::arg("path"), py::call_guard<py::gil_scoped_release>(),
      "Reads the pinned JSON model file (README.md): {\"num_states\": S, \"num_actions\": A,\n"
      "\"transitions\": S x A x S, \"rewards\": S x A or S x A x S, \"initial_distribution\": S,\n"
      "\"gamma\": g, \"horizon\": H} (or the sparse form). Errors raise mdnpg.InvalidInput (a\n"
      "ValueError) naming the file, field, index, value and violated constraint.");
  register_properties(c);
  c.def("sparse_transitions", &sparse_entries,
        "The stored entries as an array of shape (num_entries, 5): s, a, s', P(s'|s,a), r(s,a,s').");
  c.def(
      "to_json", [](const TabularMdp& mdp) { return tabular::write_mdp_json(mdp); },
      "The model in the pinned JSON format (the text `mdnpg exact --write-model` writes).");
  c.def("with_horizon", &TabularMdp::with_horizon, py::arg("horizon"), "The same MDP with horizon H >= 1.");
  c.def("with_gamma", &TabularMdp::with_gamma, py::arg("gamma"), "The same MDP with discount gamma in [0, 1].");
  c.def("with_reward_scale", &TabularMdp::with_reward_scale, py::arg("scale"),
        "The same MDP with every reward multiplied by scale (finite, > 0).");
  c.def("__repr__", &repr);
}

}  // namespace mdnpg::python

// The exact calculus of tabular/exact.hpp under a tabular softmax policy pi_theta (theta an S x A
// array, index s*A + a): V_H, grad V_H, the Fisher matrices, d_h, Q_h and U_h, the Hessian, the
// REINFORCE and importance-weight moments, the trajectory KL, and the preconditioners of
// lib/preconditioner.hpp. Every number is the exact layer's own, computed by the same calls as
// `mdnpg exact` (verify/cli/cmd_exact.cpp), in the scalar type `precision` names, then rounded to
// double; the GIL is released while they run. A result that overflows double is an error
// (mdnpg.InvalidInput), as in `mdnpg exact`, never an inf.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "mdnpg/tabular/detail/index.hpp"
#include "mdnpg/core/preconditioner.hpp"
#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::python {
namespace {

using namespace mdnpg::tabular;
using tabular::detail::uz;

template <class T>
SoftmaxPolicy<T> policy_of(const TabularMdp& m, const NumArray& theta, const std::string& source,
                           const char* field = "theta") {
  const auto th = theta_vector(theta, m.num_states(), m.num_actions(), source, field);
  return tabular_softmax<T>(m.num_states(), m.num_actions(), std::vector<T>(th.begin(), th.end()));
}

/// x rounded to double, refused when it overflows (the check of `mdnpg exact`).
template <class T>
double finite(const T& x, const std::string& source, const char* key) {
  const double v = to_double(x);
  if (!std::isfinite(v))
    throw InvalidInput(source, key, "", format_value(v),
                       "a finite double (the exact quantity overflows double range for this model and theta)");
  return v;
}

template <class T>
std::vector<double> finite_vector(const std::vector<T>& x, const std::string& source, const char* key) {
  std::vector<double> out;
  out.reserve(x.size());
  for (const auto& v : x) out.push_back(finite(v, source, key));
  return out;
}

double value(const TabularMdp& m, const NumArray& theta, const std::string& precision) {
  return with_precision(precision, "value()", [&](auto t) {
    using T = decltype(t);
    return finite(tabular::value(m, policy_of<T>(m, theta, "value()")), "value()", "value");
  });
}

NumArray gradient(const TabularMdp& m, const NumArray& theta, const std::string& precision) {
  auto g = with_precision(precision, "gradient()", [&](auto t) {
    using T = decltype(t);
    return finite_vector(policy_gradient(m, policy_of<T>(m, theta, "gradient()")), "gradient()", "gradient");
  });
  return matrix_array(std::move(g), uz(m.num_states()), uz(m.num_actions()));
}

NumArray fisher(const TabularMdp& m, const NumArray& theta, const std::string& precision) {
  auto F = with_precision(precision, "fisher()", [&](auto t) {
    using T = decltype(t);
    const auto B = fisher_information_horizon_averaged(m, policy_of<T>(m, theta, "fisher()"));
    return finite_vector(B.to_dense(), "fisher()", "fisher");
  });
  const auto d = uz(m.num_states()) * uz(m.num_actions());
  return matrix_array(std::move(F), d, d);
}

/// The per-state blocks of a tabular softmax Fisher, (S, A, A): block s on indices s*A .. s*A+A-1.
template <class T>
NumArray blocks_array(const BlockFisher<T>& B, const TabularMdp& m, const std::string& source) {
  const auto S = uz(m.num_states()), A = uz(m.num_actions());
  std::vector<double> out(S * A * A, 0.0);
  for (const auto& b : B.blocks)
    for (std::size_t k = 0; k < A * A; ++k) out[uz(b.state) * A * A + k] = finite(b.matrix[k], source, "fisher");
  return NumArray(std::move(out), {S, A, A});
}

NumArray fisher_blocks(const TabularMdp& m, const NumArray& theta, bool discounted, const std::string& precision) {
  const std::string src = discounted ? "discounted_fisher_blocks()" : "fisher_blocks()";
  return with_precision(precision, src, [&](auto t) {
    using T = decltype(t);
    const auto pol = policy_of<T>(m, theta, src);
    return blocks_array(
        discounted ? fisher_information_discounted(m, pol) : fisher_information_horizon_averaged(m, pol), m, src);
  });
}

NumArray discounted_fisher(const TabularMdp& m, const NumArray& theta, double tail_tolerance,
                           const std::string& precision) {
  auto F = with_precision(precision, "discounted_fisher()", [&](auto t) {
    using T = decltype(t);
    const auto pol = policy_of<T>(m, theta, "discounted_fisher()");
    return finite_vector(fisher_information_discounted(m, pol, tail_tolerance).to_dense(), "discounted_fisher()",
                         "fisher");
  });
  const auto d = uz(m.num_states()) * uz(m.num_actions());
  return matrix_array(std::move(F), d, d);
}

NumArray discounted_visitation(const TabularMdp& m, const NumArray& theta, double tail_tolerance,
                               const std::string& precision) {
  auto v = with_precision(precision, "discounted_state_visitation()", [&](auto t) {
    using T = decltype(t);
    const auto pol = policy_of<T>(m, theta, "discounted_state_visitation()");
    return finite_vector(discounted_state_visitation(m, pol, tail_tolerance), "discounted_state_visitation()", "d_rho");
  });
  return NumArray(std::move(v), {uz(m.num_states())});
}

NumArray state_distributions(const TabularMdp& m, const NumArray& theta, bool include_last,
                             const std::string& precision) {
  auto d = with_precision(precision, "state_distributions()", [&](auto t) {
    using T = decltype(t);
    const auto dh = tabular::state_distributions(m, policy_of<T>(m, theta, "state_distributions()"));
    std::vector<double> out;
    const int rows = m.horizon() + (include_last ? 1 : 0);
    for (int h = 0; h < rows; ++h)
      for (const auto& x : dh[uz(h)]) out.push_back(finite(x, "state_distributions()", "state_distributions"));
    return out;
  });
  const auto rows = uz(m.horizon()) + (include_last ? 1 : 0);
  return matrix_array(std::move(d), rows, uz(m.num_states()));
}

NumArray occupancy(const TabularMdp& m, const NumArray& theta, const std::string& precision) {
  auto c = with_precision(precision, "occupancy()", [&](auto t) {
    using T = decltype(t);
    // keep_state_distributions: the forward pass that computes c_s.
    const auto an = analyze(m, policy_of<T>(m, theta, "occupancy()"), {false, false, true});
    return finite_vector(an.average_occupancy, "occupancy()", "occupancy");
  });
  return NumArray(std::move(c), {uz(m.num_states())});
}

NumArray policy(const TabularMdp& m, const NumArray& theta, const std::string& precision) {
  auto p = with_precision(precision, "policy()", [&](auto t) {
    using T = decltype(t);
    return finite_vector(policy_table(policy_of<T>(m, theta, "policy()")).pi, "policy()", "pi");
  });
  return matrix_array(std::move(p), uz(m.num_states()), uz(m.num_actions()));
}

std::pair<NumArray, NumArray> value_tables(const TabularMdp& m, const NumArray& theta, const std::string& precision) {
  auto [Q, U] = with_precision(precision, "value_tables()", [&](auto t) {
    using T = decltype(t);
    const auto vt = tabular::value_tables(m, policy_of<T>(m, theta, "value_tables()"));
    return std::make_pair(finite_vector(vt.Q, "value_tables()", "Q"), finite_vector(vt.U, "value_tables()", "U"));
  });
  const auto S = uz(m.num_states()), A = uz(m.num_actions()), H = uz(m.horizon());
  return {NumArray(std::move(Q), {H, S, A}), matrix_array(std::move(U), H + 1, S)};
}

NumArray hessian(const TabularMdp& m, const NumArray& theta, const std::string& precision) {
  auto Hs = with_precision(precision, "hessian()", [&](auto t) {
    using T = decltype(t);
    return finite_vector(value_hessian(m, policy_of<T>(m, theta, "hessian()")), "hessian()", "hessian");
  });
  const auto d = uz(m.num_states()) * uz(m.num_actions());
  return matrix_array(std::move(Hs), d, d);
}

/// E[g], E||g||^2 and E||g - E g||^2 of REINFORCE with a constant baseline (eq. `eq: grad2`, B8).
struct Reinforce {
  NumArray mean;
  double second_moment = 0, variance = 0;
};

Reinforce reinforce(const TabularMdp& m, const NumArray& theta, double baseline, const std::string& precision,
                    const std::string& src) {
  if (!std::isfinite(baseline)) throw InvalidInput(src, "baseline", "", format_value(baseline), "finite");
  return with_precision(precision, src, [&](auto t) {
    using T = decltype(t);
    const auto mom = reinforce_moments(m, policy_of<T>(m, theta, src), baseline);
    Reinforce r;
    r.mean = matrix_array(finite_vector(mom.mean, src, "reinforce_mean"), uz(m.num_states()), uz(m.num_actions()));
    r.second_moment = finite(mom.second_moment, src, "reinforce_second_moment");
    r.variance = finite(mom.variance, src, "reinforce_variance");
    return r;
  });
}

double iw_moment(const TabularMdp& m, const NumArray& theta, const NumArray& other, double k,
                 const std::string& precision, const std::string& src) {
  if (!std::isfinite(k)) throw InvalidInput(src, "k", "", format_value(k), "finite");
  return with_precision(precision, src, [&](auto t) {
    using T = decltype(t);
    const auto p = policy_of<T>(m, theta, src), q = policy_of<T>(m, other, src, "theta_other");
    return finite(importance_weight_moment(m, p, q, k), src, "importance_weight_moment");
  });
}

double kl(const TabularMdp& m, const NumArray& theta, const NumArray& other, const std::string& precision) {
  return with_precision(precision, "trajectory_kl()", [&](auto t) {
    using T = decltype(t);
    const auto p = policy_of<T>(m, theta, "trajectory_kl()"),
               q = policy_of<T>(m, other, "trajectory_kl()", "theta_other");
    return finite(trajectory_kl(m, p, q), "trajectory_kl()", "trajectory_kl");
  });
}

/// d = H y for the exact Fisher at theta (lib/preconditioner.hpp, closed form per state), y
/// defaulting to grad V_H (then d is the exact NPG direction, eq. `eq: npgupdate`).
NumArray precondition(const TabularMdp& m, const NumArray& theta, const std::optional<NumArray>& y,
                      const std::string& kind, double damping) {
  core::PreconditionerOptions o;
  if (kind == "damped")
    o.kind = core::PreconditionerKind::FisherDamped;
  else if (kind == "pinv")
    o.kind = core::PreconditionerKind::FisherPseudoInverse;
  else if (kind == "identity")
    o.kind = core::PreconditionerKind::Identity;
  else
    throw InvalidInput("precondition()", "kind", "", "\"" + kind + "\"", "one of damped, pinv, identity");
  o.damping = damping;
  core::validate(o);
  const auto pol = policy_of<double>(m, theta, "precondition()");
  const auto an = analyze(m, pol, {true, false, false});
  const auto v = y ? theta_vector(*y, m.num_states(), m.num_actions(), "precondition()", "y") : an.gradient;
  auto d = core::apply_preconditioner_tabular(policy_table(pol), an.average_occupancy, v, o);
  return matrix_array(finite_vector(d, "precondition()", "direction"), uz(m.num_states()), uz(m.num_actions()));
}

using Guard = py::call_guard<py::gil_scoped_release>;

void register_first_order(py::module_& m) {
  m.def("value", &value, py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double", Guard(),
        "V_H(theta) = E[sum_{h<H} gamma^h r^h] (eq. `eq: rleq2`) under the tabular softmax policy\n"
        "pi_theta(a|s) = softmax(theta[s])_a, by the backward DP of NOTATION.md B3. theta: array (S, A).\n"
        "precision: 'double', 'long-double' or 'quad' (113-bit); the result is rounded to a float.");
  m.def("gradient", &gradient, py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double",
        Guard(),
        "The exact grad V_H(theta), shape (S, A), by the finite-horizon policy-gradient theorem (B4):\n"
        "dV/dtheta_{s,a} = sum_{h<H} gamma^h d_h(s) pi(a|s) (Q_h(s,a) - U_h(s)).");
  m.def("hessian", &hessian, py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double", Guard(),
        "The exact Hessian of V_H, shape (d, d), d = S*A, index s*A + a: forward-mode dual numbers\n"
        "through the exact gradient (B10), no finite-difference step.");
  m.def("policy", &policy, py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double", Guard(),
        "pi_theta(a|s), shape (S, A) (a shifted log-sum-exp, so logits of 1e3 are exact to rounding).");
  m.def("state_distributions", &state_distributions, py::arg("mdp"), py::arg("theta"), py::kw_only(),
        py::arg("include_last") = false, py::arg("precision") = "double", Guard(),
        "d_h(s) = P(s^h = s), shape (H, S) for h = 0..H-1 (the states at which actions are taken, as\n"
        "`mdnpg exact --json` lists them); include_last=True adds d_H (shape (H+1, S)). d_0 = rho0,\n"
        "d_{h+1} = d_h P_pi (B2).");
  m.def("occupancy", &occupancy, py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double",
        Guard(), "c_s = (1/H) sum_{h<H} d_h(s), shape (S,): the weights of the Fisher's state blocks (B5).");
  m.def("value_tables", &value_tables, py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double",
        Guard(),
        "(Q, U): Q_h(s,a), shape (H, S, A), and U_h(s), shape (H+1, S) with U_H = 0, by the backward DP\n"
        "Q_h = rbar + gamma P U_{h+1}, U_h = sum_a pi Q_h (B3).");
}

void register_fisher(py::module_& m) {
  m.def("fisher", &fisher, py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double", Guard(),
        "The paper's Fisher matrix, horizon-averaged (eq. `def fim`), shape (d, d), d = S*A, index\n"
        "s*A + a: F(theta) = E[(1/H) sum_{h<H} psi psi^T] = blockdiag_s c_s (diag pi_s - pi_s pi_s^T),\n"
        "psi = grad log pi (B5). Singular: each block has the null vector 1.");
  m.def(
      "fisher_blocks",
      [](const TabularMdp& mdp, const NumArray& th, const std::string& p) { return fisher_blocks(mdp, th, false, p); },
      py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double", Guard(),
      "The per-state blocks of fisher(), shape (S, A, A): block s = c_s (diag pi_s - pi_s pi_s^T) on\n"
      "the indices s*A .. s*A + A-1 (F is block diagonal over states for tabular softmax).");
  m.def("discounted_fisher", &discounted_fisher, py::arg("mdp"), py::arg("theta"), py::kw_only(),
        py::arg("tail_tolerance") = 1e-13, py::arg("precision") = "double", Guard(),
        "The discounted Fisher of eq. `discounted FIM`, as written there: E[sum_{h>=0} gamma^h psi psi^T],\n"
        "shape (d, d), the dynamics continued past H, summed until the tail is below tail_tolerance\n"
        "(needs gamma < 1). It equals (1/(1-gamma)) E_{s~d_rho}[psi psi^T] (NOTATION.md, two Fishers).");
  m.def(
      "discounted_fisher_blocks",
      [](const TabularMdp& mdp, const NumArray& th, const std::string& p) { return fisher_blocks(mdp, th, true, p); },
      py::arg("mdp"), py::arg("theta"), py::kw_only(), py::arg("precision") = "double", Guard(),
      "The per-state blocks of discounted_fisher(), shape (S, A, A).");
  m.def("discounted_state_visitation", &discounted_visitation, py::arg("mdp"), py::arg("theta"), py::kw_only(),
        py::arg("tail_tolerance") = 1e-13, py::arg("precision") = "double", Guard(),
        "d_rho(s) = (1-gamma) sum_{h>=0} gamma^h P(s^h = s), shape (S,) (eq. `discounted FIM`).");
  m.def("precondition", &precondition, py::arg("mdp"), py::arg("theta"), py::arg("y") = py::none(), py::kw_only(),
        py::arg("kind") = "damped", py::arg("damping") = 0.1, Guard(),
        "d = H y, shape (S, A), with H the preconditioner H_i^t of Algorithm `alg: moentum pg` built from\n"
        "the exact Fisher F(theta) of `def fim`: kind='damped' (F + eps I)^{-1}, eps = damping (so\n"
        "mu_F = eps), 'pinv' F^+ (eq. `eq: npgupdate`), 'identity' (MDPGT). Closed form per state\n"
        "(Sherman-Morrison, lib/preconditioner.hpp). y defaults to grad V_H(theta): then d is the exact\n"
        "natural gradient direction. Double precision.");
}

void register_moments(py::module_& m) {
  py::class_<Reinforce>(
      m, "ReinforceMoments",
      "Exact moments of the REINFORCE estimator g(tau|theta) = [sum_{h<H} psi(s^h,a^h)] (R(tau) - b)\n"
      "of eq. `eq: grad2`, tau ~ p(.|theta), constant baseline b (moment DP of NOTATION.md B8).")
      .def_property_readonly(
          "mean", [](const Reinforce& r) { return r.mean; }, "E[g], shape (S, A) (= grad V_H).")
      .def_readonly("second_moment", &Reinforce::second_moment, "E||g||^2.")
      .def_readonly("variance", &Reinforce::variance,
                    "E||g - E g||^2 = E||g||^2 - ||E g||^2 (Assumption `assumption 3`).");
  m.def(
      "reinforce_moments",
      [](const TabularMdp& mdp, const NumArray& th, double b, const std::string& p) {
        return reinforce(mdp, th, b, p, "reinforce_moments()");
      },
      py::arg("mdp"), py::arg("theta"), py::arg("baseline") = 0.0, py::kw_only(), py::arg("precision") = "double",
      Guard(), "E[g], E||g||^2 and Var(g) of REINFORCE with baseline b (a ReinforceMoments).");
  m.def(
      "reinforce_variance",
      [](const TabularMdp& mdp, const NumArray& th, double b, const std::string& p) {
        return reinforce(mdp, th, b, p, "reinforce_variance()").variance;
      },
      py::arg("mdp"), py::arg("theta"), py::arg("baseline") = 0.0, py::kw_only(), py::arg("precision") = "double",
      Guard(),
      "E||g - grad V_H||^2 of the REINFORCE estimator of eq. `eq: grad2` with constant baseline b, exact\n"
      "(B8; the `reinforce_variance` of `mdnpg exact --json --baseline b`).");
  m.def(
      "importance_weight_second_moment",
      [](const TabularMdp& mdp, const NumArray& th, const NumArray& o, const std::string& p) {
        return iw_moment(mdp, th, o, 2.0, p, "importance_weight_second_moment()");
      },
      py::arg("mdp"), py::arg("theta"), py::arg("theta_other"), py::kw_only(), py::arg("precision") = "double", Guard(),
      "E_{tau ~ p(.|theta)}[omega^2], omega = p(tau|theta_other) / p(tau|theta) (eq. `eq important\n"
      "sampling` with theta_other = theta^{t-1}); Var(omega) = this - 1 (B7).");
  m.def(
      "importance_weight_moment",
      [](const TabularMdp& mdp, const NumArray& th, const NumArray& o, double k, const std::string& p) {
        return iw_moment(mdp, th, o, k, p, "importance_weight_moment()");
      },
      py::arg("mdp"), py::arg("theta"), py::arg("theta_other"), py::arg("k"), py::kw_only(),
      py::arg("precision") = "double", Guard(),
      "E_{tau ~ p(.|theta)}[omega^k], omega = p(tau|theta_other) / p(tau|theta) = rho0^T M_k^H 1 (B7).");
  m.def("trajectory_kl", &kl, py::arg("mdp"), py::arg("theta"), py::arg("theta_other"), py::kw_only(),
        py::arg("precision") = "double", Guard(),
        "KL(p(.|theta) || p(.|theta_other)) = sum_{h<H} sum_s d_h(s) KL(pi_theta(.|s) || pi_other(.|s)) (B9).");
}

}  // namespace

void register_exact(py::module_& m) {
  register_first_order(m);
  register_fisher(m);
  register_moments(m);
}

}  // namespace mdnpg::python

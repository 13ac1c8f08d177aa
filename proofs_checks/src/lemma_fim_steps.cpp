// The proof of Lemma `lemma: FIM` (Section "Proof of Lemma lemma: FIM") as a chain, on an
// enumerable collaborative model (tabular::for_each_trajectory: every trajectory and its
// probability). The printed lines, with x^j = theta_[j] agent j's coordinates, psi_j = grad_{x^j}
// log pi_{x^j}(a_j|s) and pi_j agent j's own softmax (computed here from its block of theta, not
// from the joint policy):
//   lemma: FIM: step score       grad_theta log pi_theta(a|s) = [psi_1; ...; psi_n]   (from eq. pi1)
//   lemma: FIM: step blocks      [F]_{j,l} = E[(1/H) sum_h psi_j psi_l^T]: the exact Fisher (B5,
//                                tabular::analyze) against the enumeration with the stacked psi
//   lemma: FIM: step linearity   E of the sum over h = the sum of the E (Structural: linearity of
//                                expectation), evaluated per h as the enumeration against the DP
//                                marginal sum_s d_h(s) sum_a pi(a|s) psi psi^T
//   lemma: FIM: step factor      p(tau) = p(tau^{-h}) pi(a^h|s^h), p(tau^{-h}) as printed (Structural:
//                                a rearrangement of the factors of eq. `dist of tau`)
//   lemma: FIM: step product     pi_theta(a|s) = prod_i pi_{x^i}(a_i|s)
//   lemma: FIM: step derivative  pi_j d log pi_j/dx_alpha = d pi_j/dx_alpha (the derivative by the
//                                complex step, Im pi_j(x + i h e_alpha)/h, h = 1e-30: no subtraction)
//   lemma: FIM: step exchange    line 8 -> line 9: p(tau^{-h}) prod_{i != j,l} pi_i d pi_j d pi_l
//                                = d^2 p(tau)/dx^j_alpha dx^l_beta, the differentiation under the
//                                integral the printed line writes, pointwise in tau (against
//                                p(tau) (S_alpha S_beta + sum_h' Hess_{alpha beta} log pi), S = sum_h psi)
//   lemma: FIM: chain            the off-diagonal blocks of the first line, by enumeration with the
//                                joint policy's scores, = 0 (the last line); and per h, line 8's
//                                integrand summed over tau = 0 (line 9's value)
// What the exchange step finds: p(tau^{-h}) depends on theta through the other steps' pi, so the
// integrand of line 8 is p(tau) psi_alpha(h) psi_beta(h), not d^2 p(tau) = p(tau) S_alpha S_beta.
// Line 8 = line 9 holds as an equation (both are 0, for each h), but not by the differentiation
// under the integral that line 9 writes, for H >= 2 (at H = 1 it does). The step would be exact if
// step h had its own copy of theta and the derivative were taken in that copy only, which the
// notation d/dx^j of p(tau) does not say. The conclusion holds by another route: sum the
// trajectory after h out (it integrates to 1 given (s^h, a^h)), then sum_{a_j} d pi_j(a_j|s) = 0.
#include <algorithm>
#include <cmath>
#include <complex>

#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {

std::vector<ProofStep> lemma_fim_step_labels() {
  const std::string p = "proof of Lemma lemma: FIM, ";
  return {
      {"lemma: FIM: step score", p + "grad log pi_theta(a|s) = [grad_{x^1} log pi_{x^1}; ...] (eq. pi1)", true},
      {"lemma: FIM: step blocks", p + "[F_i]_{j,l} = E[(1/H) sum_h psi_j psi_l^T]", true},
      {"lemma: FIM: step linearity", p + "E of the sum over h = the sum over h of E, term by term", true},
      {"lemma: FIM: step factor", p + "p(tau) = p(tau^{-h}) pi_theta(a^h|s^h), p(tau^{-h}) as printed", true},
      {"lemma: FIM: step product", p + "pi_theta(a^h|s^h) = prod_i pi_{x^i}(a_i^h|s^h)", true},
      {"lemma: FIM: step derivative", p + "pi_j d log pi_j/dx^j_alpha = d pi_j/dx^j_alpha", true},
      {"lemma: FIM: step exchange",
       p + "p(tau^{-h}) prod_{i != j,l} pi_i d pi_j d pi_l = d^2 p(tau)/dx^j_alpha dx^l_beta (line 8 to line 9)", true},
      {"lemma: FIM: chain", p + "the off-diagonal blocks of the first line = 0 (the last line)", true}};
}

namespace {

using Cplx = std::complex<double>;

/// Agent j's own softmax pi_j(.|s) from its block of theta, and its derivatives by the complex
/// step: dpi[j][(s A_j + a) A_j + b] = d pi_j(a|s)/d theta_[j](s, b).
struct AgentSoftmaxes {
  std::vector<std::vector<double>> pi, dpi;
};

AgentSoftmaxes agent_softmaxes(const std::vector<double>& theta, int S, const std::vector<tabular::ParamBlock>& blocks,
                               const std::vector<int>& sizes) {
  constexpr double kStep = 1e-30;  // Im f(x + i h)/h = f'(x) + O(h^2): exact in double for h = 1e-30
  AgentSoftmaxes out;
  for (std::size_t j = 0; j < sizes.size(); ++j) {
    const int Aj = sizes[j];
    std::vector<double> pi(static_cast<std::size_t>(S * Aj)), dpi(static_cast<std::size_t>(S * Aj * Aj));
    for (int s = 0; s < S; ++s)
      for (int b = -1; b < Aj; ++b) {  // b = -1: the real softmax; b >= 0: perturbed in coordinate b
        std::vector<Cplx> z(static_cast<std::size_t>(Aj));
        double m = -INFINITY;
        for (int a = 0; a < Aj; ++a) {
          z[static_cast<std::size_t>(a)] = theta[static_cast<std::size_t>(blocks[j].offset + s * Aj + a)];
          m = std::max(m, z[static_cast<std::size_t>(a)].real());
        }
        if (b >= 0) z[static_cast<std::size_t>(b)] += Cplx(0, kStep);
        Cplx sum = 0;
        for (auto& x : z) sum += (x = std::exp(x - m));
        for (int a = 0; a < Aj; ++a) {
          const Cplx p = z[static_cast<std::size_t>(a)] / sum;
          if (b < 0)
            pi[static_cast<std::size_t>(s * Aj + a)] = p.real();
          else
            dpi[static_cast<std::size_t>((s * Aj + a) * Aj + b)] = p.imag() / kStep;
        }
      }
    out.pi.push_back(std::move(pi));
    out.dpi.push_back(std::move(dpi));
  }
  return out;
}

/// The stacked per-agent score [psi_1; ...; psi_n] at (s, joint a), on the per-agent coordinates.
std::vector<double> stacked_score(const AgentSoftmaxes& ag, int s, int a,
                                  const std::vector<tabular::ParamBlock>& blocks, const std::vector<int>& sizes,
                                  int d) {
  std::vector<double> psi(static_cast<std::size_t>(d), 0.0);
  for (std::size_t j = 0; j < sizes.size(); ++j) {
    const int Aj = sizes[j], aj = local_action(a, sizes, j);
    for (int b = 0; b < Aj; ++b)
      psi[static_cast<std::size_t>(blocks[j].offset + s * Aj + b)] =
          (b == aj ? 1.0 : 0.0) - ag.pi[j][static_cast<std::size_t>(s * Aj + b)];
  }
  return psi;
}

/// The worst of a family of pointwise comparisons, by |lhs - rhs| / tolerance.
struct Worst {
  double ratio = -1, lhs = 0, rhs = 0, tol = 1;
  std::string where = "no trajectory";
  template <class At>
  void see(double l, double r, double t, const At& at) {
    const double q = std::abs(l - r) / t;
    if (q > ratio) {
      ratio = q;
      lhs = l;
      rhs = r;
      tol = t;
      where = at();
    }
  }
};

std::size_t at2(int r, int c, int n) { return static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + c; }

/// The policy's tables at one point: pi(a|s), the joint score (dj coordinates), the stacked
/// per-agent score (dl coordinates) and the Hessian of log pi(.|s) (dj x dj per state).
struct PolicyTables {
  int S = 0, A = 0, H = 0, dj = 0, dl = 0;
  std::vector<double> pi, js, ss, hess;
  std::vector<std::size_t> owner;  ///< the agent j whose block holds per-agent coordinate u
  const double* joint_score(int s, int a) const { return js.data() + at2(s * A + a, 0, dj); }
  const double* stacked(int s, int a) const { return ss.data() + at2(s * A + a, 0, dl); }
  double hessian(int s, int u, int w) const { return hess[static_cast<std::size_t>(s) * dj * dj + at2(u, w, dj)]; }
};

PolicyTables policy_tables(const ModelPoint& pt, const AgentSoftmaxes& ag,
                           const std::vector<tabular::ParamBlock>& blocks, const std::vector<int>& sizes, int dl) {
  const auto pol = pt.policy();
  const auto& par = pol.parametrization();
  PolicyTables t;
  t.S = pt.mdp.num_states();
  t.A = pt.mdp.num_actions();
  t.H = pt.mdp.horizon();
  t.dj = par.num_params();
  t.dl = dl;
  t.pi.resize(static_cast<std::size_t>(t.S * t.A));
  t.hess.assign(static_cast<std::size_t>(t.S) * t.dj * t.dj, 0.0);
  for (std::size_t j = 0; j < blocks.size(); ++j)
    t.owner.insert(t.owner.end(), static_cast<std::size_t>(blocks[j].size), j);
  for (int s = 0; s < t.S; ++s) {
    pol.probabilities(s, t.pi.data() + s * t.A);
    for (int a = 0; a < t.A; ++a) {
      const auto j = pol.score(s, a);
      t.js.insert(t.js.end(), j.begin(), j.end());
      const auto m = stacked_score(ag, s, a, blocks, sizes, dl);
      t.ss.insert(t.ss.end(), m.begin(), m.end());
    }
    const auto sup = par.support(s);
    const auto m = static_cast<int>(sup.size());
    std::vector<double> h(static_cast<std::size_t>(m * m));
    pol.local_log_prob_hessian(s, t.pi.data() + s * t.A, h.data());
    for (int x = 0; x < m; ++x)
      for (int y = 0; y < m; ++y)
        t.hess[static_cast<std::size_t>(s) * t.dj * t.dj + at2(sup[x], sup[y], t.dj)] = h[at2(x, y, m)];
  }
  return t;
}

/// Steps product, score and derivative: state by state, no trajectories.
void pointwise_steps(const ModelPoint& pt, const AgentSoftmaxes& ag, const std::vector<tabular::ParamBlock>& blocks,
                     const std::vector<int>& sizes, const PolicyTables& t, std::vector<CheckResult>& out) {
  int sumA = 0;
  for (int x : sizes) sumA += x;
  // A joint log-sum-exp over A terms, n local ones over A_j terms, a product of n factors.
  const double tol_p = rounding_tolerance(t.A + sumA + 2 * static_cast<double>(sizes.size()) + 4, 1.0);
  double dev_p = 0, dev_s = 0, dev_d = 0;
  std::string w_p = "all equal", w_s = w_p, w_d = w_p;
  for (int s = 0; s < t.S; ++s)
    for (int a = 0; a < t.A; ++a) {
      const double pi = t.pi[static_cast<std::size_t>(s * t.A + a)];
      double prod = 1;
      for (std::size_t j = 0; j < sizes.size(); ++j)
        prod *= ag.pi[j][static_cast<std::size_t>(s * sizes[j] + local_action(a, sizes, j))];
      const auto at = [&] { return "(s, a) = (" + std::to_string(s) + ", " + std::to_string(a) + ")"; };
      if (std::abs(pi - prod) > dev_p) {
        dev_p = std::abs(pi - prod);
        w_p = at() + ": pi = " + format_value(pi) + ", product = " + format_value(prod);
      }
      const double *joint = t.joint_score(s, a), *mine = t.stacked(s, a);
      for (int u = 0; u < t.dl; ++u) {
        if (std::abs(joint[u] - mine[u]) > dev_s) {
          dev_s = std::abs(joint[u] - mine[u]);
          w_s = at() + ", coordinate " + std::to_string(u) + ": " + format_value(joint[u]) + " against " +
                format_value(mine[u]);
        }
        // pi_j(a_j|s) times the joint score on agent j's coordinates at state s, against d pi_j.
        const std::size_t j = t.owner[static_cast<std::size_t>(u)];
        const int Aj = sizes[j], rel = u - blocks[j].offset;
        if (rel / Aj != s) continue;
        const int aj = local_action(a, sizes, j), b = rel % Aj;
        const double lhs = ag.pi[j][static_cast<std::size_t>(s * Aj + aj)] * joint[u];
        const double rhs = ag.dpi[j][static_cast<std::size_t>((s * Aj + aj) * Aj + b)];
        if (std::abs(lhs - rhs) > dev_d) {
          dev_d = std::abs(lhs - rhs);
          w_d = at() + ", agent " + std::to_string(j + 1) + ", b = " + std::to_string(b) + ": " + format_value(lhs) +
                " against " + format_value(rhs);
        }
      }
    }
  const auto labels = lemma_fim_step_labels();
  out.push_back(check_identity(labels[4].label, "max |pi_theta(a|s) - prod_i pi_i(a_i|s)|", dev_p, 0.0, tol_p,
                               pt.where + "; " + w_p));
  out.push_back(check_identity(labels[0].label, "max |joint score - stacked per-agent scores|", dev_s, 0.0, tol_p,
                               pt.where + "; " + w_s));
  // The complex step adds one rounding per operation of the local softmax: 2 A_j + 8.
  out.push_back(check_identity(labels[5].label, "max |pi_j psi_j - d pi_j (complex step)|", dev_d, 0.0,
                               tol_p + rounding_tolerance(2 * sumA + 8, 1.0), pt.where + "; " + w_d));
}

/// What one pass over the trajectories accumulates.
struct FimEnumeration {
  const ModelPoint& pt;
  const AgentSoftmaxes& ag;
  const std::vector<tabular::ParamBlock>& blocks;
  const std::vector<int>& sizes;
  const PolicyTables& t;
  std::vector<double> Fen, Cj, Eh;  ///< E[(1/H) sum_h psi psi^T] stacked; the same, joint scores; per h
  std::vector<double> L8;           ///< per h: sum_tau of line 8's integrand (cross-agent entries)
  Worst factor, exchange;
  long long N = 0;
  std::vector<double> S;  ///< sum_h joint score along the trajectory

  FimEnumeration(const ModelPoint& p, const AgentSoftmaxes& a, const std::vector<tabular::ParamBlock>& b,
                 const std::vector<int>& z, const PolicyTables& tb)
      : pt(p), ag(a), blocks(b), sizes(z), t(tb) {
    Fen.assign(at2(t.dl, 0, t.dl), 0.0);
    Cj = Fen;
    Eh.assign(static_cast<std::size_t>(t.H) * Fen.size(), 0.0);
    L8 = Eh;
    S.resize(static_cast<std::size_t>(t.dj));
  }

  void visit(const tabular::TrajectoryVisit& v) {
    ++N;
    const double p = v.probability;
    const int dl = t.dl, H = t.H;
    std::fill(S.begin(), S.end(), 0.0);
    for (int h = 0; h < H; ++h) {
      const double* sp = t.stacked(v.states[h], v.actions[h]);
      const double* jp = t.joint_score(v.states[h], v.actions[h]);
      for (int u = 0; u < t.dj; ++u) S[static_cast<std::size_t>(u)] += jp[u];
      for (int u = 0; u < dl; ++u)
        for (int w = 0; w < dl; ++w) {
          Eh[static_cast<std::size_t>(h) * Fen.size() + at2(u, w, dl)] += p * sp[u] * sp[w];
          Cj[at2(u, w, dl)] += p * jp[u] * jp[w] / H;
        }
    }
    for (int u = 0; u < dl; ++u)  // E[(1/H) sum_h psi psi^T]: the sum over h inside the expectation
      for (int w = 0; w < dl; ++w) {
        double x = 0;
        for (int h = 0; h < H; ++h) {
          const double* sp = t.stacked(v.states[h], v.actions[h]);
          x += sp[u] * sp[w];
        }
        Fen[at2(u, w, dl)] += p * x / H;
      }
    for (int h = 0; h < H; ++h) {
      // p(tau^{-h}) as printed: rho(s^0) prod_{h' != h} pi(a^h'|s^h') P(s^h'+1|s^h',a^h') P(s^h+1|s^h,a^h).
      double pm = pt.mdp.initial_distribution()[static_cast<std::size_t>(v.states[0])];
      for (int k = 0; k < H; ++k) {
        const int s = v.states[k], a = v.actions[k];
        pm *= pt.mdp.transition_probability(s, a, v.states[k + 1]) *
              (k == h ? 1.0 : t.pi[static_cast<std::size_t>(s * t.A + a)]);
      }
      const double pih = t.pi[static_cast<std::size_t>(v.states[h] * t.A + v.actions[h])];
      factor.see(p, pm * pih, rounding_tolerance(4 * H + 4, p),
                 [&] { return "h = " + std::to_string(h) + ", p(tau) = " + format_value(p); });
      exchange_at(v, h, pm);
    }
  }

  /// Line 8's integrand at step h against d^2 p(tau)/dx^j_u dx^l_w = p (S_u S_w + sum_h' Hess_uw).
  void exchange_at(const tabular::TrajectoryVisit& v, int h, double pm) {
    const int s = v.states[h], a = v.actions[h], H = t.H;
    const double p = v.probability;
    for (int u = 0; u < t.dl; ++u)
      for (int w = 0; w < t.dl; ++w) {
        const std::size_t j = t.owner[static_cast<std::size_t>(u)], l = t.owner[static_cast<std::size_t>(w)];
        if (j >= l) continue;
        const int Aj = sizes[j], Al = sizes[l], ru = u - blocks[j].offset, rw = w - blocks[l].offset;
        double lhs = 0;  // d pi_j and d pi_l vanish off state s^h's coordinates
        if (ru / Aj == s && rw / Al == s) {
          const int aj = local_action(a, sizes, j), al = local_action(a, sizes, l);
          lhs = pm * ag.dpi[j][static_cast<std::size_t>((s * Aj + aj) * Aj + ru % Aj)] *
                ag.dpi[l][static_cast<std::size_t>((s * Al + al) * Al + rw % Al)];
          for (std::size_t i = 0; i < sizes.size(); ++i)
            if (i != j && i != l) lhs *= ag.pi[i][static_cast<std::size_t>(s * sizes[i] + local_action(a, sizes, i))];
        }
        L8[static_cast<std::size_t>(h) * Fen.size() + at2(u, w, t.dl)] += lhs;
        double hs = 0;
        for (int k = 0; k < H; ++k) hs += t.hessian(v.states[k], u, w);
        const double rhs = p * (S[static_cast<std::size_t>(u)] * S[static_cast<std::size_t>(w)] + hs);
        // 4H + 4 roundings in p(tau^{-h}), 2 A_j + 8 in each complex step, H in S and in the Hessian sum.
        exchange.see(lhs, rhs, rounding_tolerance(6 * H + 2 * (Aj + Al) + 24, p * (H + 1) * (H + 1)), [&] {
          return "h = " + std::to_string(h) + ", p(tau) = " + format_value(p) +
                 ", relative gap |lhs - rhs|/p(tau) = " + format_value(std::abs(lhs - rhs) / p) + ", coordinates (" +
                 std::to_string(u) + ", " + std::to_string(w) + ") of agents (" + std::to_string(j + 1) + ", " +
                 std::to_string(l + 1) + "), s^h = " + std::to_string(s) + ", a^h = " + std::to_string(a);
        });
      }
  }
};

CheckResult from_worst(const std::string& label, const std::string& eq, const Worst& w, const std::string& where) {
  return check_identity(label, eq, w.lhs, w.rhs, w.tol, where + "; worst at " + w.where);
}

/// The verdicts of the enumeration: blocks and linearity against the DP (tabular::analyze),
/// factor (Structural), exchange, and the chain.
void trajectory_verdicts(const ModelPoint& pt, const FimEnumeration& e, std::vector<CheckResult>& out) {
  const auto labels = lemma_fim_step_labels();
  const auto& t = e.t;
  const auto an = tabular::analyze(pt.mdp, pt.policy(), {.gradient = false, .fisher = true});
  const auto Fv = an.fisher.to_dense();
  // The DP (B5): 8 (H (nnz + 8) + A) u, as `lemma: FIM`; the enumeration: N + 4H + 8 roundings
  // on a sum of |terms| <= 1 (|psi| entries are at most 1).
  const double nnz = static_cast<double>(pt.mdp.num_entries());
  const double tol_dp = 8.0 * (t.H * (nnz + 8) + t.A) * tol::kUnitRoundoff;
  const double tol_en = rounding_tolerance(static_cast<double>(e.N) + 4 * t.H + 8, 1.0);
  Worst blocks, lin, chain;
  std::vector<Worst> line8(static_cast<std::size_t>(t.H));
  const std::string where = pt.where + ", " + std::to_string(e.N) + " trajectories";
  for (int u = 0; u < t.dl; ++u)
    for (int w = 0; w < t.dl; ++w) {
      const auto at = [&] { return "entry (" + std::to_string(u) + ", " + std::to_string(w) + ")"; };
      blocks.see(Fv[at2(u, w, t.dj)], e.Fen[at2(u, w, t.dl)], tol_dp + tol_en, at);
      if (t.owner[static_cast<std::size_t>(u)] != t.owner[static_cast<std::size_t>(w)]) {
        chain.see(e.Cj[at2(u, w, t.dl)], 0.0, tol_en, at);
        for (int h = 0; h < t.H; ++h)  // line 8's integrand, integrated: the value of line 9 (0), each h
          line8[static_cast<std::size_t>(h)].see(e.L8[static_cast<std::size_t>(h) * e.Fen.size() + at2(u, w, t.dl)],
                                                 0.0, tol_en, at);
      }
      for (int h = 0; h < t.H; ++h) {
        double m = 0;  // the DP marginal at h: sum_s d_h(s) sum_a pi(a|s) psi psi^T
        for (int s = 0; s < t.S; ++s)
          for (int a = 0; a < t.A; ++a)
            m += an.state_distributions[static_cast<std::size_t>(h)][static_cast<std::size_t>(s)] *
                 t.pi[static_cast<std::size_t>(s * t.A + a)] * t.stacked(s, a)[u] * t.stacked(s, a)[w];
        lin.see(e.Eh[static_cast<std::size_t>(h) * e.Fen.size() + at2(u, w, t.dl)], m, tol_dp + tol_en,
                [&] { return at() + ", h = " + std::to_string(h); });
      }
    }
  out.push_back(
      from_worst(labels[1].label, "exact F (B5) against the enumeration with stacked per-agent scores", blocks, where));
  out.push_back(as_structural(
      from_worst(labels[2].label, "E[psi(h) psi(h)^T] by enumeration against the DP marginal at h", lin, where),
      "linearity of expectation: true for every model (evaluated as the enumeration against the DP marginals)"));
  out.push_back(
      as_structural(from_worst(labels[3].label, "p(tau) against p(tau^{-h}) pi(a^h|s^h)", e.factor, where),
                    "a rearrangement of the factors of eq. dist of tau: true for every trajectory and every h"));
  out.push_back(from_worst(labels[6].label,
                           "line 8's integrand against d^2 p(tau)/dx^j dx^l (the differentiation it writes), "
                           "pointwise in tau",
                           e.exchange, where));
  out.push_back(from_worst(labels[7].label, "the first line's off-diagonal entries (joint scores, enumeration) = 0",
                           chain, where));
  for (int h = 0; h < t.H; ++h)
    out.push_back(from_worst(labels[7].label,
                             "line 8's integrand summed over tau = 0 (the value of line 9), h = " + std::to_string(h),
                             line8[static_cast<std::size_t>(h)], where));
}

}  // namespace

std::vector<CheckResult> check_lemma_fim_steps(const ModelPoint& pt, const std::vector<tabular::ParamBlock>& blocks,
                                               const std::vector<int>& sizes) {
  constexpr long long kMaxTrajectories = 200'000;  // 40000 for the suite's tiny cooperative navigation
  int dl = 0;
  for (const auto& b : blocks) dl += b.size;
  const auto ag = agent_softmaxes(pt.theta, pt.mdp.num_states(), blocks, sizes);
  std::vector<CheckResult> out;
  const auto tables = policy_tables(pt, ag, blocks, sizes, dl);
  pointwise_steps(pt, ag, blocks, sizes, tables, out);
  FimEnumeration e(pt, ag, blocks, sizes, tables);
  try {
    tabular::for_each_trajectory(
        pt.mdp, pt.policy(), [&e](const tabular::TrajectoryVisit& v) { e.visit(v); }, kMaxTrajectories);
  } catch (const InvalidInput&) {
    for (std::size_t k : {1, 2, 3, 6, 7}) {
      const auto st = lemma_fim_step_labels()[k];
      auto na = not_applicable(st.label, st.reference, CheckKind::Identity,
                               pt.where + ": more than " + std::to_string(kMaxTrajectories) + " trajectories");
      out.push_back(k == 2 || k == 3 ? as_structural(std::move(na), "true for every model") : std::move(na));
    }
    return out;
  }
  trajectory_verdicts(pt, e, out);
  return out;
}

}  // namespace mdnpg::proofs_checks

// Shared inputs of the model checks (model_checks.hpp): evaluation points from the suite runs and
// from tiny enumerable models, the conversion of an enumerated trajectory to lib's Trajectory,
// and the weighted first-moment DP (NOTATION.md B8, first moment) used where enumeration is too big.
#include <algorithm>
#include <cmath>

#include "mdnpg/core/estimators.hpp"
#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::proofs_checks {
namespace {

std::vector<int> spread(int count, int max_pick) {
  std::vector<int> ks;
  if (count <= 0) return ks;
  const int m = std::min(count, std::max(max_pick, 1));
  for (int j = 0; j < m; ++j) ks.push_back(m == 1 ? 0 : static_cast<int>(std::lround(j * (count - 1.0) / (m - 1.0))));
  ks.erase(std::unique(ks.begin(), ks.end()), ks.end());
  return ks;
}

std::vector<double> column(const Eigen::MatrixXd& X, int i) {
  return std::vector<double>(X.col(i).data(), X.col(i).data() + X.rows());
}

tabular::TabularMdp tiny_garnet(std::uint64_t seed) {
  return tabular::garnet({.num_states = 3,
                          .num_actions = 2,
                          .branching = 2,
                          .gamma = 0.9,
                          .horizon = 4,
                          .reward_on_next_state = true,
                          .seed = seed});
}

}  // namespace

Eigen::MatrixXd dense_fisher(const tabular::BlockFisher<double>& F) {
  const auto v = F.to_dense();
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data(), F.dim,
                                                                                                  F.dim);
}

std::vector<ModelPoint> run_points(const RunInstance& r, int max_iterates) {
  std::vector<ModelPoint> pts;
  const int n = static_cast<int>(r.models.mdps.size());
  for (int k : spread(static_cast<int>(r.states.size()), max_iterates))
    for (int i = 0; i < n; ++i)
      pts.push_back({r.models.mdps[static_cast<std::size_t>(i)], r.models.parametrization,
                     column(r.states[static_cast<std::size_t>(k)].theta, i),
                     r.description + "; agent " + std::to_string(i) +
                         ", t = " + std::to_string(r.states[static_cast<std::size_t>(k)].t)});
  return pts;
}

std::vector<ModelPair> run_pairs(const RunInstance& r, int max_steps) {
  std::vector<ModelPair> prs;
  const int n = static_cast<int>(r.models.mdps.size());
  for (int k : spread(static_cast<int>(r.states.size()), max_steps)) {
    const auto& next =
        k + 1 < static_cast<int>(r.states.size()) ? r.states[static_cast<std::size_t>(k) + 1].theta : r.theta_final;
    for (int i = 0; i < n; ++i)
      prs.push_back({r.models.mdps[static_cast<std::size_t>(i)], r.models.parametrization,
                     column(r.states[static_cast<std::size_t>(k)].theta, i), column(next, i),
                     r.description + "; agent " + std::to_string(i) +
                         ", (theta^t, theta^{t+1}) at t = " + std::to_string(r.states[static_cast<std::size_t>(k)].t)});
  }
  return prs;
}

std::vector<ModelPoint> tiny_points(std::uint64_t seed, int count) {
  std::vector<ModelPoint> pts;
  const auto param = tabular::SoftmaxParametrization::tabular(3, 2);
  for (int k = 0; k < count; ++k) {
    const auto s = derive_seed(seed, 7000 + static_cast<std::uint64_t>(k));
    Rng rng(derive_seed(s, 1));
    std::vector<double> th(6);
    for (auto& x : th) x = rng.normal();
    pts.push_back({tiny_garnet(s), param, th,
                   "tiny garnet(S=3,A=2,b=2,H=4,gamma=0.9, seed=" + std::to_string(s) + "), theta ~ N(0,I) from seed"});
  }
  return pts;
}

std::vector<ModelPair> tiny_pairs(std::uint64_t seed, int count, double step) {
  std::vector<ModelPair> prs;
  for (auto& p : tiny_points(seed, count)) {
    Rng rng(derive_seed(seed, 9000 + prs.size()));
    std::vector<double> nw = p.theta;
    double nrm = 0;
    std::vector<double> u(nw.size());
    for (auto& x : u) {
      x = rng.normal();
      nrm += x * x;
    }
    for (std::size_t j = 0; j < nw.size(); ++j) nw[j] += step * u[j] / std::sqrt(nrm);
    prs.push_back({p.mdp, p.param, p.theta, nw, p.where + ", theta_new = theta_old + " + format_value(step) + " u"});
  }
  return prs;
}

RunInstance tiny_run(std::uint64_t seed) {
  core::AgentModels m;
  for (int i = 0; i < 3; ++i) m.mdps.push_back(tiny_garnet(derive_seed(seed, 8000 + static_cast<std::uint64_t>(i))));
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  // On 3 agents the ring's (I + A)/3 is J/3 (rho = 0, no consensus error); the lazy ring (2I + A)/4
  // has rho = 1/4.
  Eigen::MatrixXd W(3, 3);
  W << 0.5, 0.25, 0.25, 0.25, 0.5, 0.25, 0.25, 0.25, 0.5;
  core::MdnpgOptions o;
  o.iterations = 6;
  o.step_size = 0.5;
  o.momentum = 0.3;
  o.baseline = 0.25;
  o.preconditioner.damping = 0.1;
  o.seed = derive_seed(seed, 8100);
  return make_run_instance(
      m, W, o, std::vector<double>(6, 0.0),
      "3 tiny garnets(S=3,A=2,b=2,H=4,gamma=0.9) on the lazy 3-ring W = (2I + A)/4, eta=0.5, beta=0.3, b=0.25, "
      "T=6, eps=0.1, seed=" +
          std::to_string(o.seed));
}

core::Trajectory to_trajectory(const tabular::TrajectoryVisit& v) {
  core::Trajectory t;
  t.states.assign(v.states.begin(), v.states.end());
  t.actions.assign(v.actions.begin(), v.actions.end());
  t.rewards.assign(v.rewards.begin(), v.rewards.end());
  return t;
}

GradientEstimator reinforce_estimator() {
  return [](const core::Trajectory& tau, const tabular::SoftmaxPolicy<double>& p, double gamma, double b) {
    return core::reinforce_gradient(tau, p, gamma, b);
  };
}

std::vector<double> weighted_score_return_mean(const tabular::TabularMdp& mdp,
                                               const tabular::SoftmaxPolicy<double>& sampling,
                                               const tabular::SoftmaxPolicy<double>& score,
                                               const tabular::SoftmaxPolicy<double>* weight, double baseline) {
  const int S = mdp.num_states(), A = mdp.num_actions(), H = mdp.horizon();
  const auto d = static_cast<std::size_t>(score.num_params());
  const auto& param = score.parametrization();
  // Per state: a0 = E[w 1{s_h=s}], a1 = E[w 1 R_h], B0 = E[w 1 S_h], B1 = E[w 1 S_h R_h].
  std::vector<double> a0(static_cast<std::size_t>(S)), a1(a0.size());
  std::vector<double> B0(static_cast<std::size_t>(S) * d, 0.0), B1(B0.size(), 0.0);
  for (int s = 0; s < S; ++s) a0[static_cast<std::size_t>(s)] = mdp.initial_distribution()[static_cast<std::size_t>(s)];
  std::vector<double> ps(static_cast<std::size_t>(A)), lps(ps.size()), lpw(ps.size()), pc(ps.size()), psi;
  double g = 1.0;
  for (int h = 0; h < H; ++h) {
    std::vector<double> n0(a0.size(), 0.0), n1(a0.size(), 0.0), N0(B0.size(), 0.0), N1(B0.size(), 0.0);
    for (int s = 0; s < S; ++s) {
      const auto su = static_cast<std::size_t>(s);
      if (a0[su] == 0.0) continue;
      sampling.log_probabilities(s, lps.data());
      if (weight) weight->log_probabilities(s, lpw.data());
      score.probabilities(s, pc.data());
      const auto I = param.support(s);
      psi.resize(I.size());
      for (int a = 0; a < A; ++a) {
        const auto au = static_cast<std::size_t>(a);
        // pi_sampling(a|s) times the per-step ratio pi_weight/pi_sampling, as the estimator defines it.
        const double q = std::exp(lps[au]) * (weight ? std::exp(lpw[au] - lps[au]) : 1.0);
        if (q == 0.0) continue;
        score.local_score(s, a, pc.data(), psi.data());
        for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k) {
          const double w = q * mdp.probability(k);
          const double rinc = g * mdp.reward(k);
          const auto t = static_cast<std::size_t>(mdp.next_state(k));
          n0[t] += w * a0[su];
          n1[t] += w * (a1[su] + rinc * a0[su]);
          double* N0t = N0.data() + t * d;
          double* N1t = N1.data() + t * d;
          const double* B0s = B0.data() + su * d;
          const double* B1s = B1.data() + su * d;
          for (std::size_t j = 0; j < d; ++j) {
            N0t[j] += w * B0s[j];
            N1t[j] += w * (B1s[j] + rinc * B0s[j]);
          }
          for (std::size_t m = 0; m < I.size(); ++m) {
            const auto j = static_cast<std::size_t>(I[m]);
            N0t[j] += w * psi[m] * a0[su];
            N1t[j] += w * psi[m] * (a1[su] + rinc * a0[su]);
          }
        }
      }
    }
    a0.swap(n0);
    a1.swap(n1);
    B0.swap(N0);
    B1.swap(N1);
    g *= mdp.gamma();
  }
  std::vector<double> mean(d, 0.0);
  for (std::size_t s = 0; s < static_cast<std::size_t>(S); ++s)
    for (std::size_t j = 0; j < d; ++j) mean[j] += B1[s * d + j] - baseline * B0[s * d + j];
  return mean;
}

}  // namespace mdnpg::proofs_checks

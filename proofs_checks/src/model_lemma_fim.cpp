// `lemma: FIM` (eq. `eq: lemmafim`, Section 2.1.3).
//   In collaborative RL (product policy eq. `eq: pi1`), F_i(theta_i) = diag(F_i(theta_[1]), ..., F_i(theta_[n]))
//   with F_i(theta_[j]) = (1/H) E[sum_h grad log pi_[j](a_j^h|s^h) grad log pi_[j](a_j^h|s^h)^T].
// Computed per point: the exact Fisher over joint actions (B5 with the concatenated score,
// tabular::fisher_information_horizon_averaged, dense), split into the agents' coordinate blocks:
//   - the max |entry| of the off-diagonal blocks (j != k) against the rounding tolerance
//     8 (H (nnz + 8) + |A|) u (B5's layers and the sum over joint actions);
//   - the diagonal blocks against sum_s c_s (diag m_j(s) - m_j(s) m_j(s)^T), m_j(s) the marginal law
//     of a_j under pi(.|s) and c_s = (1/H) sum_h d_h(s) (tabular::analyze), which is eq. lemmafim for
//     a product policy (pi_[j] is then the marginal).
// Negative control (coupled_joint_softmax): a joint softmax that is not a product,
// pi(a|s) ∝ exp(sum_j theta_[j](s, a_j) + c [a_1 = ... = a_n]), parametrised by the same per-agent
// coordinates plus one interaction coordinate (value c). Its score on the per-agent coordinates is
// e_{a_j} - m_j (as for the product), so the diagonal blocks still match the marginal formula, but
// the local actions are dependent under pi(.|s), so the cross blocks Cov(e_{a_j}, e_{a_k}) are
// non-zero: the lemma's block structure is a consequence of the product form, and the check sees
// it. What it cannot show: nothing about the paper's preconditioner using the block form.
#include <algorithm>
#include <cmath>

#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {

int local_action(int joint, const std::vector<int>& sizes, std::size_t j) {
  int div = 1;
  for (std::size_t k = j + 1; k < sizes.size(); ++k) div *= sizes[k];
  return (joint / div) % sizes[j];
}

ModelPoint coupled_joint_softmax(const tabular::TabularMdp& joint, const std::vector<int>& action_sizes,
                                 const std::vector<double>& per_agent_theta, double c) {
  const int S = joint.num_states(), A = joint.num_actions();
  int dloc = 0;
  std::vector<int> off;
  for (int a : action_sizes) {
    off.push_back(dloc);
    dloc += S * a;
  }
  const int k = dloc + 1;
  std::vector<double> feat(static_cast<std::size_t>(S) * static_cast<std::size_t>(A) * static_cast<std::size_t>(k),
                           0.0);
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a) {
      const std::size_t base =
          (static_cast<std::size_t>(s) * static_cast<std::size_t>(A) + static_cast<std::size_t>(a)) *
          static_cast<std::size_t>(k);
      bool equal = true;
      const int a0 = local_action(a, action_sizes, 0);
      for (std::size_t j = 0; j < action_sizes.size(); ++j) {
        const int aj = local_action(a, action_sizes, j);
        equal = equal && aj == a0;
        feat[base + static_cast<std::size_t>(off[j] + s * action_sizes[j] + aj)] = 1.0;
      }
      feat[base + static_cast<std::size_t>(dloc)] = equal ? 1.0 : 0.0;
    }
  auto th = per_agent_theta;
  th.push_back(c);
  return {
      joint, tabular::SoftmaxParametrization::log_linear(S, A, k, feat), th,
      joint.name() + ": coupled joint softmax exp(sum_j theta_[j](s,a_j) + " + format_value(c) + " [a_1 = ... = a_n])"};
}

namespace {
/// check_lemma_fim from the point's analysis `an` (its Fisher and occupancies).
std::vector<CheckResult> lemma_fim_of(const ModelPoint& pt, const tabular::ExactAnalysis<double>& an,
                                      const std::vector<tabular::ParamBlock>& blocks,
                                      const std::vector<int>& action_sizes) {
  const std::string label = "lemma: FIM";
  const auto pol = pt.policy();
  const auto Fv = an.fisher.to_dense();
  const auto d = static_cast<Eigen::Index>(an.fisher.dim);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> F(Fv.data(), d, d);
  const int S = pt.mdp.num_states(), A = pt.mdp.num_actions(), H = pt.mdp.horizon();
  const double tol = 8.0 * (H * (static_cast<double>(pt.mdp.num_entries()) + 8) + A) * tol::kUnitRoundoff;
  double off = 0, maxentry = F.cwiseAbs().maxCoeff();
  std::string where_off;
  for (std::size_t j = 0; j < blocks.size(); ++j)
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      if (j == k) continue;
      const double m =
          F.block(blocks[j].offset, blocks[k].offset, blocks[j].size, blocks[k].size).cwiseAbs().maxCoeff();
      if (m > off) {
        off = m;
        where_off = "blocks (" + std::to_string(j + 1) + ", " + std::to_string(k + 1) + ")";
      }
    }
  std::vector<CheckResult> out;
  out.push_back(
      check_identity(label, "F_i(theta_i) is block diagonal over agents: max |off-block entry| = 0", off, 0.0, tol,
                     pt.where + "; " + (where_off.empty() ? "all off-blocks zero" : "largest in " + where_off) +
                         "; max |entry of F| = " + format_value(maxentry)));
  // Diagonal blocks vs eq. lemmafim with the marginals of pi(.|s).
  std::vector<double> pi(static_cast<std::size_t>(A));
  double dev = 0;
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    const int Aj = action_sizes[j];
    Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(blocks[j].size, blocks[j].size);
    for (int s = 0; s < S; ++s) {
      pol.probabilities(s, pi.data());
      Eigen::VectorXd m = Eigen::VectorXd::Zero(Aj);
      for (int a = 0; a < A; ++a) m(local_action(a, action_sizes, j)) += pi[static_cast<std::size_t>(a)];
      const Eigen::MatrixXd cov = Eigen::MatrixXd(m.asDiagonal()) - m * m.transpose();
      ref.block(s * Aj, s * Aj, Aj, Aj) += an.average_occupancy[static_cast<std::size_t>(s)] * cov;
    }
    dev = std::max(
        dev, (F.block(blocks[j].offset, blocks[j].offset, blocks[j].size, blocks[j].size) - ref).cwiseAbs().maxCoeff());
  }
  out.push_back(check_identity(
      label, "diagonal blocks = (1/H) E[sum_h grad log pi_j grad log pi_j^T] (eq: lemmafim), max |deviation|", dev, 0.0,
      2 * tol, pt.where));
  return out;
}

tabular::ExactAnalysis<double> fisher_analysis(const ModelPoint& pt) {
  return tabular::analyze(pt.mdp, pt.policy(), {.gradient = false, .fisher = true, .keep_state_distributions = false});
}
}  // namespace

std::vector<CheckResult> check_lemma_fim(const ModelPoint& pt, const std::vector<tabular::ParamBlock>& blocks,
                                         const std::vector<int>& action_sizes) {
  return lemma_fim_of(pt, fisher_analysis(pt), blocks, action_sizes);
}

std::vector<CheckResult> check_lemma_fim_factored(const tabular::FactoredModel& model,
                                                  const tabular::FactoredModel& pairs_of,
                                                  const std::vector<double>& theta, const std::string& where) {
  std::vector<CheckResult> out;
  const int A = model.num_actions(), H = model.horizon();
  const int d = model.parametrization()->num_params();
  // Route 1: the factored Fisher, blockdiag_j F_j from the agents' own chains.
  const tabular::SoftmaxPolicy<double> pol(model.parametrization(), theta);
  const auto factored = tabular::analyze_agent(model, 0, pol, {false, true, false}).fisher.to_dense();
  // Route 2: each pair chain's Fisher under the product policy (check_lemma_fim on it), its
  // diagonal blocks folded onto the local parameters: agent i's block at pair state (s_i, s_j)
  // summed over s_j is c_{s_i} (diag pi_i - pi_i pi_i^T) with c the pair chain's marginal
  // occupancy of s_i, which the factored route takes from agent i's own chain.
  double dev = 0, scale = 0;
  std::string where_dev;
  for (int k = 0; k < static_cast<int>(pairs_of.pairs().size()); ++k) {
    const auto& pt = pairs_of.pairs()[static_cast<std::size_t>(k)];
    const auto& pm = pairs_of.pair_mdp(k, false);
    const std::string pair = "pair (" + std::to_string(pt.i) + ", " + std::to_string(pt.j) + ")";
    const ModelPoint p{pm, pairs_of.pair_parametrization(k), tabular::pair_parameters(pairs_of, k, theta),
                       where + ", " + pair + " chain"};
    const auto an = fisher_analysis(p);
    const auto per_pair = lemma_fim_of(p, an, p.param->agent_blocks(), p.param->action_sizes());
    out.insert(out.end(), per_pair.begin(), per_pair.end());
    // Fold: agent i's (i, i) block at pair state (s_i, s_j) summed over s_j; likewise for agent j.
    // Position x < A of a pair state's block is agent i's action x, position A + x agent j's.
    const int Sj = pairs_of.local(pt.j).num_states();
    std::vector<double> folded(static_cast<std::size_t>(d) * d, 0.0);
    for (const auto& blk : an.fisher.blocks) {
      const int si = blk.state / Sj, sj = blk.state % Sj;
      const auto local = [&](std::size_t x) {
        const int a = static_cast<int>(x);
        return a < A ? (model.state_offset(pt.i) + si) * A + a : (model.state_offset(pt.j) + sj) * A + a - A;
      };
      const std::size_t m = blk.index.size();
      for (std::size_t x = 0; x < m; ++x)
        for (std::size_t y = 0; y < m; ++y)
          if ((x < static_cast<std::size_t>(A)) == (y < static_cast<std::size_t>(A)))  // cross blocks: lemma_fim_of
            folded[static_cast<std::size_t>(local(x)) * d + static_cast<std::size_t>(local(y))] +=
                blk.matrix[x * m + y];
    }
    for (int agent : {pt.i, pt.j}) {
      const auto b = model.parametrization()->agent_blocks()[static_cast<std::size_t>(agent)];
      for (int x = b.offset; x < b.offset + b.size; ++x)
        for (int y = b.offset; y < b.offset + b.size; ++y) {
          const std::size_t q = static_cast<std::size_t>(x) * d + y;
          scale = std::max(scale, std::abs(factored[q]));
          if (std::abs(folded[q] - factored[q]) > dev) {
            dev = std::abs(folded[q] - factored[q]);
            where_dev = "agent " + std::to_string(agent) + " from " + pair;
          }
        }
    }
  }
  // Rounding: both routes are B5's occupancy-weighted covariances after H forward layers over rows
  // of at most A^2 * 4 entries (pair chains) and a sum over the S_k states folded: the bound of
  // check_lemma_fim, 8 (H (nnz + 8) + A^2) u, with nnz the largest pair chain's entries.
  double nnz = 0;
  for (int k = 0; k < static_cast<int>(pairs_of.pairs().size()); ++k)
    nnz = std::max(nnz, static_cast<double>(pairs_of.pair_mdp(k, false).num_entries()));
  const double tol = 8.0 * (H * (nnz + 8) + A * A) * tol::kUnitRoundoff;
  out.push_back(check_identity(
      "lemma: FIM",
      "factored F = blockdiag_j F_j (own chains) against the pair chains' folded diagonal "
      "blocks, max |deviation|",
      dev, 0.0, tol,
      where + (where_dev.empty() ? "" : "; largest at " + where_dev) + "; max |entry of F| = " + format_value(scale)));
  return out;
}

}  // namespace mdnpg::proofs_checks

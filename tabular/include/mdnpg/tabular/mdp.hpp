// TabularMdp: a finite-horizon discounted MDP <S, A, P, r, gamma, H, rho0> (paper §1, eqs.
// `eq: rleq1`, `dist of tau`), with transitions stored sparsely (CSR over (s, a) rows).
// This is model data, kept in double (the precision it is read in); the exact calculus
// (exact.hpp) is templated on the scalar type and converts on the fly.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

/// The accessors of the exact calculus' inner loops (a row's entries, a policy row), inlined in
/// every build: clang's -O1 of the sanitizer build leaves them as calls, which made them three
/// quarters of the sanitized test suite's time (perf: row, row_end, row_begin, next_state,
/// probability in a multi-task experiment), 100 times the release build's.
#if defined(__GNUC__)
#define MDNPG_HOT [[gnu::always_inline]] inline
#else
#define MDNPG_HOT inline
#endif

namespace mdnpg::tabular {

/// Range of the rewards present in the model (only transitions of positive probability count).
/// The paper assumes r in [-1, 1] (§1); `within_paper_range` says whether that holds.
struct RewardRange {
  double min = 0.0;
  double max = 0.0;
  bool within_paper_range() const { return min >= -1.0 && max <= 1.0; }
};

/// The sparse transition structure shared by MDPs that differ only in their rewards (the agents
/// of a collaborative model). Row (s, a) is entries [offset[s*A+a], offset[s*A+a+1]).
struct SparseDynamics {
  int num_states = 0;
  int num_actions = 0;
  std::vector<std::int64_t> offset;  ///< S*A + 1 row offsets
  std::vector<std::int32_t> next;    ///< next state s' of each entry (sorted within a row)
  std::vector<double> prob;          ///< P(s'|s,a) > 0 of each entry
};

class TabularMdp {
 public:
  /// One stored transition entry.
  struct Entry {
    int next;
    double prob;
    double reward;  ///< r(s, a, s')
  };

  TabularMdp() = default;

  MDNPG_HOT int num_states() const { return dyn_->num_states; }
  MDNPG_HOT int num_actions() const { return dyn_->num_actions; }
  /// Discount gamma in [0, 1].
  double gamma() const { return gamma_; }
  /// Horizon H >= 1: a trajectory has H actions and H + 1 states.
  int horizon() const { return horizon_; }
  const std::string& name() const { return name_; }
  /// rho0, the initial-state distribution (the paper's rho(s0); `rho0` in code, see NOTATION.md).
  const std::vector<double>& initial_distribution() const { return rho0_; }

  MDNPG_HOT std::int64_t row_begin(int s, int a) const { return dyn_->offset[row(s, a)]; }
  MDNPG_HOT std::int64_t row_end(int s, int a) const { return dyn_->offset[row(s, a) + 1]; }
  MDNPG_HOT int next_state(std::int64_t k) const { return dyn_->next[static_cast<std::size_t>(k)]; }
  MDNPG_HOT double probability(std::int64_t k) const { return dyn_->prob[static_cast<std::size_t>(k)]; }
  MDNPG_HOT double reward(std::int64_t k) const { return (*reward_)[static_cast<std::size_t>(k)]; }
  std::int64_t num_entries() const { return static_cast<std::int64_t>(dyn_->next.size()); }

  /// rbar(s, a) = sum_s' P(s'|s,a) r(s,a,s')  (NOTATION.md B3).
  double expected_reward(int s, int a) const;
  /// P(s'|s,a), 0 where no entry is stored. O(log nnz(row)).
  double transition_probability(int s, int a, int s_next) const;
  /// r(s,a,s') for a stored entry, 0 otherwise.
  double transition_reward(int s, int a, int s_next) const;
  /// True when some row has entries with different rewards, i.e. r genuinely depends on s'.
  bool reward_depends_on_next_state() const;
  RewardRange reward_range() const;

  const std::shared_ptr<const SparseDynamics>& dynamics() const { return dyn_; }
  const std::vector<double>& entry_rewards() const { return *reward_; }

  /// The same dynamics, rho0, gamma and H with other per-entry rewards (one per stored entry,
  /// finite; checked). Used for the agents of a collaborative model, which share P.
  TabularMdp with_rewards(std::vector<double> entry_rewards, std::string name,
                          const std::string& source = "rewards") const;
  /// The same dynamics, rewards, gamma and H with another rho0 (size S, entries in [0, 1],
  /// summing to 1 within tol::probability_sum(S); checked). Shares the dynamics.
  TabularMdp with_initial_distribution(std::vector<double> rho0, const std::string& source = "rho0") const;
  /// The same MDP with another horizon (H >= 1) or discount (in [0, 1]).
  TabularMdp with_horizon(int horizon) const;
  TabularMdp with_gamma(double gamma) const;
  /// The same MDP with every reward multiplied by `scale` (finite, > 0).
  TabularMdp with_reward_scale(double scale) const;

  friend class MdpBuilder;

 private:
  MDNPG_HOT std::size_t row(int s, int a) const {
    return static_cast<std::size_t>(s) * static_cast<std::size_t>(dyn_->num_actions) + static_cast<std::size_t>(a);
  }
  std::shared_ptr<const SparseDynamics> dyn_;
  std::shared_ptr<const std::vector<double>> reward_;
  std::vector<double> rho0_;
  double gamma_ = 0.0;
  int horizon_ = 1;
  std::string name_;
};

/// Builds and validates a TabularMdp. Every check names `source` (a file or generator), the
/// field, the index, the value and the constraint (InvalidInput). Validation:
///  - S >= 1, A >= 1, indices in range;
///  - P(s'|s,a) finite and in [0, 1]; each row (s, a) present and summing to 1 within
///    tol::probability_sum(k) (k = entries given in the row);
///  - rewards finite; rho0 of size S, entries in [0, 1], summing to 1 within the same tolerance;
///  - gamma in [0, 1]; H >= 1.
/// Zero-probability entries are dropped (their rewards are never collected), duplicates of
/// (s, a, s') are rejected.
class MdpBuilder {
 public:
  MdpBuilder(int num_states, int num_actions, std::string source = "model");
  /// Adds P(s'|s,a) = p with reward r(s,a,s') = r.
  MdpBuilder& add(int s, int a, int s_next, double p, double r);
  MdpBuilder& initial_distribution(std::vector<double> rho0);
  MdpBuilder& gamma(double g);
  MdpBuilder& horizon(int h);
  MdpBuilder& name(std::string n);
  /// Field names used in messages (the JSON model keys by default).
  MdpBuilder& field_names(std::string transitions, std::string rewards);
  TabularMdp build() const;

 private:
  struct Raw {
    int s, a, s_next;
    double p, r;
  };
  int S_, A_;
  std::string source_, name_;
  std::string f_trans_ = "transitions", f_rew_ = "rewards";
  std::vector<Raw> raw_;
  std::vector<double> rho0_;
  bool has_rho0_ = false;
  double gamma_ = -1.0;
  int horizon_ = 0;
};

/// Dense constructor: P is S*A*S (index (s*A + a)*S + s'); rewards are S*A (r(s,a)) or S*A*S
/// (r(s,a,s')), chosen by their size.
TabularMdp mdp_from_dense(int S, int A, const std::vector<double>& P, const std::vector<double>& rewards,
                          const std::vector<double>& rho0, double gamma, int horizon, std::string name,
                          std::string source);

}  // namespace mdnpg::tabular

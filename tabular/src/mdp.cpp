#include "mdnpg/tabular/mdp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/memory.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::tabular {
namespace {
/// rho0 of an MDP with S states: S entries, each a probability, summing to 1 within
/// tol::probability_sum(S) (InvalidInput naming `source`, the field, the index and the value).
void validate_initial_distribution(const std::string& source, const std::vector<double>& rho0, int S) {
  if (rho0.size() != static_cast<std::size_t>(S))
    throw InvalidInput(source, "initial_distribution", "", "size " + std::to_string(rho0.size()),
                       "size num_states = " + std::to_string(S));
  double rs = 0.0;
  for (std::size_t s = 0; s < rho0.size(); ++s) {
    if (!std::isfinite(rho0[s]) || rho0[s] < 0.0 || rho0[s] > 1.0)
      throw InvalidInput(source, "initial_distribution", format_index({static_cast<long long>(s)}),
                         format_value(rho0[s]), "a probability: finite and in [0, 1]");
    rs += rho0[s];
  }
  const double tol0 = tol::probability_sum(rho0.size());
  if (!(std::abs(rs - 1.0) <= tol0))
    throw InvalidInput(source, "initial_distribution", " sum", format_value(rs),
                       "sum_s rho0(s) = 1 within " + format_value(tol0));
}
}  // namespace

double TabularMdp::expected_reward(int s, int a) const {
  double r = 0.0;
  for (auto k = row_begin(s, a); k < row_end(s, a); ++k) r += probability(k) * reward(k);
  return r;
}

double TabularMdp::transition_probability(int s, int a, int s_next) const {
  const auto b = dyn_->next.begin() + row_begin(s, a), e = dyn_->next.begin() + row_end(s, a);
  auto it = std::lower_bound(b, e, s_next);
  return (it != e && *it == s_next) ? dyn_->prob[static_cast<std::size_t>(it - dyn_->next.begin())] : 0.0;
}

double TabularMdp::transition_reward(int s, int a, int s_next) const {
  const auto b = dyn_->next.begin() + row_begin(s, a), e = dyn_->next.begin() + row_end(s, a);
  auto it = std::lower_bound(b, e, s_next);
  return (it != e && *it == s_next) ? (*reward_)[static_cast<std::size_t>(it - dyn_->next.begin())] : 0.0;
}

bool TabularMdp::reward_depends_on_next_state() const {
  for (int s = 0; s < num_states(); ++s)
    for (int a = 0; a < num_actions(); ++a)
      for (auto k = row_begin(s, a) + 1; k < row_end(s, a); ++k)
        if (reward(k) != reward(row_begin(s, a))) return true;
  return false;
}

RewardRange TabularMdp::reward_range() const {
  RewardRange rr{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (double r : *reward_) {
    rr.min = std::min(rr.min, r);
    rr.max = std::max(rr.max, r);
  }
  if (reward_->empty()) rr = {0.0, 0.0};
  return rr;
}

namespace {
/// Every value, gradient and estimate of the exact layer and of the estimators is bounded by
/// 2 H^2 max|r| (a REINFORCE estimate: H scores of norm <= 2 times returns of size <= H max|r|),
/// and the records square them (||grad V||^2, ||v - grad V||^2): a model for which the square of
/// that bound overflows cannot have its quantities represented.
void check_representable(const std::string& source, int horizon, const std::vector<double>& rewards) {
  double rmax = 0;
  for (double r : rewards) rmax = std::max(rmax, std::abs(r));
  const double bound = 2.0 * static_cast<double>(horizon) * static_cast<double>(horizon) * rmax;
  if (!std::isfinite(bound * bound))
    throw InvalidInput(source, "rewards", "",
                       "max |r| = " + format_value(rmax) + " with H = " + std::to_string(horizon),
                       "(2 H^2 max|r|)^2 finite (the squared bound on returns and gradient estimates must be "
                       "representable)");
}
}  // namespace

TabularMdp TabularMdp::with_rewards(std::vector<double> entry_rewards, std::string name,
                                    const std::string& source) const {
  if (entry_rewards.size() != dyn_->next.size())
    throw InvalidInput(source, "rewards", "", std::to_string(entry_rewards.size()) + " entries",
                       "one reward per stored transition entry (" + std::to_string(dyn_->next.size()) + ")");
  for (std::size_t k = 0; k < entry_rewards.size(); ++k)
    if (!std::isfinite(entry_rewards[k]))
      throw InvalidInput(source, "rewards", format_index({static_cast<long long>(k)}), format_value(entry_rewards[k]),
                         "finite");
  check_representable(source, horizon_, entry_rewards);
  TabularMdp m = *this;
  m.reward_ = std::make_shared<const std::vector<double>>(std::move(entry_rewards));
  m.name_ = std::move(name);
  return m;
}

TabularMdp TabularMdp::with_initial_distribution(std::vector<double> rho0, const std::string& source) const {
  validate_initial_distribution(source, rho0, dyn_->num_states);
  TabularMdp m = *this;
  m.rho0_ = std::move(rho0);
  return m;
}

TabularMdp TabularMdp::with_horizon(int horizon) const {
  if (horizon < 1) throw InvalidInput(name_, "horizon", "", std::to_string(horizon), "horizon >= 1");
  check_representable(name_, horizon, *reward_);
  TabularMdp m = *this;
  m.horizon_ = horizon;
  return m;
}

TabularMdp TabularMdp::with_gamma(double gamma) const {
  if (!(gamma >= 0.0 && gamma <= 1.0)) throw InvalidInput(name_, "gamma", "", format_value(gamma), "0 <= gamma <= 1");
  TabularMdp m = *this;
  m.gamma_ = gamma;
  return m;
}

TabularMdp TabularMdp::with_reward_scale(double scale) const {
  if (!(std::isfinite(scale) && scale > 0.0))
    throw InvalidInput(name_, "reward_scale", "", format_value(scale), "finite and > 0");
  std::vector<double> r = *reward_;
  for (double& x : r) x *= scale;
  return with_rewards(std::move(r), name_);
}

MdpBuilder::MdpBuilder(int num_states, int num_actions, std::string source)
    : S_(num_states), A_(num_actions), source_(std::move(source)) {
  if (S_ < 1) throw InvalidInput(source_, "num_states", "", std::to_string(S_), "num_states >= 1");
  if (A_ < 1) throw InvalidInput(source_, "num_actions", "", std::to_string(A_), "num_actions >= 1");
  if (static_cast<long long>(S_) * A_ > std::numeric_limits<std::int32_t>::max())
    throw InvalidInput(source_, "num_states*num_actions", "", std::to_string(static_cast<long long>(S_) * A_),
                       "fits in 32 bits");
  // Every (s, a) row needs an entry (32 bytes) and its CSR offset, count and sum (24 bytes).
  require_memory(source_, 56.0 * S_ * A_ + 8.0 * S_,
                 "56 bytes per (s, a) row and 8 per state, S = " + std::to_string(S_) + ", A = " + std::to_string(A_));
}

MdpBuilder& MdpBuilder::add(int s, int a, int s_next, double p, double r) {
  raw_.push_back({s, a, s_next, p, r});
  return *this;
}
MdpBuilder& MdpBuilder::initial_distribution(std::vector<double> rho0) {
  rho0_ = std::move(rho0);
  has_rho0_ = true;
  return *this;
}
MdpBuilder& MdpBuilder::gamma(double g) {
  gamma_ = g;
  return *this;
}
MdpBuilder& MdpBuilder::horizon(int h) {
  horizon_ = h;
  return *this;
}
MdpBuilder& MdpBuilder::name(std::string n) {
  name_ = std::move(n);
  return *this;
}
MdpBuilder& MdpBuilder::field_names(std::string transitions, std::string rewards) {
  f_trans_ = std::move(transitions);
  f_rew_ = std::move(rewards);
  return *this;
}

TabularMdp MdpBuilder::build() const {
  const auto idx3 = [](const Raw& e) { return format_index({e.s, e.a, e.s_next}); };
  for (const Raw& e : raw_) {
    if (e.s < 0 || e.s >= S_)
      throw InvalidInput(source_, f_trans_, idx3(e), "state index " + std::to_string(e.s),
                         "0 <= s < num_states = " + std::to_string(S_));
    if (e.a < 0 || e.a >= A_)
      throw InvalidInput(source_, f_trans_, idx3(e), "action index " + std::to_string(e.a),
                         "0 <= a < num_actions = " + std::to_string(A_));
    if (e.s_next < 0 || e.s_next >= S_)
      throw InvalidInput(source_, f_trans_, idx3(e), "next-state index " + std::to_string(e.s_next),
                         "0 <= s' < num_states = " + std::to_string(S_));
    if (!std::isfinite(e.p) || e.p < 0.0 || e.p > 1.0)
      throw InvalidInput(source_, f_trans_, idx3(e), format_value(e.p), "a probability: finite and in [0, 1]");
    if (!std::isfinite(e.r)) throw InvalidInput(source_, f_rew_, idx3(e), format_value(e.r), "finite");
  }
  // Sort by (s, a, s') and merge into CSR.
  std::vector<std::size_t> order(raw_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    const Raw &u = raw_[x], &v = raw_[y];
    if (u.s != v.s) return u.s < v.s;
    if (u.a != v.a) return u.a < v.a;
    return u.s_next < v.s_next;
  });
  auto dyn = std::make_shared<SparseDynamics>();
  dyn->num_states = S_;
  dyn->num_actions = A_;
  const std::size_t rows = static_cast<std::size_t>(S_) * static_cast<std::size_t>(A_);
  dyn->offset.assign(rows + 1, 0);
  std::vector<std::size_t> given(rows, 0);
  std::vector<double> row_sum(rows, 0.0);
  auto rewards = std::make_shared<std::vector<double>>();
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Raw& e = raw_[order[i]];
    if (i > 0) {
      const Raw& prev = raw_[order[i - 1]];
      if (prev.s == e.s && prev.a == e.a && prev.s_next == e.s_next)
        throw InvalidInput(source_, f_trans_, idx3(e), "given twice", "each (s, a, s') at most once");
    }
    const std::size_t r = static_cast<std::size_t>(e.s) * static_cast<std::size_t>(A_) + static_cast<std::size_t>(e.a);
    ++given[r];
    row_sum[r] += e.p;
    if (e.p == 0.0) continue;
    dyn->next.push_back(e.s_next);
    dyn->prob.push_back(e.p);
    rewards->push_back(e.r);
    ++dyn->offset[r + 1];
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const int s = static_cast<int>(r / static_cast<std::size_t>(A_));
    const int a = static_cast<int>(r % static_cast<std::size_t>(A_));
    const double tol = tol::probability_sum(given[r]);
    if (!(std::abs(row_sum[r] - 1.0) <= tol))
      throw InvalidInput(source_, f_trans_ + " row sum", format_index({s, a}), format_value(row_sum[r]),
                         "sum_s' P(s'|s,a) = 1 within " + format_value(tol) +
                             " (tolerance 8 k u for k = " + std::to_string(given[r]) + " entries, u = 2^-53)");
    dyn->offset[r + 1] += dyn->offset[r];
  }
  if (!has_rho0_) throw InvalidInput(source_, "initial_distribution", "", "missing", "required");
  validate_initial_distribution(source_, rho0_, S_);
  if (!(gamma_ >= 0.0 && gamma_ <= 1.0))
    throw InvalidInput(source_, "gamma", "", gamma_ == -1.0 ? "missing" : format_value(gamma_), "0 <= gamma <= 1");
  if (horizon_ < 1)
    throw InvalidInput(source_, "horizon", "", horizon_ == 0 ? "missing or 0" : std::to_string(horizon_),
                       "integer horizon >= 1");
  check_representable(source_, horizon_, *rewards);
  TabularMdp m;
  m.dyn_ = std::move(dyn);
  m.reward_ = std::move(rewards);
  m.rho0_ = rho0_;
  m.gamma_ = gamma_;
  m.horizon_ = horizon_;
  m.name_ = name_;
  return m;
}

TabularMdp mdp_from_dense(int S, int A, const std::vector<double>& P, const std::vector<double>& rewards,
                          const std::vector<double>& rho0, double gamma, int horizon, std::string name,
                          std::string source) {
  MdpBuilder b(S, A, source);
  const std::size_t SA = static_cast<std::size_t>(S) * static_cast<std::size_t>(A);
  if (P.size() != SA * static_cast<std::size_t>(S))
    throw InvalidInput(source, "transitions", "", std::to_string(P.size()) + " numbers",
                       "S*A*S = " + std::to_string(SA * static_cast<std::size_t>(S)));
  const bool sas = rewards.size() == SA * static_cast<std::size_t>(S);
  if (!sas && rewards.size() != SA)
    throw InvalidInput(source, "rewards", "", std::to_string(rewards.size()) + " numbers",
                       "S*A (r(s,a)) or S*A*S (r(s,a,s'))");
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a) {
      const std::size_t r = static_cast<std::size_t>(s) * static_cast<std::size_t>(A) + static_cast<std::size_t>(a);
      for (int t = 0; t < S; ++t) {
        const std::size_t k = r * static_cast<std::size_t>(S) + static_cast<std::size_t>(t);
        b.add(s, a, t, P[k], sas ? rewards[k] : rewards[r]);
      }
    }
  return b.initial_distribution(rho0).gamma(gamma).horizon(horizon).name(std::move(name)).build();
}

}  // namespace mdnpg::tabular

// The rate study's controls with known rates, and its power analysis (rate.hpp).
//
// A fit of log E||grad||^2 against log T can only be trusted to tell -1/3 from -2/3 if, on a
// problem whose rate is known, it does so at the same T grid and the same number of seeds. A
// control is noisy gradient ascent on the entropy-regularized objective of one Garnet
// (n = 1, the study's Garnet of agent 0):
//   theta^{t+1} = theta^t + eta (grad J_lambda(theta^t) + sigma_T xi^t),  xi^t ~ N(0, I),
//   J_lambda = V + lambda G (core::exact_entropy_regularized, exact), eta = c_eta T^{-1/3},
// and its measured quantity is the one SGD theory bounds for the objective it ascends,
//   m(T) = (1/(T+1)) sum_{t=0}^{T} ||grad J_lambda(theta^t)||^2.
// Why regularized: on plain tabular softmax the maximum is at infinity (a deterministic policy),
// the gradient and the noise's effect on it vanish there, and every schedule gives the transient's
// rate. J_lambda has a finite maximizer with a curvature of order lambda, so the noise leaves a
// floor: for an L-smooth objective, m(T) <= 2 Delta/(eta T) + L eta sigma_T^2 (the standard
// nonconvex SGD bound), and near a nondegenerate maximum the stationary E||grad||^2 is of order
// eta sigma^2 (Ornstein-Uhlenbeck), so the bound's terms are the measured terms:
//   control "sigma fixed"         sigma_T = sigma:            Delta/(c T^{2/3}) + c sigma^2 T^{-1/3} -> T^{-1/3};
//   control "sigma T^{-1/6}"      sigma_T = sigma T^{-1/6}:   both terms ~ T^{-2/3}.
// The fit must reject -2/3 for the first and not for the second, at the study's T grid and seeds,
// or the study reports that it lacks the power.
// The controls start at the maximizer theta*_lambda (Delta = 0), so m(T) is the noise floor
// alone, of known exponent at every T of the grid. From theta = 0 the transient has not ended at
// the grid's small T (eta T = c_eta T^{2/3} is 2.3 at T = 10: measured m(10) ~ m(32) ~
// ||grad J(0)||^2), which flattens any fitted slope toward 0 there: the fit of the -2/3 control
// from theta = 0 gave -0.57 [-0.59, -0.55] at 4 seeds. The study's own fits start at theta = 0
// and carry that flattening; the controls measure the fit's power against the seed spread.
//
// Power analysis: with the per-seed slope spread sd of a fit, the smallest number of seeds S for
// which the 95% Student-t half-width t_{0.975,S-1} sd / sqrt(S) is below 1/6, half the gap between
// -1/3 and -2/3: a CI of that width around either exponent excludes the other.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mdnpg/verify/rate_fit.hpp"
#include "mdnpg/verify/rate_study.hpp"

namespace mdnpg::verify {

/// Half the gap between the two exponents a rate study must tell apart (-1/3 and -2/3).
inline constexpr double kSeparationHalfGap = 1.0 / 6.0;
/// Seeds beyond this are reported as "more than kMaxSeedsNeeded".
inline constexpr int kMaxSeedsNeeded = 100000;

struct RateControlOptions {
  double lambda = 3.0;  ///< entropy weight: a curvature that ends the floor's build-up before T = 10 (see above)
  double c_eta = 1.0;   ///< eta = c_eta T^{-1/3}, the study's own c_eta
  double sigma = 1.0;   ///< sigma of the noise (at T = 1 for the decaying schedule)
};

/// The schedule of a control: sigma_T = sigma T^{-sigma_exponent}.
struct RateControlKind {
  std::string name;          ///< "control: sigma fixed" | "control: sigma T^-1/6"
  double sigma_exponent;     ///< 0 or 1/6
  double expected_exponent;  ///< -1/3 or -2/3 (theory, above)
};
/// The two controls, in this order.
std::vector<RateControlKind> rate_control_kinds();

/// Iterations allowed to the exact ascent that finds the maximizer of J_lambda.
inline constexpr int kMaximizerIterations = 200000;
/// The maximizer theta*_lambda of J_lambda on the controls' Garnet, by exact gradient ascent
/// from theta = 0 (to ||grad J_lambda||^2 <= 1e-24; throws if not reached).
std::vector<double> regularized_maximizer(const RateStudyOptions& o, const RateControlOptions& c);

/// m(T) of one control run from theta0 (seed: the replicate's run seed of the study, rate_study.hpp).
double run_rate_control(const RateStudyOptions& o, const RateControlOptions& c, const RateControlKind& k, int T,
                        std::uint64_t seed, const std::vector<double>& theta0);

/// The smallest S >= 2 with t_{0.975,S-1} sd / sqrt(S) < kSeparationHalfGap; kMaxSeedsNeeded + 1
/// when none up to kMaxSeedsNeeded; 2 when sd = 0. sd must be finite and >= 0.
int seeds_to_separate(double per_seed_sd);

struct RateControlResult {
  RateControlKind kind;
  std::vector<int> iterations;
  std::vector<std::vector<double>> measured;  ///< [seed][T index]
  SlopeEstimate estimate;
  /// "rejects -2/3" / "does not reject -2/3" against the control's expectation: passed says the
  /// fit did what the known rate requires.
  std::string verdict;
  bool passed = false;
  int seeds_needed = 0;  ///< seeds_to_separate of this control's spread
};

/// Both controls on o's T grid (o.iterations) with o.seeds replicates.
std::vector<RateControlResult> run_rate_controls(const RateStudyOptions& o, const RateControlOptions& c = {});

/// One line: "the study can tell -1/3 from -2/3 at S seeds" or "... lacks the power ...".
std::string power_summary(const std::vector<RateControlResult>& controls);

// The variance-dominated instance: the real stochastic estimators on the same J_lambda.
//
// The controls inject Gaussian noise into exact gradients. Here the noise is the REINFORCE
// estimator's own: n = 4 agents on a ring, every agent on the controls' Garnet (identical tasks,
// so J_lambda = V + lambda G is the global objective and theta*_lambda its maximizer), every
// estimator the entropy-regularized one (g + lambda g_G, unbiased for grad J_lambda; MdnpgOptions::
// entropy_weight, baselines.hpp), started at theta*_lambda. J_lambda's maximizer is a stochastic
// policy, so the estimator's variance sigma^2 does not vanish where the iterates stay. Three
// algorithms under one schedule, the study's practical one (eta = c_eta n^{2/3} T^{-1/3},
// B = the Corollary's), differing only in variance reduction:
//   "mdnpg"                           beta = min(1, c_beta n^{1/3} T^{-2/3}): the momentum estimator's
//                                     error is of order beta sigma^2 + eta^2/beta: T^{-2/3} (the Theorem's rate);
//   "mdnpg, beta = 1 (no variance reduction)"  v = g: the same loop (tracking, Fisher
//                                     preconditioner) with the estimator's full variance: the SGD
//                                     floor eta sigma^2, T^{-1/3};
//   "decentralized-pg"                entropy-pg (DGD, Zeng et al.): no tracking, no momentum: T^{-1/3}.
// The constants: c_eta = 0.03 (eta = 0.035 at T = 10, 0.0035 at T = 10^4), c_beta = c_B = 1. The
// estimator's variance here is large (|g_lambda| ~ 30: the entropy bonus adds lambda H log A to
// every return), so the SGD floor eta sigma^2 saturates ||grad J_lambda||^2 (at about 3) for the
// study's c_eta = 1: measured, c_eta = 0.3 gave slopes near 0 and MDNPG's momentum error grew with
// T (eta^2/beta = c_eta^2/c_beta is then far above the Theorem's beta >= beta_min(eta)). At
// c_eta <= 0.003 the floor has not built up by T (eta T < 1/curvature): m(T) rises with T. Between,
// the small T of the grid are still pre-asymptotic, which flattens both fits; the top-decade fit
// shows the local slopes.
// Measured: the quantity the Theorem bounds for the objective ascended, the mean over t = 0..T and
// the agents of ||grad J_lambda(theta_i^t)||^2 (exact, core::exact_entropy_regularized).
// Reported: each fit's slope and CI against its theory exponent (verdict words for MDNPG only,
// slope_verdict; the others get kNoVerdict and their distance from -2/3), the paired per-seed
// difference of slopes between "mdnpg, beta = 1" and "mdnpg" with its 95% t-interval (the slopes
// separate when it excludes 0), and the seeds each fit's spread needs (seeds_to_separate).
struct VarianceStudyOptions {
  double lambda = 3.0;  ///< the controls' entropy weight (a floor of curvature order lambda)
  int agents = 4;       ///< on the study's ring (uniform weights, rho = 1/3)
  /// The schedule's constants (corollary_schedule): c_eta below the study's, see rate_controls.hpp.
  ScheduleConstants constants{.c_eta = 0.03, .c_beta = 1.0, .c_batch = 1.0};
};

/// One algorithm of the variance-dominated instance and its fit.
struct VarianceFit {
  std::string name;
  double expected_exponent = 0;  ///< theory: -2/3 for mdnpg, -1/3 without variance reduction
  std::vector<int> iterations;
  std::vector<std::vector<double>> measured;  ///< [seed][T index]
  SlopeEstimate estimate;
  /// The same fit on the grid's top decade only (T >= T_max/10; needs two such T, else NaN, seeds = 0):
  /// the local slope, once the pre-asymptotic small T are left out.
  SlopeEstimate top_decade;
  std::string verdict;  ///< slope_verdict for mdnpg; kNoVerdict otherwise
  int seeds_needed = 0;
};
struct VarianceStudyResult {
  VarianceStudyOptions options;
  std::vector<VarianceFit> fits;  ///< mdnpg, mdnpg beta = 1, decentralized-pg
  SlopeEstimate difference;       ///< per seed: slope(mdnpg, beta = 1) - slope(mdnpg)
  bool separate = false;          ///< the difference's 95% CI lies above 0
  std::string summary;
};

/// The names and theory exponents of the three algorithms, in VarianceStudyResult::fits order.
std::vector<std::pair<std::string, double>> variance_algorithms();
/// m(T) of algorithm k (variance_algorithms order) with T iterations from theta0 and run seed `seed`.
double run_variance_cell(const RateStudyOptions& o, const VarianceStudyOptions& v, std::size_t k, int T,
                         std::uint64_t seed, const std::vector<double>& theta0);
/// All three on o's T grid and seeds (cells in parallel on o.threads; bit-identical for any count).
VarianceStudyResult run_variance_study(const RateStudyOptions& o, const VarianceStudyOptions& v = {});

}  // namespace mdnpg::verify

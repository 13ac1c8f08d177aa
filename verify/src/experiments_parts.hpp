// The pieces of the experiments (experiments.hpp) shared by their source files: the algorithms
// and training runs ("cells") run through the method registry (experiments_runs.cpp), the
// statistics of a figure's series, and the paper's three topologies (experiments_topologies.cpp).
// Private to verify/src.
#pragma once

#include <Eigen/Sparse>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mdnpg/core/methods.hpp"
#include "mdnpg/proofs_checks/check_result.hpp"
#include "mdnpg/verify/experiments.hpp"

namespace mdnpg::verify::experiments_internal {
using json = nlohmann::json;

// ---- algorithms and training runs ("cells") ------------------------------------------------

/// An algorithm of the experiments: its label (in the series names and in every run's seed
/// identity) and the method of the registry (mdnpg/core/methods.hpp) that runs it, with the
/// experiment's own option values (the momentum beta of a RunSpec is added for the methods
/// that take it).
struct Algorithm {
  const char* label;
  const char* method;
  core::MethodValues options;
};
extern const Algorithm kMdnpg, kMdpgt, kEntropyPg, kMomentumNpg, kMomentumPg, kSrvrNpg, kPpo, kValuePropagation;

/// One model set with its mixing matrix (a "setting"), shared by the runs on it.
struct Setting {
  std::string key;  ///< e.g. "multitask/paper-ring"; part of every run's seed identity
  core::AgentModels models;
  Eigen::SparseMatrix<double, Eigen::RowMajor> W;
};

struct RunSpec {
  const Setting* setting = nullptr;
  const Algorithm* algorithm = &kMdnpg;
  double step_size = 0.001;  ///< eta
  double momentum = 0.2;     ///< beta (MDNPG-loop algorithms)
  int iterations = 100;      ///< T
  int replicate = 0;         ///< seed index k
  double baseline = 0;       ///< b of eq. `eq: grad2` (REINFORCE-based algorithms; PPO keeps its batch mean)
  /// Identity of the configuration without the replicate (the cache key and the seed source).
  /// b enters only when non-zero, so runs without a baseline keep the streams they always had.
  std::string config_key() const;
};

struct RunOutcome {
  std::vector<double> values;  ///< V(thetabar^t), t = 0..T (exact)
  /// ||theta^t - 1 (x) thetabar^t||^2 and ||y^{t+1} - 1 (x) ybar^{t+1}||^2, t = 0..T: the
  /// consensus and tracking errors of Lemmas `consensus` and `tracking` (0 for n = 1 and for
  /// the baselines without a tracker).
  std::vector<double> consensus, tracking;
  std::vector<double> theta_bar;  ///< final thetabar^{T+1} (mean over agents of theta^{T+1})
  /// The run stopped at a non-finite quantity (core/run_status.hpp): its status text; the curves
  /// are NaN from that iteration on and theta_bar is the mean of the last finite iterate.
  std::string diverged;
};

/// One training run through the method registry, on the stream
/// derive_seed(derive_seed(root_seed, id(config_key)), replicate).
RunOutcome execute(const RunSpec& r, std::uint64_t root_seed);

// ---- statistics and documents ----------------------------------------------------------------

struct Band {
  double mean = 0, sd = 0;
};
/// Mean and sample standard deviation (n - 1; 0 for one value).
Band band(const std::vector<double>& xs);

/// How a series' band is formed over seeds.
enum class BandKind {
  Sd,     ///< mean -+ 1 sample standard deviation (linear axes)
  MinMax  ///< the min-max envelope, with non-positive values as missing (log axes: a mean - sd
          ///< below 0 cannot be drawn, and t = 0 of a consensus error is exactly 0)
};

/// One series of a figure: over seeds, the curve `curve` of every run (V(thetabar^t) by
/// default), its mean and band, at most ~500 points (stride; t = T always included).
json series(const std::string& name, const std::vector<const RunOutcome*>& runs,
            std::vector<double> RunOutcome::*curve = &RunOutcome::values, BandKind kind = BandKind::Sd);

/// The band note of a learning-curve figure.
extern const char* const kBandNote;

// ---- the paper's topologies ------------------------------------------------------------------

/// The paper's three released topologies (n = 5) of the multi-task experiments.
inline constexpr std::array<std::pair<const char*, const char*>, 3> kPaperTopologies = {
    {{"paper-ring", "ring"}, {"paper-dense", "fully connected"}, {"paper-bipartite", "bipartite"}}};

/// One MDNPG-loop setting of an experiment as it runs (the `conditions` experiment,
/// experiments_conditions.cpp): its models and W, eta, beta, B, T, the preconditioner's eps and
/// whether the Fisher is sampled.
struct ConditionCase {
  std::string experiment, name;
  const Setting* setting = nullptr;
  double eta = 0, beta = 0;
  int B = 1;
  double T = 0;  ///< a double: the Corollary's T_min is ~1e12
  double damping = 0;
  bool sampled_fisher = true;
};
/// The six condition statements of one setting, in this order: eta < eta_max, beta_min(eta) <=
/// beta, beta < 1/n, T >= T_min (Corollary), B >= ceil(T^{1/3}/n^{2/3}) (Corollary), the exact
/// Fisher; global constants with W_omega = 0 (the most favourable finite value).
std::vector<proofs_checks::CheckResult> condition_checks(const ConditionCase& c);
/// The `conditions` experiment: the table of the settings and the table of their statements.
ExperimentResult conditions_experiment(const std::vector<ConditionCase>& cases);

/// W of a released topology (`paper-ring`, ...) or of a named family, with n agents.
Eigen::SparseMatrix<double, Eigen::RowMajor> paper_w(const std::string& name, int n);
/// W = [1].
Eigen::SparseMatrix<double, Eigen::RowMajor> one_agent();

/// The `topologies` experiment: rho and 1 - rho^2 per graph family and n, the paper's three W.
ExperimentResult topologies_experiment();

}  // namespace mdnpg::verify::experiments_internal

// The rate-study document, DIR/rate.json (reports/FORMAT.md): one type that `mdnpg rate`
// (verify/include/mdnpg/verify/rate_io.hpp) fills and writes and that the report reads, so the
// keys exist in one place (to_json / rate_document_from_json below). The study is the heuristic
// scaling experiment of the Remark after Corollary `corollary`, E||grad V(theta_out)||^2 =
// O((nT)^{-2/3}); the document carries the claimed exponent (claimed_exponent = -2/3) with the
// cells, the log-log fits and the Fisher snapshots. reports does not link the algorithms: the
// document is plain data, the numbers are computed by verify.
//
// JSON conventions: non-finite numbers are written as null and read back as NaN; keys of an
// object are written in key order (nlohmann::json's map), so to_json(rate_document_from_json(x))
// == x for every document this code writes, byte for byte after dump(1).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mdnpg::reports {

/// Everything that determines a cell's result (also the study fingerprint of the cell files of
/// `mdnpg rate`, verify::study_fingerprint): the root seed, the schedule's constants c_eta, c_beta,
/// c_B, the mixing weights, the Garnets' sizes, gamma, the damping eps of (F + eps I)^{-1}, the
/// entropy weight lambda of decentralized PG, the schedule kind and the model design.
struct RateStudyParameters {
  std::uint64_t root_seed = 0;
  double c_eta = 0, c_beta = 0, c_batch = 0;
  std::string weights;
  int num_states = 0, num_actions = 0, branching = 0, horizon = 0;
  double gamma = 0, damping = 0, entropy_weight = 0;
  std::string schedule_kind;  ///< "practical" or "theorem"
  std::string model;          ///< how agent i's Garnet is seeded (text)
  bool same_model = false;    ///< every agent on agent 0's Garnet (V independent of n)
};

/// The document's "study": the parameters and the grid of the sweep, with two descriptions.
struct RateStudyRecord {
  RateStudyParameters parameters;
  std::vector<std::string> algorithms;
  std::vector<int> agents, iterations;  ///< n values, T values
  std::vector<std::string> topologies;
  int seeds = 0;
  std::string schedule;  ///< the formulas of (eta, beta, B) (text)
  std::string measured;  ///< what a cell measures (text)
};

/// A theorem-schedule cell's conditions of Theorem `main result` and Corollary `corollary`
/// (verify::TheoremConditions; W_omega = 0).
struct RateTheoremConditionsRecord {
  double W_omega = 0, eta_max = 0;
  bool eta_below_max = false;
  double beta_min = 0, beta_max = 0;
  bool beta_in_range = false;
  double corollary_T_min = 0;
  bool T_at_least_min = false;
  double corollary_beta = 0;
  bool conditions_hold = false;  ///< eta_below_max and beta_in_range
};

/// One cell: (algorithm, topology, n, T, seed index), its (eta, beta, B), rho = ||W - 11^T/n||_2
/// and the measured (1/(T+1)) sum_t (1/n) sum_i ||grad V(theta_i^t)||^2.
struct RateCellRecord {
  std::string algorithm, topology;
  int agents = 0, iterations = 0, seed_index = 0;
  std::uint64_t run_seed = 0;
  double step_size = 0, momentum = 0;
  int batch_size = 0;
  double rho = 0, measured = 0, final_grad_norm2 = 0, final_value = 0;
  std::optional<RateTheoremConditionsRecord> theorem;  ///< theorem schedule only
  /// The run stopped at a non-finite quantity: the status text (core/run_status.hpp); measured and
  /// the final values are then null, and the fits that would use the cell are undetermined.
  std::optional<std::string> diverged;
};

/// One log-log fit: kind "nT", "T" (at n = fixed) or "n" (at T = fixed), the mean per-seed slope
/// and intercept with the 95% Student-t CI over seeds, and the verdict against claimed_exponent.
struct RateFitRecord {
  std::string algorithm, topology, kind;
  int fixed = 0, points = 0, seeds = 0;
  double slope = 0, intercept = 0, ci_low = 0, ci_high = 0;
  std::vector<double> per_seed_slopes;
  std::string verdict;
  bool ci_entirely_below_claimed = false;
};

/// The exact horizon-averaged Fisher matrix (`def fim`, d x d, index s*A + a) of agent 0's model
/// in one cell, at `at` (text), with max |F_ij|.
struct RateFisherRecord {
  std::string cell, at;
  std::vector<std::vector<double>> matrix;  ///< square, non-empty
  double max_abs = 0;
};

/// The theorem schedule's summary over the cells.
struct RateTheoremSummaryRecord {
  double W_omega = 0;
  int cells = 0, conditions_hold = 0, T_at_least_corollary_T_min = 0;
  std::string summary;
};

/// One control with a known rate (verify/rate_controls.hpp).
struct RateControlRecord {
  std::string name;
  double expected_exponent = 0, slope = 0, ci_low = 0, ci_high = 0;
  std::vector<double> per_seed_slopes;
  std::string verdict;
  bool passed = false;
  int seeds_needed = 0;  ///< seeds its spread needs to separate -1/3 from -2/3 at 95%
};
/// The seeds an nT fit of the study needs to separate -1/3 from -2/3 at 95%, from its spread.
struct RatePowerRecord {
  std::string fit;  ///< "algorithm topology"
  double per_seed_sd = 0;
  int seeds_needed = 0;
};
/// The rate controls and the power analysis (verify/rate_controls.hpp).
struct RateControlsRecord {
  double lambda = 0, c_eta = 0, sigma = 0;
  std::vector<RateControlRecord> controls;
  std::vector<RatePowerRecord> power;
  std::string summary;
};

/// One algorithm of the variance-dominated instance (verify/rate_controls.hpp).
struct RateVarianceFitRecord {
  std::string name;
  double expected_exponent = 0, slope = 0, ci_low = 0, ci_high = 0;
  std::vector<double> per_seed_slopes;
  double top_slope = 0, top_ci_low = 0, top_ci_high = 0;  ///< the fit on the grid's top decade (NaN: none)
  std::string verdict;
  int seeds_needed = 0;
  std::vector<std::vector<double>> measured;  ///< [seed][T index]
};
/// The variance-dominated instance: MDNPG with and without variance reduction and decentralized PG
/// on one entropy-regularized objective, with their slopes' paired difference.
struct RateVarianceRecord {
  double lambda = 0, c_eta = 0, c_beta = 0;
  int agents = 0;
  std::vector<int> iterations;
  std::vector<RateVarianceFitRecord> fits;
  double difference = 0, difference_ci_low = 0, difference_ci_high = 0;  ///< slope(no VR) - slope(mdnpg)
  std::vector<double> difference_per_seed;
  bool separate = false;  ///< the difference's CI lies above 0
  std::string summary;
};

/// rate.json.
struct RateDocument {
  double claimed_exponent = 0;  ///< -2/3, the Remark after Corollary `corollary`
  RateStudyRecord study;
  std::vector<RateCellRecord> cells;
  std::vector<RateFitRecord> fits;
  RateFisherRecord fisher;                          ///< F_0 at theta^0 = 0
  RateFisherRecord fisher_final;                    ///< F_0 at agent 0's final iterate theta_0^{T+1}
  std::optional<RateTheoremSummaryRecord> theorem;  ///< theorem schedule only
  std::optional<RateControlsRecord> controls;       ///< absent in files written before the controls
  std::optional<RateVarianceRecord> variance;       ///< `variance_dominated`; absent in files written before it
};

inline constexpr const char* kRateDocumentKind = "rate-study";

nlohmann::json to_json(const RateStudyParameters& p);
nlohmann::json to_json(const RateCellRecord& c);
nlohmann::json to_json(const RateDocument& d);

/// Reads and validates; throws ReportInputError (report.hpp) naming `file`, the JSON pointer of
/// the field (below `path` for the parts), the value and the violated constraint. Every field
/// to_json writes is required, except the optional records (a cell's and the document's
/// `theorem`); other keys are ignored. kind must be "rate-study", claimed_exponent finite, every
/// cell's agents and iterations >= 1, every fit's kind "nT", "T" or "n", each Fisher matrix square.
RateDocument rate_document_from_json(const nlohmann::json& j, const std::string& file);
RateCellRecord rate_cell_from_json(const nlohmann::json& j, const std::string& file, const std::string& path = "");

}  // namespace mdnpg::reports

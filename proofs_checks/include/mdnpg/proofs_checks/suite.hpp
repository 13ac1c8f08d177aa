// The statement registry and the instances a suite checks them on.
//
// A Statement is one labelled claim of the paper (its LaTeX label) with a function that checks it
// on a SuiteContext: the built-in runs (single MDNPG runs with every iterate and the exact detail
// of the records of NOTATION.md, for identities, pathwise and conditional statements and the path-local
// assumptions) and ensembles (R independent runs of one configuration, for the Monte Carlo
// statements). The same Statement functions are called by the GoogleTest suite on fixed
// instances, by the RapidCheck properties on random ones, and by `mdnpg check`.
//
// The registry is the concatenation of groups, one per family of statements, each defined in its
// own registry_*.cpp next to the checks it registers (so the groups can grow independently).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mdnpg/proofs_checks/check_result.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/tabular/environments.hpp"

namespace mdnpg::proofs_checks {

/// R independent runs of one configuration (seeds derive_seed(root, k)), for [MC] statements.
struct Ensemble {
  std::string description;  ///< the configuration (model, graph, parameters, root seed)
  std::vector<RunInstance> runs;
};

/// Everything a suite checks the statements on.
struct SuiteContext {
  std::string suite = "default";  ///< quick | default | full
  std::uint64_t seed = 0;         ///< the root seed every instance derives from
  std::vector<RunInstance> runs;
  std::vector<Ensemble> ensembles;
};

/// The built-in instances of a suite (deterministic in `seed`): multi-task Garnets on the paper's
/// three topologies (the released code's W), a collaborative product-policy model, and ensembles
/// of a small configuration for the Monte Carlo statements. quick: short runs, small ensembles;
/// full: longer runs and larger ensembles. Throws InvalidInput for an unknown suite name.
SuiteContext make_suite(const std::string& suite, std::uint64_t seed);

/// The same statements on the user's instance (mdnpg check --mdp ... --matrix ...): the suite's
/// MDNPG run (T = 8 / 25 / 60 iterations, eta = 0.05, F + 0.1 I, B = 1, seed) on these models
/// and this W, and an ensemble of R = 8 / 30 / 100 runs of 6 / 12 / 12 iterations on them (seeds
/// derive_seed(seed, 1000 + k)) for the Monte Carlo statements. Statements that enumerate
/// trajectories still use the toolkit's tiny models as well (their witnesses name the model).
/// Throws InvalidInput for an unknown suite or inputs the runs refuse.
SuiteContext make_user_suite(const std::string& suite, std::uint64_t seed, const core::AgentModels& models,
                             const Eigen::MatrixXd& W, const std::string& description);

/// The mixing matrix of a named topology with its fixed weight scheme (the paper-* topologies: the
/// released code's W); `description` receives the topology's description.
Eigen::MatrixXd paper_W(const std::string& topology, int n, std::string& description);
/// n Garnets with options g, agent i's seed derive_seed(seed, first_stream + i), tabular softmax.
core::AgentModels garnets(int n, const tabular::GarnetOptions& g, std::uint64_t seed, std::uint64_t first_stream);

/// One labelled statement of the paper.
struct Statement {
  std::string label;      ///< the paper's LaTeX label (or a descriptive name where it has none)
  std::string reference;  ///< where it is in the paper, e.g. "Lemma tracking, eq. Y2"
  CheckKind kind = CheckKind::Identity;
  std::function<std::vector<CheckResult>(const SuiteContext&)> run;
};

/// What a statement's verdict means (from its label, by the registry's naming convention):
/// Claim: a statement of the paper (a failure is a finding about the paper); Condition: a
/// lemma's or theorem's condition on eta / beta evaluated for the suite's runs (label ends in
/// "condition" without "outside"; a failure says the run is outside the result, not that the
/// paper is wrong); Informative: a result's inequality evaluated outside its condition (label
/// contains "outside"), which the paper does not claim.
enum class StatementRole { Claim, Condition, Informative };
StatementRole role_of(const Statement& s);
const char* to_string(StatementRole r);

/// Every statement, in the paper's order of appearance (the groups below, concatenated).
const std::vector<Statement>& statements();
/// The statement with this label, or nullptr.
const Statement* find_statement(const std::string& label);

// The groups (one registry_*.cpp each).
std::vector<Statement> consensus_statements();   ///< key eq, average tracking, eq d, errorX, eig of H
std::vector<Statement> assumption_statements();  ///< Assumptions 2.1-2.6, Lemma 1 (i), (ii), Lemma 2
std::vector<Statement> model_statements();       ///< modelling identities (Sections 1, 2.1): grad1/grad2, importance
                                                 ///< sampling, KL, fim 2, FIM definitions, Lemma FIM, eq gt
std::vector<Statement>
ascent_statements();  ///< Lemma ascent, eq. tmp 4 and its intermediate steps, the small facts of Section 4
std::vector<Statement>
path_statements();  ///< tracking (Y1, Y2, fact 1, diff theta, Y3), Xin's Lemma 6, accumulated errors, Jiang's Lemma 8
std::vector<Statement> theorem_statements();  ///< Theorem conditions and bound, Remark, Corollary, rate algebra

/// A corruption of the suite's inputs: every iterate theta^t, v^t, y^{t+1}, d^t and theta^{T+1}
/// of every run and ensemble run moved by delta max|X| along a fixed +-1 pattern (stream
/// kCorruptionStream of the suite seed; the records and exact detail are left as the run wrote
/// them, so a check comparing them with the iterates sees the corruption).
SuiteContext corrupt_iterates(const SuiteContext& ctx, double delta);
inline constexpr std::uint64_t kCorruptionStream = 0x636f7272757074ULL;  // "corrupt"
inline constexpr double kIterateCorruptionMin = 1e-16, kIterateCorruptionMax = 1.0;

/// The smallest relative corruption of the iterates (corrupt_iterates) that flips a statement's
/// verdict (fails <-> does not fail), by bisection in log delta over
/// [kIterateCorruptionMin, kIterateCorruptionMax] with `steps` halvings. delta = +inf when no
/// corruption up to the iterates' own size flips it (the statement does not read the runs'
/// iterates, or has that much slack); delta = kIterateCorruptionMin when the smallest already does.
struct IterateSensitivity {
  double delta = NAN;
  double bracket_low = NAN, bracket_high = NAN;  ///< not flipped at low, flipped at high = delta
  bool fails_uncorrupted = false;
  bool threw = false;  ///< some corrupted input could not be checked at all (counted as a flip)
};
IterateSensitivity iterate_sensitivity(const Statement& s, const SuiteContext& ctx, int steps = 24);

}  // namespace mdnpg::proofs_checks

// The method registry: one entry per algorithm of the toolkit, under the names `mdnpg run
// --algorithm` takes (mdnpg, mdpgt, exact-npg, exact-gt, noisy-npg, entropy-pg, centralized-pg,
// centralized-npg, srvr-npg, ppo). An entry has a one-line description, the common options it
// uses, its own options (name = the CLI flag without dashes, default, help, constraint) and a
// run returning RunResult. The implementations stay run_mdnpg (mdnpg.hpp) and the run_* of
// baselines.hpp; the registry only names their configurations and validates each option once:
// the common options {eta, T, B, b, seed, threads} by validate(CommonOptions), every other option
// by its spec (check_option), when the method is configured, never again when it runs.
// Adding a method: lib/BASELINES.md, "Adding a method".
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "mdnpg/core/agent_models.hpp"
#include "mdnpg/core/communicator.hpp"
#include "mdnpg/core/mdnpg.hpp"

namespace mdnpg::core {

/// The options every method shares. The defaults are MdnpgOptions' (a method may change one:
/// MethodEntry::defaults, e.g. PPO's eta = 0.01).
struct CommonOptions {
  double step_size = 0.001;  ///< eta
  int iterations = 100;      ///< T: iterations t = 0..T are recorded
  int batch_size = 1;        ///< B (MDNPG's initial minibatch, the baselines' batch per iteration)
  double baseline = 0.0;     ///< b of eq. `eq: grad2`
  std::uint64_t seed = 0;    ///< root seed; agent i uses the stream derive_seed(seed, i)
  int threads = 1;           ///< agents processed in parallel (results bit-identical for any count)
};

/// The one validator of the common options: eta finite and > 0, T >= 0, B >= 1, b finite,
/// threads in 1..256 (any seed). Throws InvalidInput(source, "<option> (<symbol>)", "", value,
/// constraint), e.g. "mdnpg: step-size (eta) = -1: violated constraint: finite and > 0".
void validate(const CommonOptions& o, const std::string& source);

/// A value of an option: a flag, an integer, a real number, or one of a list of choices.
using OptionValue = std::variant<bool, int, double, std::string>;
/// Option values by option name (e.g. {"entropy-weight", 0.05}).
using MethodValues = std::map<std::string, OptionValue>;

/// One option of the registry: what `mdnpg run --help` prints and what its check tests.
struct OptionSpec {
  std::string
      name;  ///< the CLI flag without dashes, e.g. "entropy-weight" ('-' -> '_': its key in mdnpg run's configuration)
  std::string symbol;                ///< the paper's symbol ("lambda"), "" if none; messages name "<name> (<symbol>)"
  OptionValue default_value;         ///< its alternative is the option's type
  std::string help;                  ///< one line
  std::string constraint;            ///< as an error message states it; "" when every value of the type is valid
  std::vector<std::string> choices;  ///< the admissible values of a string option
  bool (*valid)(double) = nullptr;   ///< the constraint on a numeric value (nullptr: none here, see `constraint`)
  std::string label() const;         ///< "name (symbol)", or "name"
};

/// Every option of the registry, each once (methods share an option by its name): the common
/// ones first (step-size, iterations, batch, baseline, seed, threads), then the methods' own.
const std::vector<OptionSpec>& option_specs();
/// The names of the common options (the fields of CommonOptions), in option_specs() order.
const std::vector<std::string>& common_option_names();
/// The spec named `name`; throws InvalidInput listing every option name.
const OptionSpec& option_spec(const std::string& name);
/// The check of one numeric option against its spec (the only place its constraint is tested):
/// throws InvalidInput(source, spec.label(), "", value, spec.constraint) when it fails.
void check_option(const std::string& name, double value, const std::string& source);
void check_option(const std::string& name, int value, const std::string& source);

/// The options of one configured call, read by name (types checked by configure_method).
struct MethodArgs {
  const CommonOptions& common;
  const MethodValues& values;  ///< every option of the method
  double real(const std::string& name) const;
  int integer(const std::string& name) const;
  bool flag(const std::string& name) const;
  const std::string& choice(const std::string& name) const;
};

/// A run with every option fixed, called with the agents' models, the communicator and theta^0.
using PreparedRun = std::function<RunResult(const AgentModels&, const Communicator&, const std::vector<double>& theta0,
                                            const RunControl&)>;

struct MethodEntry {
  std::string name;                  ///< as `mdnpg run --algorithm` takes it
  std::string description;           ///< one line
  std::vector<std::string> common;   ///< the common options it uses (option_specs() names)
  std::vector<std::string> options;  ///< its own options (option_specs() names)
  CommonOptions defaults{};          ///< the common options' defaults for this method
  bool exact_detail = false;         ///< supports RunControl::exact_detail (trace level exact): the MDNPG loop
  bool centralized = false;          ///< one iterate (n = 1 semantics) whatever the number of agents
  bool single_agent = false;         ///< needs exactly one agent (its run rejects n != 1)
  /// Builds the implementation's options from checked values (and validates what one option's
  /// spec cannot: the preconditioner's damping, which depends on its kind); returns the run.
  std::function<PreparedRun(const MethodArgs&)> prepare;
  /// Its agents can be spread over processes (Communicator::local_agents(), `mpirun -n K mdnpg
  /// run`): every decentralized method; the centralized and single-agent ones run in one.
  bool distributes() const { return !centralized && !single_agent; }
};

/// Every registered method, in registration order (the order of --help).
const std::vector<MethodEntry>& methods();
std::vector<std::string> method_names();
/// The entry named `name`; throws InvalidInput(source, field, "", name, "one of <every registered
/// name>").
const MethodEntry& find_method(const std::string& name, const std::string& source = "method registry",
                               const std::string& field = "method");

/// The values among `values` that are options of `method`: for a caller that holds one set of
/// values for several methods (mdnpg run's flags, the rate study's mdnpg and mdpgt cells). A name
/// that is no option of the registry at all is an error (InvalidInput listing every option).
MethodValues select_options(const MethodEntry& method, const MethodValues& values);

/// A method with every option resolved and validated: run() does not validate them again.
class ConfiguredMethod {
 public:
  const MethodEntry& entry() const { return *entry_; }
  /// The common options as the method runs them: those it does not use are its defaults.
  const CommonOptions& common() const { return common_; }
  const MethodValues& values() const { return values_; }  ///< every option of the method
  RunResult run(const AgentModels& models, const Communicator& comm, const std::vector<double>& theta0,
                const RunControl& control = {}) const;

 private:
  friend ConfiguredMethod configure_method(const std::string&, const CommonOptions&, const MethodValues&);
  const MethodEntry* entry_ = nullptr;
  CommonOptions common_;
  MethodValues values_;
  PreparedRun run_;
};

/// Looks the method up, rejects a value whose name is not one of its options or whose type is not
/// the option's (an integer is taken for a real), completes the values with the defaults,
/// validates the common options (all six, used or not; source = the method's name) and each of
/// its own options once, and prepares the run.
ConfiguredMethod configure_method(const std::string& name, const CommonOptions& common,
                                  const MethodValues& values = {});

/// configure_method(name, common, values).run(models, comm, theta0, control).
RunResult run_method(const std::string& name, const AgentModels& models, const Communicator& comm,
                     const std::vector<double>& theta0, const CommonOptions& common, const MethodValues& values = {},
                     const RunControl& control = {});

}  // namespace mdnpg::core

// mdnpg run: the configuration record and the outputs (--json, --csv, the summary on stdout).
#include <algorithm>
#include <iomanip>
#include <sstream>

#include "command.hpp"
#include "run_parts.hpp"

namespace mdnpg::cli {
using json = nlohmann::json;
namespace {

json record_json(const core::IterationRecord& r) {
  return {{"t", r.t},
          {"value_at_mean", r.value_at_mean},
          {"grad_norm2_avg", r.grad_norm2_avg},
          {"grad_norm2_at_mean", r.grad_norm2_at_mean},
          {"consensus_error", r.consensus_error},
          {"tracking_error", r.tracking_error},
          {"direction_norm2", r.direction_norm2},
          {"mean_direction_norm2", r.mean_direction_norm2},
          {"estimator_error", r.estimator_error},
          {"mean_estimator_error", r.mean_estimator_error},
          {"step_norm2", r.step_norm2},
          {"tracker_identity_residual", r.tracker_identity_residual},
          {"mean_update_identity_residual", r.mean_update_identity_residual},
          {"omega_mean", r.omega_mean}};
}

json option_json(const core::OptionValue& v) {
  return std::visit([](const auto& x) { return json(x); }, v);
}

void write_csv(const std::string& path, const json& cfg, const core::RunResult& res) {
  std::ostringstream os;
  os << std::setprecision(17) << "# mdnpg run " << cfg.dump() << "\n";
  if (res.status.diverged) os << "# status: " << res.status.text() << "\n";
  const auto keys = record_json(core::IterationRecord{});  // the column names (records may be empty)
  bool first = true;
  for (auto it = keys.begin(); it != keys.end(); ++it, first = false) os << (first ? "" : ",") << it.key();
  os << "\n";
  for (const auto& r : res.records) {
    const auto j = record_json(r);
    first = true;
    for (auto it = j.begin(); it != j.end(); ++it, first = false) os << (first ? "" : ",") << it.value().dump();
    os << "\n";
  }
  write_file_atomically(path, os.str());
}

}  // namespace

json run_config(const RunOptions& o, const RunGraph& g, int horizon, std::pair<int, int> output_index, int ranks) {
  // The flags' values: a method that runs with its own default for a flag not given (ppo's
  // eta = 0.01) still records the flag's default, as every configuration so far has.
  json cfg = {{"env", o.env},
              {"rewards", o.rewards},
              {"algorithm", o.algorithm},
              {"topology", g.description},
              {"weights", g.scheme},
              {"agents", g.W.rows()},
              {"horizon", horizon},
              {"iterations", o.common.iterations},
              {"step_size", o.common.step_size},
              {"batch", o.common.batch_size},
              {"baseline", o.common.baseline},
              {"threads", o.common.threads},
              {"ranks", ranks},  // processes of mpirun -n K (1 without); the records do not depend on it
              {"seed", o.common.seed},
              {"exact_every", o.exact_every},
              {"output_rule", {{"agent", output_index.first}, {"iteration", output_index.second}}}};
  if (!o.model_files.empty()) cfg["models"] = o.model_files;  // the user's files, one per agent
  // Every method option of the registry, under its name with '_' for '-' (momentum, ppo_clip, ...).
  for (const auto& [name, value] : o.method) {
    std::string key = name;
    std::replace(key.begin(), key.end(), '-', '_');
    cfg[key] = option_json(value);
  }
  return cfg;
}

void write_run_outputs(const RunOptions& o, const json& cfg, const core::RunResult& res,
                       const core::AgentModels& models, const std::vector<double>& theta_out,
                       std::pair<int, int> output_index, std::ostream& out) {
  if (!o.json_file.empty()) {
    json j = {{"config", cfg}, {"status", core::status_json(res.status)}, {"records", json::array()}};
    if (!o.spec.is_null()) j["spec"] = o.spec;  // mdnpg run --spec this-file reproduces it
    for (const auto& r : res.records) j["records"].push_back(record_json(r));
    write_file_atomically(o.json_file, j.dump(1) + "\n");
  }
  if (!o.csv.empty()) write_csv(o.csv, cfg, res);
  out << "# mdnpg run " << cfg.dump() << "\n";
  out << std::setprecision(6);
  out << "     t   V(theta_bar)   (1/n)sum||grad V(theta_i)||^2   consensus   tracking   ||v - grad||^2\n";
  const int T = o.common.iterations;
  for (const auto& r : res.records)
    if (r.t % std::max(1, T / 10) == 0 || r.t == T)
      out << std::setw(6) << r.t << "  " << std::setw(13) << r.value_at_mean << "  " << std::setw(30)
          << r.grad_norm2_avg << "  " << std::setw(10) << r.consensus_error << " " << std::setw(10) << r.tracking_error
          << "  " << std::setw(14) << r.estimator_error << "\n";
  double avg = 0;
  std::size_t exact_records = 0;
  for (const auto& r : res.records) exact_records += r.exact;
  if (exact_records == res.records.size()) {
    for (const auto& r : res.records) avg += r.grad_norm2_avg / static_cast<double>(res.records.size());
    if (!res.records.empty())
      out << "E||grad V(theta_out)||^2 for this run (theta_out uniform over i and t, exact given the path): " << avg
          << "\n";
  } else {
    out << "exact records at " << exact_records << " of " << res.records.size() << " iterations (--exact-every "
        << o.exact_every << "): E||grad V(theta_out)||^2 needs them all\n";
  }
  if (res.status.diverged) out << "status: " << res.status.text() << "\n";
  if (theta_out.empty() && res.status.diverged)
    out << "theta_out: the paper's rule drew agent " << output_index.first << ", iteration " << output_index.second
        << ", which the run did not reach\n";
  if (!theta_out.empty()) {
    const auto g = core::global_objective(models, theta_out).gradient;
    double g2 = 0;
    for (Eigen::Index k = 0; k < g.size(); ++k) g2 += g[k] * g[k];  // summed in index order, as this line always has
    out << "theta_out drawn by the paper's rule: agent " << output_index.first << ", iteration " << output_index.second
        << ", ||grad V(theta_out)||^2 = " << g2 << "\n";
  }
}

}  // namespace mdnpg::cli

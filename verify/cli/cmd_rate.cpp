// mdnpg rate: the heuristic rate study of the Remark after Corollary `corollary` (Corollary `corollary`'s schedule with
// practical constants, log-log slopes in nT, T and n; verify/include/mdnpg/verify/rate.hpp and
// the rate_*.hpp it includes).
// Writes DIR/cells/<cell>.json as cells finish (a rerun resumes), then DIR/rate.json and
// DIR/rate.csv; prints one line per fit. Invalid options: exit 2, nothing written.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <unistd.h>

#include "command.hpp"
#include "mpi_backend.hpp"
#include "parse.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/verify/files.hpp"
#include "mdnpg/verify/rate.hpp"
#include "run_parts.hpp"
#include "spec.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {

namespace {
/// The rate study's instance: the models and W, described with the digests of every file read.
std::shared_ptr<const verify::RateUserInstance> rate_instance(UserInstance u) {
  auto inst = std::make_shared<verify::RateUserInstance>();
  std::string desc;
  for (const auto& d : u.models.digests) desc += (desc.empty() ? "" : ", ") + d;
  inst->description = desc + "; " + u.graph + (u.graph_digest.empty() ? "" : ", " + u.graph_digest);
  inst->models = std::move(u.models.models);
  inst->W = std::move(u.W);
  return inst;
}
}  // namespace

Command make_rate_command() {
  Command c;
  c.name = "rate";
  c.summary = "rate study: the Corollary's schedule, log-log slopes in nT, T and n vs the claimed -2/3";
  c.distributes = true;
  c.run = [](const std::vector<std::string>& given_args, std::ostream& out, std::ostream& err) -> int {
    const auto args = expand_spec("rate", given_args);  // --spec FILE (spec.hpp)
    std::string out_dir, schedule = "practical";
    bool quick = false;
    std::vector<std::string> algorithms, topologies;
    std::vector<int> agents, iterations;
    auto o = verify::default_rate_study();
    CLI::App app{
        "mdnpg rate: E||grad V(theta_out)||^2 (exact, averaged over i and t = 0..T) on multi-task Garnets under\n"
        "the Corollary's schedule eta = c_eta n^(2/3) T^(-1/3), beta = min(1, c_beta n^(1/3) T^(-2/3)),\n"
        "B = ceil(c_B T^(1/3) / n^(2/3)); slopes with 95% Student-t CIs over seeds vs the claimed -2/3.\n"
        "A heuristic scaling experiment, not a test of the Corollary (which needs T > 2e9 n^2)."};
    app.add_option("--out", out_dir, "output folder (cells/, rate.json, rate.csv); rerunning resumes")->required();
    app.add_flag(
        "--quick", quick,
        "the quick study (seconds): n in {1,2,4}, T in {8,32,128}, 3 seeds, all three algorithms, ring and complete");
    app.add_option("--algorithms", algorithms,
                   "comma-separated: mdnpg, mdpgt, decentralized-pg (default all; --schedule theorem: mdnpg)")
        ->delimiter(',');
    app.add_option("--topologies", topologies, "comma-separated topology names (default ring,complete)")
        ->delimiter(',');
    app.add_option("--agents", agents, "comma-separated n values (default 1,2,4,8)")->delimiter(',');
    app.add_option("--iterations", iterations, "comma-separated T values (default 10,32,100,316,1000,3162,10000)")
        ->delimiter(',');
    app.add_option(
        "--schedule", schedule,
        "practical (default: the constants c_eta, c_beta, c_B) or theorem (the Corollary's choice with the Theorem's "
        "own constants of each cell, W_omega = 0: an optimistic upper bound on the Theorem's step; mdnpg only, and "
        "the default --algorithms becomes mdnpg)");
    app.add_flag("--same-model", o.same_model,
                 "every agent samples agent 0's Garnet, so V does not change with n (isolates the speedup in n)");
    app.add_option("--seeds", o.seeds, "replicates per cell (default 4; the CI needs >= 2)");
    app.add_option("--threads", o.threads, "cells in parallel (default 0: all cores); results do not depend on it");
    app.add_option("--root-seed", o.root_seed, "root seed (models: derive_seed(root, i); runs: their own stream)");
    app.add_option("--c-eta", o.constants.c_eta, "c_eta (default 1)");
    app.add_option("--c-beta", o.constants.c_beta, "c_beta (default 1, the Corollary's)");
    app.add_option("--c-b", o.constants.c_batch, "c_B (default 1, the Corollary's)");
    app.add_option("--states", o.num_states, "Garnet S (default 5)");
    app.add_option("--actions", o.num_actions, "Garnet A (default 3)");
    app.add_option("--branching", o.branching, "Garnet branching (default 2)");
    app.add_option("--horizon", o.horizon, "H (default 5)");
    app.add_option("--gamma", o.gamma, "discount (default 0.9)");
    app.add_option("--damping", o.damping, "mdnpg: eps of (F + eps I)^-1 (default 0.1)");
    app.add_option("--entropy-weight", o.entropy_weight,
                   "decentralized-pg: lambda (default 0: plain decentralized PG)");
    verify::ModelSources sources;
    verify::GraphSource graph_source;
    add_user_input_options(app, sources, graph_source);
    std::string spec_file;
    app.add_option("--spec", spec_file, "rerun a spec or a results file with its \"spec\" (inputs checked by SHA-256)");
    if (!parse_or_help(app, args, out)) return kExitOk;
    if (sources.given() || graph_source.given()) {
      for (const char* flag : {"--states", "--actions", "--branching", "--gamma", "--same-model", "--topologies"})
        if (app.count(flag))
          throw InvalidInput("options", flag, "", "given", "not with the user's models and graph (they fix it)");
      o.user = rate_instance(load_user_instance(sources, graph_source, app.count("--horizon") ? o.horizon : 0));
      if (!app.count("--agents")) agents = {static_cast<int>(o.user->models.mdps.size())};
      o.topologies = {"user"};
    }
    if (quick) {
      const auto q = verify::quick_rate_study();
      o.algorithms = q.algorithms;
      o.iterations = q.iterations;
      if (!o.user) o.topologies = q.topologies;
      if (!o.user) o.agents = q.agents;
      if (!app.count("--seeds")) o.seeds = q.seeds;
    }
    o.schedule = verify::parse_rate_schedule(schedule, "--schedule");
    // Only MDNPG has the Theorem: its schedule runs mdnpg alone unless --algorithms says otherwise
    // (and then validate() rejects any other algorithm).
    if (o.schedule == verify::RateScheduleKind::Theorem) o.algorithms = {verify::RateAlgorithm::Mdnpg};
    if (!algorithms.empty()) {
      o.algorithms.clear();
      for (const auto& a : algorithms) o.algorithms.push_back(verify::parse_rate_algorithm(a, "--algorithms"));
    }
    if (!topologies.empty()) o.topologies = topologies;
    if (!agents.empty()) o.agents = agents;
    if (!iterations.empty()) o.iterations = iterations;
    verify::validate(o);  // before anything is written
    if (std::filesystem::exists(out_dir) && !std::filesystem::is_directory(out_dir))
      throw InvalidInput("options", "--out", "", printable(out_dir), "a folder (or a path where one can be created)");
    const bool tty = ::isatty(2) != 0;
    verify::RateProgress progress;
    if (tty)
      progress = [&err](int done, int total, int from_disk) {
        err << "\rmdnpg rate: " << done << " / " << total << " cells (" << from_disk << " read back)" << std::flush;
      };
    const auto& procs = processes();
    const auto res = verify::run_rate_study(o, out_dir, progress, procs);
    if (procs.rank() != 0) return kExitOk;  // rank 0 has every cell and writes
    if (tty) err << "\n";
    if (res.cells_recomputed_invalid > 0)
      err << "mdnpg rate: " << res.cells_recomputed_invalid
          << " cell files were unreadable or from another study and were recomputed\n";
    const std::filesystem::path dir(out_dir);
    // Both or neither (an unwritable rate.csv must not leave a new rate.json beside an old rate.csv).
    auto doc = verify::to_json(o, res);
    doc["spec"] = make_spec("rate", args);  // mdnpg rate --spec rate.json --out DIR reruns it
    verify::write_files_atomically(
        {{(dir / "rate.json").string(), doc.dump(1) + "\n"}, {(dir / "rate.csv").string(), verify::to_csv(res)}});
    out << "# mdnpg rate: " << res.cells.size() << " cells (" << res.cells_from_disk << " read back), "
        << res.fits.size()
        << " fits; claimed exponent -2/3 as a bound (consistent: CI reaches <= -2/3 and stays < 0; inconclusive: CI "
           "contains both -2/3 and 0; slower than claimed: CI above -2/3)\n";
    for (const auto& f : res.fits) out << f.describe() << "\n";
    if (const auto summary = verify::theorem_summary(res.cells); !summary.empty())
      out << "# theorem schedule: " << summary << "\n";
    return kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli

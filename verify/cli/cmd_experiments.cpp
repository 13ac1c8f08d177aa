// mdnpg experiments: the paper's experiments (§`section experiments`) on the built-in exact
// models, written as figure / table documents into DIR/experiments/ (verify/EXPERIMENTS.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <unistd.h>

#include "command.hpp"
#include "mpi_backend.hpp"
#include "parse.hpp"
#include "spec.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/verify/experiments.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {

Command make_experiments_command() {
  Command c;
  c.name = "experiments";
  c.summary = "reproduce the paper's experiments on exact models (figure/table files for mdnpg report)";
  c.distributes = true;
  c.run = [](const std::vector<std::string>& given_args, std::ostream& out, std::ostream& err) -> int {
    const auto args = expand_spec("experiments", given_args);  // --spec FILE (spec.hpp)
    verify::ExperimentOptions o;
    std::string dir, size = "reduced";
    CLI::App app{
        "mdnpg experiments: the paper's learning curves and Table `tab: task`, every value exact (tabular/).\n"
        "Writes DIR/experiments/<name>.json, one file per experiment, each atomically."};
    app.add_option("--out", dir, "output folder DIR (results go to DIR/experiments/)")->required();
    app.add_option("--size", size, "reduced (default: all experiments in about 3 minutes on 2 cores) or paper");
    app.add_option("--seeds", o.seeds, "replicates per curve (default: reduced 3, paper 5)");
    app.add_option("--root-seed", o.root_seed, "root seed (every run derives its own stream)");
    app.add_option("--threads", o.threads, "runs in parallel (results identical for any count)");
    std::string names_help;
    for (const auto& n : verify::experiment_names()) names_help += (names_help.empty() ? "" : ", ") + n;
    app.add_option("--only", o.only, "run one experiment only: " + names_help);
    app.add_option("--iterations", o.iterations, "override T of every run (quick tests)");
    std::string spec_file;
    app.add_option("--spec", spec_file, "rerun the spec of an experiments/index.json (same arguments)");
    if (!parse_or_help(app, args, out)) return kExitOk;
    if (size != "reduced" && size != "paper")
      throw InvalidInput("options", "--size", "", printable(size), "reduced or paper");
    o.size = size == "paper" ? verify::ExperimentSize::Paper : verify::ExperimentSize::Reduced;
    if (app.count("--seeds") && o.seeds < 1)
      throw InvalidInput("options", "--seeds", "", std::to_string(o.seeds), "seeds >= 1");
    if (app.count("--iterations") && o.iterations < 1)
      throw InvalidInput("options", "--iterations", "", std::to_string(o.iterations), "iterations >= 1");
    if (dir.empty()) throw InvalidInput("options", "--out", "", "", "a folder path");
    o.only = printable(o.only);
    const auto& procs = processes();
    const bool root = procs.rank() == 0;        // the one process that writes
    verify::ExperimentRunner runner(o, procs);  // validates the rest; nothing is written before this
    const std::filesystem::path folder = std::filesystem::path(dir) / "experiments";
    std::error_code ec;
    if (root) std::filesystem::create_directories(folder, ec);
    if (root && (ec || !std::filesystem::is_directory(folder)))
      throw InvalidInput("options", "--out", "", printable(dir), "a folder that can be created and written");
    // The report shows the experiments in this order (the paper's), whichever of them ran.
    nlohmann::json index = {{"kind", "index"}, {"files", nlohmann::json::array()}};
    index["spec"] = make_spec("experiments", args);  // mdnpg experiments --spec DIR/experiments/index.json
    for (const auto& n : verify::experiment_names()) index["files"].push_back(n + ".json");
    if (root) write_file_atomically((folder / "index.json").string(), index.dump(1) + "\n");
    const bool tty = ::isatty(2) != 0;
    std::vector<std::string> names = o.only.empty() ? verify::experiment_names() : std::vector<std::string>{o.only};
    for (const auto& name : names) {
      std::function<void(int, int)> progress;
      if (tty)
        progress = [&err, &name](int done, int total) {
          err << "\rmdnpg experiments: " << name << " run " << done << " / " << total << std::flush;
        };
      const auto r = runner.run(name, progress);
      if (tty) err << "\n";
      if (root) write_file_atomically((folder / (r.id + ".json")).string(), r.document.dump(1) + "\n");
      out << r.summary << "\n" << std::flush;
    }
    return kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli

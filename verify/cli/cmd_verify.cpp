// mdnpg verify: the main job. The default verification on built-in models, then the report:
//   1. mdnpg check --suite default --sensitivity -> DIR/check.json, DIR/check.csv (every statement of the
//                                           paper, with the iterate corruption that flips each)
//   2. mdnpg rate (default study)        -> DIR/rate.json, DIR/rate.csv, DIR/cells/  (the O((nT)^-2/3) rate)
//   2b. mdnpg rate --schedule theorem    -> DIR/rate-theorem/  (the same with the Theorem's own constants,
//                                           W_omega = 0; mdnpg, ring, n in {1,2,4}, T in {10,100,1000}, 3 seeds)
//   2c. mdnpg rate --same-model          -> DIR/rate-same-model/  (identical tasks, so the slope in n is the
//                                           speedup alone: mdnpg, ring and complete, n in {1,2,4,8},
//                                           T in {100,1000}, 4 seeds)
//   3. mdnpg experiments --size reduced  -> DIR/experiments/*.json          (the paper's experiments)
//   4. mdnpg report --in DIR             -> DIR/report/report.html, report.md, figures/
// Each step is the subcommand itself (same options, same files), so a step can be rerun alone;
// the rate study resumes from its finished cells. --quick runs the small variant of each step
// (seconds; for tests). Exit code: the first non-zero exit code of a step (its message names it).
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <thread>

#include "command.hpp"
#include "parse.hpp"
#include "mdnpg/tabular/error.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {

Command make_verify_command() {
  Command c;
  c.name = "verify";
  c.summary = "the main job: check suite, rate study, paper experiments, then the HTML/Markdown report";
  c.run = [](const std::vector<std::string>& args, std::ostream& out, std::ostream& err) -> int {
    std::string dir = "mdnpg-results";
    std::uint64_t seed = 0;
    bool quick = false;
    int threads = 0;
    CLI::App app{
        "mdnpg verify: the default verification (check suite, rate study, paper experiments at reduced size) and the "
        "report"};
    app.add_option("--out", dir, "results folder (default mdnpg-results); the report goes to DIR/report/");
    app.add_flag("--quick", quick, "small variant of every step (seconds)");
    add_seed_option(app, seed, "root seed of every step");
    app.add_option("--threads", threads, "threads of the rate study and the experiments (0: all cores)")
        ->check(CLI::NonNegativeNumber);
    if (!parse_or_help(app, args, out)) return kExitOk;
    // 0 = all cores (the rate study reads 0 so itself; the experiments want the count).
    const int cores = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const std::string s = std::to_string(seed), th = std::to_string(cores);
    struct Step {
      Command cmd;
      std::vector<std::string> args;
    };
    std::vector<Step> steps = {
        {make_check_command(),
         {"--suite", quick ? "quick" : "default", "--seed", s, "--sensitivity", "--json", dir + "/check.json", "--csv",
          dir + "/check.csv"}},
        {make_rate_command(), {"--out", dir, "--root-seed", s, "--threads", th}},
        {make_rate_command(),
         {"--out", dir + "/rate-theorem", "--schedule", "theorem", "--algorithms", "mdnpg", "--topologies", "ring",
          "--agents", "1,2,4", "--iterations", quick ? "10,100" : "10,100,1000", "--seeds", quick ? "2" : "3",
          "--root-seed", s, "--threads", th}},
        {make_rate_command(),
         {"--out", dir + "/rate-same-model", "--same-model", "--algorithms", "mdnpg", "--topologies", "ring,complete",
          "--agents", quick ? "1,2,4" : "1,2,4,8", "--iterations", quick ? "10,100" : "100,1000", "--seeds",
          quick ? "2" : "4", "--root-seed", s, "--threads", th}},
        {make_experiments_command(), {"--out", dir, "--root-seed", s, "--threads", th}},
        {make_report_command(), {"--in", dir, "--out", dir + "/report"}},
    };
    if (quick) {
      steps[1].args.push_back("--quick");
      for (const char* a : {"--seeds", "2", "--iterations", "6"}) steps[4].args.push_back(a);
    }
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
      throw InvalidInput(printable(dir), "--out", "", printable(dir),
                         "a folder that can be created (" + ec.message() + ")");
    for (auto& st : steps) {
      out << "== mdnpg " << st.cmd.name;
      for (const auto& a : st.args) out << ' ' << printable(a);
      out << "\n" << std::flush;
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = st.cmd.run(st.args, out, err);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out << "   (" << std::fixed << std::setprecision(1) << secs << " s)\n" << std::defaultfloat << std::flush;
      if (rc != kExitOk) {
        err << "mdnpg verify: step 'mdnpg " << st.cmd.name << "' exited with " << rc << "\n";
        return rc;
      }
    }
    out << "report: " << printable((std::filesystem::absolute(dir) / "report" / "report.html").string()) << "\n";
    return kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli

// mdnpg: dispatch to the subcommands; maps exceptions to the pinned exit codes.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <chrono>
#include <memory>
#include <sstream>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "command.hpp"
#include "mpi_backend.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/memory.hpp"

namespace {
std::vector<mdnpg::cli::Command> commands() {
  return {mdnpg::cli::make_exact_command(),  mdnpg::cli::make_graph_command(), mdnpg::cli::make_run_command(),
          mdnpg::cli::make_trace_command(),  mdnpg::cli::make_check_command(), mdnpg::cli::make_rate_command(),
          mdnpg::cli::make_report_command(), mdnpg::cli::make_demo_command(),  mdnpg::cli::make_experiments_command(),
          mdnpg::cli::make_verify_command(), mdnpg::cli::make_audit_command()};
}

/// The option every command takes, --max-memory SIZE (or --max-memory=SIZE): removed from args and
/// set as the process's limit (tabular/memory.hpp) before the command parses the rest.
void take_max_memory(std::vector<std::string>& args) {
  for (std::size_t k = 0; k < args.size(); ++k) {
    std::string value;
    std::size_t n = 0;
    if (args[k] == "--max-memory") {
      if (k + 1 >= args.size())
        throw mdnpg::InvalidInput("options", "--max-memory", "", "missing", "a size, e.g. 512M or 4G");
      value = args[k + 1];
      n = 2;
    } else if (args[k].rfind("--max-memory=", 0) == 0) {
      value = args[k].substr(13);
      n = 1;
    } else {
      continue;
    }
    mdnpg::set_memory_limit(mdnpg::parse_memory_size(value, "options"));
    args.erase(args.begin() + static_cast<std::ptrdiff_t>(k), args.begin() + static_cast<std::ptrdiff_t>(k + n));
    --k;
  }
}

void usage(std::ostream& os) {
  os << "mdnpg: exact-model verification of decentralized natural policy gradient (MDNPG)\n\n"
        "usage: mdnpg <command> [options]   (mdnpg <command> --help for its options)\n"
        "every command also takes --max-memory SIZE (e.g. 512M, 4G; default half the machine's memory, or\n"
        "MDNPG_MAX_MEMORY): a computation whose memory estimate exceeds it is refused before it allocates\n\n"
        "commands:\n";
  for (const auto& c : commands())
    os << "  " << c.name << std::string(10 - std::min<std::size_t>(9, c.name.size()), ' ') << c.summary << "\n";
}

/// The command's exit code; under mpirun only rank 0 prints and writes (the others' output
/// streams discard), and an error that not every process shares ends all of them.
int dispatch(const mdnpg::cli::Command& c, std::vector<std::string> args, const mdnpg::cli::ProcessSession& session) {
  using namespace mdnpg::cli;
  const auto& procs = processes();
  std::ostringstream discard;
  const bool root = procs.rank() == 0;
  std::ostream& out = root ? std::cout : discard;
  std::ostream& err = root ? std::cerr : discard;
  // Across processes every error ends them all (MPI_Abort with the same exit code): an error found
  // by one process alone (rank 0's output files, a trace it cannot create) would leave the others
  // waiting in a collective. Rank 0 prints its message and aborts at once; another rank waits a
  // moment first, so that an error every process found (an invalid option) is printed once, by
  // rank 0, and prints its own (with its rank) only when rank 0 has not ended the run by then.
  const auto failed = [&](const std::string& message, int code) {
    if (root) std::cerr << message << std::flush;
    if (procs.size() > 1) {
      if (!root) {
        std::this_thread::sleep_for(std::chrono::seconds(2));
        std::cerr << "(rank " << procs.rank() << ") " << message << std::flush;
      }
      session.abort(code);
    }
    return code;
  };
  try {
    take_max_memory(args);
    if (procs.size() > 1 && !c.distributes)
      throw mdnpg::InvalidInput("mpirun", "processes", "", std::to_string(procs.size()),
                                "1 for mdnpg " + c.name + " (run, rate and experiments distribute over processes)");
    return c.run(args, out, err);
  } catch (const CLI::CallForHelp&) {
    return kExitOk;  // help was printed by the command
  } catch (const CLI::Error& e) {
    return failed("mdnpg " + c.name + ": " + e.what() + "\n(run 'mdnpg " + c.name + " --help')\n", kExitInvalid);
  } catch (const mdnpg::InvalidInput& e) {
    return failed("mdnpg " + c.name + ": error: " + e.what() + "\n", kExitInvalid);
  } catch (const std::bad_alloc&) {
    return failed("mdnpg " + c.name +
                      ": error: out of memory (an estimate missed an allocation: lower the sizes, or set --max-memory "
                      "below what the machine has)\n",
                  kExitInternal);
  } catch (const std::exception& e) {
    return failed("mdnpg " + c.name + ": internal error: " + e.what() + "\n", kExitInternal);
  }
}
}  // namespace

int main(int argc, char** argv) {
  using namespace mdnpg::cli;
  std::unique_ptr<ProcessSession> session;
  try {
    session = std::make_unique<ProcessSession>(&argc, &argv);
  } catch (const mdnpg::InvalidInput& e) {
    std::cerr << "mdnpg: error: " << e.what() << "\n";
    return kExitInvalid;
  }
  if (argc < 2) {
    if (processes().rank() == 0) usage(std::cout);
    return kExitOk;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    if (processes().rank() == 0) usage(std::cout);
    return kExitOk;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : commands())
    if (c.name == name) return dispatch(c, std::move(args), *session);
  std::cerr << "mdnpg: unknown command '" << name << "'\n";
  usage(std::cerr);
  return kExitInvalid;
}

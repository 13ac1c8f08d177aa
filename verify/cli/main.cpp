// mdnpg: dispatch to the subcommands; maps exceptions to the pinned exit codes.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "command.hpp"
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
}  // namespace

int main(int argc, char** argv) {
  using namespace mdnpg::cli;
  if (argc < 2) {
    usage(std::cout);
    return kExitOk;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(std::cout);
    return kExitOk;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : commands()) {
    if (c.name != name) continue;
    try {
      take_max_memory(args);
      return c.run(args, std::cout, std::cerr);
    } catch (const CLI::CallForHelp&) {
      return kExitOk;  // help was printed by the command
    } catch (const CLI::Error& e) {
      std::cerr << "mdnpg " << name << ": " << e.what() << "\n(run 'mdnpg " << name << " --help')\n";
      return kExitInvalid;
    } catch (const mdnpg::InvalidInput& e) {
      std::cerr << "mdnpg " << name << ": error: " << e.what() << "\n";
      return kExitInvalid;
    } catch (const std::bad_alloc&) {
      std::cerr << "mdnpg " << name << ": error: out of memory (an estimate missed an allocation: lower the sizes, "
                << "or set --max-memory below what the machine has)\n";
      return kExitInternal;
    } catch (const std::exception& e) {
      std::cerr << "mdnpg " << name << ": internal error: " << e.what() << "\n";
      return kExitInternal;
    }
  }
  std::cerr << "mdnpg: unknown command '" << name << "'\n";
  usage(std::cerr);
  return kExitInvalid;
}

// Option parsing shared by the subcommands: CLI11 on the subcommand's own arguments.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace mdnpg::cli {

/// Parses `args` (without the program and subcommand names) into `app`. Returns false after
/// printing the help to `out` when --help was asked for; other parse errors propagate as
/// CLI::Error (main maps them to exit code 2).
inline bool parse_or_help(CLI::App& app, const std::vector<std::string>& args, std::ostream& out) {
  std::vector<std::string> rev(args.rbegin(), args.rend());  // CLI11 consumes a reversed vector
  try {
    app.parse(rev);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return false;
  }
  return true;
}

}  // namespace mdnpg::cli

// Option parsing shared by the subcommands: CLI11 on the subcommand's own arguments.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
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

/// A root-seed option: an unsigned 64-bit integer. CLI11 would otherwise accept "-3" and wrap it
/// to 2^64 - 3; a negative or non-integer value is rejected (exit 2, naming the option).
inline CLI::Option* add_seed_option(CLI::App& app, std::uint64_t& seed, const std::string& description) {
  static const CLI::Validator unsigned_integer(
      [](std::string& v) -> std::string {
        std::uint64_t x = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        const bool ok = !v.empty() && ec == std::errc() && end == v.data() + v.size();
        return ok ? std::string() : "value '" + v + "' is not an integer in [0, 2^64 - 1]";
      },
      "UINT64");
  return app.add_option("--seed", seed, description)->check(unsigned_integer);
}

}  // namespace mdnpg::cli

// Run specs (--spec FILE): the resolved description of a command's run, embedded in its results
// file, from which the same command reproduces the results bit for bit.
//   {"format": "mdnpg-spec-1", "command": "run", "arguments": [every argument but the outputs],
//    "inputs": [{"flag": "--mdp", "path": "a.json", "sha256": "<64 hex>"}, ...]}
// `mdnpg run --spec FILE` reads FILE (a spec, or any results file with a "spec" key), refuses an
// input whose digest changed (exit 2 naming the file, the recorded and the actual digest) and runs
// with the recorded arguments; only output flags may be given beside --spec.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mdnpg::cli {

/// The flags whose values are input files (digested) and those that only name outputs or choose
/// the thread count (left out of the spec and allowed beside --spec).
const std::vector<std::string>& spec_input_flags();
const std::vector<std::string>& spec_output_flags();

/// The spec of `command` run with `args` (the arguments after the command name).
nlohmann::json make_spec(const std::string& command, const std::vector<std::string>& args);

/// args unchanged when they have no --spec; otherwise the spec's arguments followed by the output
/// flags of args. Throws InvalidInput for an unreadable spec, another command's spec, a flag other
/// than an output beside --spec, or an input whose digest changed.
std::vector<std::string> expand_spec(const std::string& command, const std::vector<std::string>& args);

}  // namespace mdnpg::cli

// Run specs (spec.hpp).
#include "spec.hpp"

#include <algorithm>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/json_input.hpp"
#include "mdnpg/tabular/model_io.hpp"
#include "mdnpg/verify/sha256.hpp"
#include "mdnpg/verify/user_inputs.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {
using json = nlohmann::json;
namespace {

bool in(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

/// "--flag=value" as ("--flag", "value"); "--flag" as ("--flag", "").
std::pair<std::string, std::string> split(const std::string& a) {
  const auto eq = a.find('=');
  if (a.rfind("--", 0) == 0 && eq != std::string::npos) return {a.substr(0, eq), a.substr(eq + 1)};
  return {a, ""};
}

/// Visits (flag, value, is_joined) of every flag that takes a value in `flags`, in order.
template <class F>
void each_valued(const std::vector<std::string>& args, const std::vector<std::string>& flags, F f) {
  for (std::size_t k = 0; k < args.size(); ++k) {
    const auto [flag, joined] = split(args[k]);
    if (!in(flags, flag)) continue;
    if (args[k].find('=') != std::string::npos) {
      f(flag, joined);
    } else if (k + 1 < args.size()) {
      f(flag, args[k + 1]);
      ++k;
    }
  }
}

}  // namespace

const std::vector<std::string>& spec_input_flags() {
  static const std::vector<std::string> f = {"--mdp",           "--cassandra", "--models",
                                             "--collaborative", "--matrix",    "--edges"};
  return f;
}
const std::vector<std::string>& spec_output_flags() {
  // --threads: results do not depend on it (bit-identical for every thread count), so it is not
  // part of what a spec fixes.
  static const std::vector<std::string> f = {"--json", "--csv", "--trace", "--trace-level", "--out", "--threads"};
  return f;
}

json make_spec(const std::string& command, const std::vector<std::string>& args) {
  json arguments = json::array(), inputs = json::array();
  for (std::size_t k = 0; k < args.size(); ++k) {
    const auto flag = split(args[k]).first;
    if (in(spec_output_flags(), flag)) {
      if (args[k].find('=') == std::string::npos) ++k;  // and its value
      continue;
    }
    arguments.push_back(args[k]);
  }
  each_valued(args, spec_input_flags(), [&](const std::string& flag, const std::string& path) {
    inputs.push_back({{"flag", flag}, {"path", path}, {"sha256", verify::sha256_file(path)}});
    if (flag == "--models")  // and every model file the list names
      for (const auto& e : verify::read_models_list(path))
        inputs.push_back({{"flag", "--models entry"}, {"path", e.path}, {"sha256", verify::sha256_file(e.path)}});
  });
  return {{"format", "mdnpg-spec-1"}, {"command", command}, {"arguments", arguments}, {"inputs", inputs}};
}

std::vector<std::string> expand_spec(const std::string& command, const std::vector<std::string>& args) {
  std::string file;
  std::vector<std::string> outputs;
  bool found = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const auto [flag, joined] = split(args[k]);
    if (flag == "--spec") {
      found = true;
      file = args[k].find('=') != std::string::npos ? joined : (k + 1 < args.size() ? args[++k] : "");
      continue;
    }
    if (in(spec_output_flags(), flag)) {
      outputs.push_back(args[k]);
      if (args[k].find('=') == std::string::npos && k + 1 < args.size()) outputs.push_back(args[++k]);
      continue;
    }
    outputs.push_back(args[k]);  // checked below
  }
  if (!found) return args;
  if (file.empty()) throw InvalidInput("options", "--spec", "", "missing", "a spec or results file");
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const auto flag = split(outputs[k]).first;
    if (!in(spec_output_flags(), flag))
      throw InvalidInput("options", printable(flag), "", "given with --spec",
                         "only output flags (--json, --csv, --trace, --trace-level, --out, --threads) beside --spec: "
                         "the spec fixes the run");
    if (outputs[k].find('=') == std::string::npos) ++k;
  }
  json root;
  try {
    root = parse_json_limited(tabular::read_text_file(file), file);
  } catch (const json::exception& e) {
    throw InvalidInput(file, std::string("not valid JSON (") + e.what() + ")");
  }
  const json& spec = root.is_object() && root.contains("spec") ? root["spec"] : root;
  if (!spec.is_object() || spec.value("format", "") != "mdnpg-spec-1")
    throw InvalidInput(file, "spec.format", "", "missing or other",
                       "\"mdnpg-spec-1\" (a spec, or a results file of mdnpg " + command + " with its \"spec\")");
  if (spec.value("command", "") != command)
    throw InvalidInput(file, "spec.command", "", printable(spec.value("command", "")), "\"" + command + "\"");
  const json& a = spec.contains("arguments") ? spec["arguments"] : json();
  const json& ins = spec.contains("inputs") ? spec["inputs"] : json();
  if (!a.is_array() || !ins.is_array())
    throw InvalidInput(file, "spec.arguments/inputs", "", "missing", "arrays (mdnpg-spec-1)");
  std::vector<std::string> out;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!a[k].is_string())
      throw InvalidInput(file, "spec.arguments", format_index({static_cast<long long>(k)}), a[k].dump(), "a string");
    out.push_back(a[k].get<std::string>());
    if (split(out.back()).first == "--spec")
      throw InvalidInput(file, "spec.arguments", format_index({static_cast<long long>(k)}), "--spec", "no nested spec");
  }
  for (std::size_t k = 0; k < ins.size(); ++k) {
    const json& e = ins[k];
    if (!e.is_object() || !e.contains("path") || !e["path"].is_string() || !e.contains("sha256") ||
        !e["sha256"].is_string())
      throw InvalidInput(file, "spec.inputs", format_index({static_cast<long long>(k)}), printable(e.dump()),
                         "{\"flag\", \"path\", \"sha256\"}");
    const std::string path = e["path"], want = e["sha256"], got = verify::sha256_file(path);
    if (got != want)
      throw InvalidInput(path, "sha256", "", got,
                         "= " + printable(want) + ", the digest recorded in " + file + " (the file changed since)");
  }
  out.insert(out.end(), outputs.begin(), outputs.end());
  return out;
}

}  // namespace mdnpg::cli

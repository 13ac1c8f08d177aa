// The one JSON parser of every reader (model, parameter, W, trace header, results files): a
// document nested deeper than kMaxJsonDepth is refused while it is parsed, before anything
// recursive (printing a value in an error message, destroying it) can exhaust the stack. The
// toolkit's own documents nest at most 5 levels (a results file: object, list of statements,
// statement, witness, matrix row); 64 leaves room for any user file of the pinned formats.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mdnpg {

inline constexpr int kMaxJsonDepth = 64;

/// json::parse(text) with the nesting limit: throws InvalidInput(source, "nesting depth", ...,
/// "at most 64 nested arrays/objects") past it; nlohmann's parse_error / out_of_range for bad
/// syntax or an overflowing number pass through unchanged (each reader words those itself).
nlohmann::json parse_json_limited(const std::string& text, const std::string& source);

/// A JSON value as an error message quotes it: its compact dump, cut to 40 characters ("..." at
/// the end when cut).
std::string brief_json(const nlohmann::json& j);

}  // namespace mdnpg

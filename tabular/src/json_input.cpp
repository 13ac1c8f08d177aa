// json_input.hpp.
#include "mdnpg/tabular/json_input.hpp"

#include "mdnpg/tabular/error.hpp"

namespace mdnpg {

nlohmann::json parse_json_limited(const std::string& text, const std::string& source) {
  // The callback sees the depth of every event; nlohmann's parser itself is iterative, so the
  // limit is enforced before a deep value exists.
  const nlohmann::json::parser_callback_t limit = [&source](int depth, nlohmann::json::parse_event_t event,
                                                            nlohmann::json&) {
    if (depth > kMaxJsonDepth &&
        (event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start))
      throw InvalidInput(source, "nesting depth", "", std::to_string(depth),
                         "at most " + std::to_string(kMaxJsonDepth) + " nested arrays/objects");
    return true;
  };
  return nlohmann::json::parse(text, limit);
}

std::string brief_json(const nlohmann::json& j) {
  std::string s = j.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

}  // namespace mdnpg

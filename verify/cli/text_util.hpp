// Text helpers of the CLI.
#pragma once

#include <cctype>
#include <string>

namespace mdnpg::cli {

/// A user-supplied string (model name, file name, option value) made safe for a terminal:
/// control and non-ASCII bytes become \xHH, so nothing a model file contains can move the
/// cursor or inject escape sequences.
inline std::string printable(const std::string& s) {
  static const char* hex = "0123456789abcdef";
  std::string o;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      o.push_back(static_cast<char>(c));
    } else {
      o += "\\x";
      o.push_back(hex[c >> 4]);
      o.push_back(hex[c & 15]);
    }
  }
  return o;
}

}  // namespace mdnpg::cli

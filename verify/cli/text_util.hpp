// Text helpers of the CLI.
#pragma once

#include <cctype>
#include <string>

#include "mdnpg/tabular/text.hpp"

namespace mdnpg::cli {

using mdnpg::printable;  // mdnpg/tabular/text.hpp

/// One word for a POSIX shell: unchanged when made of [A-Za-z0-9_./=:,+@%-] only, else in single
/// quotes with each ' written '\'' (so a file name can never run anything in a printed command).
inline std::string shell_word(const std::string& s) {
  bool plain = !s.empty();
  for (unsigned char c : s)
    if (!(std::isalnum(c) || std::string("_./=:,+@%-").find(static_cast<char>(c)) != std::string::npos)) plain = false;
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace mdnpg::cli

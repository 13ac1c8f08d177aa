#include "mdnpg/reports/escape.hpp"

#include <cctype>
#include <utility>

#include <cstring>

namespace mdnpg::reports {

std::string escape_html(const std::string& s) {
  std::string o;
  for (unsigned char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default:
        if (c >= 0x20 || c == '\t') o.push_back(static_cast<char>(c));
    }
  }
  return o;
}

std::string escape_gnuplot(const std::string& s) {
  std::string o;
  for (unsigned char c : s) {
    if (c < 0x20 || c == 0x7f) continue;  // no newlines: a title cannot end the command
    if (c == '\'') o += "''";             // the only escape of the single-quoted string itself
    // Enhanced text (gnuplot 5.4, checked on its svg output): inside single quotes a backslash
    // reaches the enhanced-text parser unchanged, which shows the next character literally, so
    // ONE backslash neutralises ^ _ @ & ~ { }, and two backslashes show one. (Two backslashes
    // before a markup character would show a backslash and then apply the markup.)
    else if (c == '\\' || std::strchr("^_@&~{}", c) != nullptr) {
      o.push_back('\\');
      o.push_back(static_cast<char>(c));
    } else {
      o.push_back(static_cast<char>(c));
    }
  }
  return o;
}

std::string paper_symbols(const std::string& s) {
  static const std::pair<const char*, const char*> kSymbols[] = {
      {"thetabar", "\u03b8\u0304"}, {"theta", "\u03b8"}, {"rho", "\u03c1"},    {"eta", "\u03b7"},   {"beta", "\u03b2"},
      {"gamma", "\u03b3"},          {"omega", "\u03c9"}, {"lambda", "\u03bb"}, {"sigma", "\u03c3"}, {"mu", "\u03bc"}};
  const auto letter = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; };
  std::string o;
  for (std::size_t i = 0; i < s.size();) {
    if (!letter(s[i])) {
      o += s[i++];
      continue;
    }
    std::size_t j = i;
    while (j < s.size() && letter(s[j])) ++j;
    const std::string word = s.substr(i, j - i);
    const char* greek = nullptr;
    for (const auto& [name, symbol] : kSymbols)
      if (word == name) greek = symbol;
    o += greek ? std::string(greek) : word;
    i = j;
  }
  return o;
}

std::string escape_markdown(const std::string& s) {
  std::string o;
  for (unsigned char c : s) {
    if (c < 0x20) continue;
    if (std::strchr("\\`*_{}[]()#+-!|<>", c) != nullptr) o.push_back('\\');
    o.push_back(static_cast<char>(c));
  }
  return o;
}

}  // namespace mdnpg::reports

#include "mdnpg/tabular/memory.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "mdnpg/tabular/error.hpp"

namespace mdnpg {
namespace {
std::atomic<std::uint64_t> g_limit{0};  // 0: the default

std::uint64_t default_limit() {
  if (const char* env = std::getenv("MDNPG_MAX_MEMORY"); env && *env) return parse_memory_size(env, "MDNPG_MAX_MEMORY");
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t{8} << 30;  // unknown machine: 8 GiB
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) / 2;
}
}  // namespace

std::uint64_t memory_limit() {
  const auto v = g_limit.load();
  return v != 0 ? v : default_limit();
}

void set_memory_limit(std::uint64_t bytes) { g_limit.store(bytes); }

std::uint64_t parse_memory_size(const std::string& text, const std::string& source) {
  const auto fail = [&] {
    return InvalidInput(source, "max-memory", "", printable(text),
                        "a size in bytes >= 1 and < 2^63, optionally with K, M, G or T (powers of 1024), e.g. 512M");
  };
  if (text.empty() || text.size() > 32) throw fail();
  std::size_t end = 0;
  double x = 0;
  try {
    x = std::stod(text, &end);
  } catch (const std::exception&) {
    throw fail();
  }
  double scale = 1;
  if (end < text.size()) {
    if (end + 1 != text.size()) throw fail();
    switch (text[end]) {
      case 'K':
      case 'k': scale = 0x1p10; break;
      case 'M':
      case 'm': scale = 0x1p20; break;
      case 'G':
      case 'g': scale = 0x1p30; break;
      case 'T':
      case 't': scale = 0x1p40; break;
      default: throw fail();
    }
  }
  const double bytes = x * scale;
  if (!(std::isfinite(bytes) && bytes >= 1 && bytes < 0x1p63)) throw fail();
  return static_cast<std::uint64_t>(bytes);
}

void require_memory(const std::string& what, double bytes, const std::string& formula) {
  const auto limit = memory_limit();
  if (!(bytes <= static_cast<double>(limit)))
    throw InvalidInput(what, "memory", "", format_value(bytes) + " bytes (" + formula + ")",
                       "at most the limit of " + format_value(static_cast<double>(limit)) +
                           " bytes (mdnpg --max-memory SIZE or MDNPG_MAX_MEMORY; default half the machine's memory)");
}

}  // namespace mdnpg

// The limit on the memory one computation may ask for, checked before it allocates: a request
// whose estimate exceeds the limit is refused with the estimate, the formula behind it and the
// limit (InvalidInput, exit 2), so that no input file or option can exhaust the machine. The
// estimates are of the dominant arrays (state distributions, value tables, Fisher blocks, dense
// matrices, the rows of a model), not of every byte; the limit is a guard, not an accountant.
#pragma once

#include <cstdint>
#include <string>

namespace mdnpg {

/// The limit in bytes: set_memory_limit's value, else MDNPG_MAX_MEMORY from the environment
/// (a size as parse_memory_size reads it), else half of the machine's physical memory.
std::uint64_t memory_limit();
/// Sets the limit for this process (bytes >= 1; `mdnpg --max-memory SIZE`); 0 restores the default.
void set_memory_limit(std::uint64_t bytes);
/// "1000000", "512K", "64M", "2G", "1T" (powers of 1024; a decimal mantissa is allowed: "1.5G").
/// Throws InvalidInput naming `source` for anything else, or for a size < 1 byte or >= 2^63.
std::uint64_t parse_memory_size(const std::string& text, const std::string& source);

/// Throws InvalidInput("<what>", "memory", ...) when `bytes` (an estimate, computed in double so
/// that it cannot overflow) exceeds memory_limit(); `formula` says how it was estimated.
void require_memory(const std::string& what, double bytes, const std::string& formula);

}  // namespace mdnpg

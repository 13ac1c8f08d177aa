// The shape of every fuzz harness (tests/fuzz/README.md): the input is handed to one reader; the
// reader either accepts it or rejects it with the project's input error (InvalidInput, or
// ReportInputError for the results files), which is the documented exit 2. Anything else, an
// uncaught exception of another type, a crash, a sanitizer report, a hang or memory exhaustion,
// is a finding: libFuzzer (or the replay driver) stops on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/memory.hpp"

/// The harness body, with the input as `in` (a std::string of the bytes).
#define MDNPG_FUZZ_TARGET(...)                                                         \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                                 \
    mdnpg::set_memory_limit(std::uint64_t{32} << 20); /* inputs stay small and fast */ \
    return 0;                                                                          \
  }                                                                                    \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {  \
    const std::string in(reinterpret_cast<const char*>(data), size);                   \
    try {                                                                              \
      __VA_ARGS__                                                                      \
    } catch (const mdnpg::InvalidInput&) {                                             \
    }                                                                                  \
    return 0;                                                                          \
  }

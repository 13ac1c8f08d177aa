// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits: the digest by which a run
// spec and the rate study's fingerprint name the user's input files, so that a changed file is
// refused instead of silently giving other results.
#pragma once

#include <string>

namespace mdnpg::verify {

std::string sha256_hex(const std::string& bytes);
/// sha256_hex of the file's bytes (tabular::read_text_file: InvalidInput naming an unreadable path).
std::string sha256_file(const std::string& path);

}  // namespace mdnpg::verify

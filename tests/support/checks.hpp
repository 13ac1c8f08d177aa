// Test support for the checks' results.
#pragma once

#include <vector>

#include "mdnpg/proofs_checks/check_result.hpp"

namespace mdnpg::test {

/// The number of results with verdict v.
inline int count_verdict(const std::vector<proofs_checks::CheckResult>& res, proofs_checks::Verdict v) {
  int k = 0;
  for (const auto& r : res) k += r.verdict == v;
  return k;
}

}  // namespace mdnpg::test

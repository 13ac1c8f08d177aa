// Test support shared by the test sources of every component: the unit roundoff, vector
// comparisons and file helpers. One definition each: the release and sanitizer builds compile an
// executable's test sources together (CMAKE_UNITY_BUILD), so a helper defined in two test files
// would collide; a test file keeps only what is its own.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::test {

/// u = 2^-53, the unit roundoff of double, in the tolerances written next to the assertions.
inline constexpr double kU = tol::kUnitRoundoff;

/// max_i |a_i - b_i| (infinity when the sizes differ).
inline double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) e = std::max(e, std::abs(a[i] - b[i]));
  return a.size() == b.size() ? e : INFINITY;
}
/// max_i |a_i|.
inline double max_abs(const std::vector<double>& a) {
  double e = 0;
  for (double x : a) e = std::max(e, std::abs(x));
  return e;
}

/// The whole file as bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

/// A text that must reach HTML, gnuplot and shells only escaped: a script tag, quotes, a shell
/// command, a gnuplot command after a newline.
inline const std::string kHostile =
    "</script><script>alert(1)</script>\"; system(\"rm\") ' ; system('touch PWNED') \n set output 'x'";

}  // namespace mdnpg::test

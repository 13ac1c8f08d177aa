// The one index conversion the tabular sources share (one definition: the release and sanitizer
// builds compile a library's sources together, CMAKE_UNITY_BUILD).
#pragma once

#include <cstddef>

namespace mdnpg::tabular::detail {

/// A non-negative index or size (long long, the models' index type) as std::size_t.
inline std::size_t uz(long long x) { return static_cast<std::size_t>(x); }

}  // namespace mdnpg::tabular::detail

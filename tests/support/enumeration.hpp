// Test support for exact expectations by enumeration (tabular::for_each_trajectory): a visited
// trajectory as the estimators' Trajectory.
#pragma once

#include <vector>

#include "mdnpg/core/sampling.hpp"
#include "mdnpg/tabular/enumeration.hpp"

namespace mdnpg::test {

inline core::Trajectory to_trajectory(const tabular::TrajectoryVisit& v) {
  return {std::vector<int>(v.states.begin(), v.states.end()), std::vector<int>(v.actions.begin(), v.actions.end()),
          std::vector<double>(v.rewards.begin(), v.rewards.end())};
}

}  // namespace mdnpg::test

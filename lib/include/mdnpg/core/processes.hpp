// The processes a command runs on: one, or the K of `mpirun -n K` (the MPI backend of the
// executable, lib/MPI.md). The collective operations the distributed parts of the toolkit need,
// behind an interface, so that the rate study and the experiments do not depend on MPI: the
// sweeps hand cells out by rank and gather the finished cells' bytes at rank 0, which writes.
#pragma once

#include <string>
#include <vector>

namespace mdnpg::core {

class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  /// Every process's `mine`, in rank order, at rank 0; an empty vector elsewhere.
  virtual std::vector<std::string> gather(const std::string& mine) const { return {mine}; }
  /// Every process's `mine`, in rank order, in every process.
  virtual std::vector<std::string> all_gather(const std::string& mine) const { return {mine}; }
};

/// The group of this process alone.
const ProcessGroup& one_process();

}  // namespace mdnpg::core

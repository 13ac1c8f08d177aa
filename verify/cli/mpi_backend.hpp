// The MPI backend of the executable (lib/MPI.md): the only code that includes <mpi.h>. Under
// `mpirun -n K` (the launcher's environment says so) main() starts MPI, and the commands that
// distribute (run, rate, experiments) take the process group and a communicator from here;
// everything else in the toolkit sees only core::ProcessGroup and core::Communicator. Without
// a launcher MPI is never initialised, and a build without MPI refuses a launch of K > 1.
#pragma once

#include <Eigen/Sparse>
#include <memory>

#include "mdnpg/core/communicator.hpp"
#include "mdnpg/core/processes.hpp"

namespace mdnpg::cli {

/// The number of processes an MPI launcher started (OMPI_COMM_WORLD_SIZE of Open MPI, PMI_SIZE
/// of MPICH), 0 when not started by one.
int launched_processes();

/// True when this executable was built with MPI (MDNPG_HAVE_MPI).
bool built_with_mpi();

/// MPI for the lifetime of main(): initialised when launched (a build without MPI launched with
/// K > 1 throws InvalidInput: K copies would write the same files), finalised at the end.
class ProcessSession {
 public:
  ProcessSession(int* argc, char*** argv);
  ~ProcessSession();
  ProcessSession(const ProcessSession&) = delete;
  ProcessSession& operator=(const ProcessSession&) = delete;
  /// Ends every process at once with `code` (after an error that not every process may share).
  [[noreturn]] void abort(int code) const;
};

/// The processes of this run: one, or the K of mpirun.
const core::ProcessGroup& processes();

/// The communicator of W for this run: InProcessCommunicator in one process; across K
/// processes the MPI one (agents in contiguous blocks, agent_block; the mixing step by
/// neighbourhood collectives on a distributed graph of the ranks W couples).
std::unique_ptr<core::Communicator> make_communicator(const Eigen::SparseMatrix<double, Eigen::RowMajor>& W);

}  // namespace mdnpg::cli

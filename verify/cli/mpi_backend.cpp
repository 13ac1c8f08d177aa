// The MPI backend (mpi_backend.hpp, lib/MPI.md).
#include "mpi_backend.hpp"

#include <algorithm>
#include <climits>
#include <limits>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "mdnpg/tabular/error.hpp"

#ifdef MDNPG_HAVE_MPI
#include <mpi.h>
#endif

namespace mdnpg::cli {
namespace {
bool g_mpi_started = false;

int launcher_env(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return 0;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return (*end == '\0' && x > 0 && x < INT_MAX) ? static_cast<int>(x) : 0;
}

#ifdef MDNPG_HAVE_MPI
void mpi_check(int rc, const char* what) {
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(std::string("MPI: ") + what + " failed (code " + std::to_string(rc) + ")");
}

int mpi_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error(std::string("MPI: ") + what + " exceeds INT_MAX elements (" + std::to_string(n) + ")");
  return static_cast<int>(n);
}

class MpiProcesses final : public core::ProcessGroup {
 public:
  int rank() const override {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
  int size() const override {
    int k = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &k);
    return k;
  }
  std::vector<std::string> gather(const std::string& mine) const override {
    const int len = mpi_count(mine.size(), "a gathered string");
    std::vector<int> lens(static_cast<std::size_t>(size()));
    mpi_check(MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
    Concatenated c(rank() == 0 ? lens : std::vector<int>(lens.size(), 0));
    mpi_check(MPI_Gatherv(mine.data(), len, MPI_BYTE, c.bytes.data(), c.lens.data(), c.displs.data(), MPI_BYTE, 0,
                          MPI_COMM_WORLD),
              "MPI_Gatherv");
    return rank() == 0 ? c.split() : std::vector<std::string>{};
  }
  std::vector<std::string> all_gather(const std::string& mine) const override {
    const int len = mpi_count(mine.size(), "a gathered string");
    std::vector<int> lens(static_cast<std::size_t>(size()));
    mpi_check(MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
    Concatenated c(lens);
    mpi_check(MPI_Allgatherv(mine.data(), len, MPI_BYTE, c.bytes.data(), c.lens.data(), c.displs.data(), MPI_BYTE,
                             MPI_COMM_WORLD),
              "MPI_Allgatherv");
    return c.split();
  }

 private:
  /// The receive buffer of a gather of strings of lengths `lens` (rank order): their offsets, room
  /// for all of them, and the split back into strings.
  struct Concatenated {
    std::vector<int> lens, displs;
    std::string bytes;
    explicit Concatenated(std::vector<int> l) : lens(std::move(l)) {
      std::size_t total = 0;
      for (int n : lens) {
        displs.push_back(mpi_count(total, "the gathered bytes"));
        total += static_cast<std::size_t>(n);
      }
      bytes.assign(std::max<std::size_t>(total, 1), '\0');
    }
    std::vector<std::string> split() const {
      std::vector<std::string> out;
      for (std::size_t q = 0; q < lens.size(); ++q)
        out.push_back(bytes.substr(static_cast<std::size_t>(displs[q]), static_cast<std::size_t>(lens[q])));
      return out;
    }
  };

 public:
};

/// Agents in contiguous blocks (core::agent_block); the mixing step by MPI_Neighbor_alltoallv on
/// the distributed graph of the ranks whose agents W couples; the records' columns by allgather.
class MpiCommunicator final : public core::Communicator {
 public:
  explicit MpiCommunicator(const Eigen::SparseMatrix<double, Eigen::RowMajor>& W) : W_(W) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
    n_ = static_cast<int>(W_.rows());
    for (int r = 0; r < ranks_; ++r) blocks_.push_back(core::agent_block(n_, ranks_, r));
    local_ = blocks_[static_cast<std::size_t>(rank_)];
    W_rows_ = W_.middleRows(local_.begin, local_.size());
    // Every process holds W, so the lists below agree without a message: rank q needs column j
    // of this process when an agent i of q has W_ij != 0 for a local j, and conversely.
    std::map<int, std::set<int>> need, give;
    for (int i = 0; i < n_; ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(W_, i); it; ++it) {
        const int j = static_cast<int>(it.col());
        const int oi = owner(i), oj = owner(j);
        if (oi == oj) continue;
        if (oi == rank_) need[oj].insert(j);
        if (oj == rank_) give[oi].insert(j);
      }
    for (const auto& [q, cols] : need) {
      sources_.push_back(q);
      recv_cols_.emplace_back(cols.begin(), cols.end());
    }
    for (const auto& [q, cols] : give) {
      dests_.push_back(q);
      send_cols_.emplace_back(cols.begin(), cols.end());
    }
    const int dummy = 0;
    mpi_check(MPI_Dist_graph_create_adjacent(MPI_COMM_WORLD, static_cast<int>(sources_.size()),
                                             sources_.empty() ? &dummy : sources_.data(), MPI_UNWEIGHTED,
                                             static_cast<int>(dests_.size()), dests_.empty() ? &dummy : dests_.data(),
                                             MPI_UNWEIGHTED, MPI_INFO_NULL, 0, &graph_),
              "MPI_Dist_graph_create_adjacent");
  }
  ~MpiCommunicator() override {
    if (graph_ != MPI_COMM_NULL) MPI_Comm_free(&graph_);
  }
  MpiCommunicator(const MpiCommunicator&) = delete;
  MpiCommunicator& operator=(const MpiCommunicator&) = delete;

  int num_agents() const override { return n_; }
  core::AgentRange local_agents() const override { return local_; }
  int ranks() const override { return ranks_; }
  const Eigen::SparseMatrix<double, Eigen::RowMajor>* mixing_matrix() const override { return &W_; }

  void mix(Eigen::MatrixXd& X) const override {
    const auto d = static_cast<std::size_t>(X.rows());
    std::vector<int> scount, sdispl, rcount, rdispl;
    std::vector<double> sbuf, rbuf;
    for (const auto& cols : send_cols_) {
      sdispl.push_back(mpi_count(sbuf.size(), "the mixing message"));
      for (int j : cols) sbuf.insert(sbuf.end(), X.col(j).data(), X.col(j).data() + d);
      scount.push_back(mpi_count(cols.size() * d, "the mixing message"));
    }
    std::size_t total = 0;
    for (const auto& cols : recv_cols_) {
      rdispl.push_back(mpi_count(total, "the mixing message"));
      rcount.push_back(mpi_count(cols.size() * d, "the mixing message"));
      total += cols.size() * d;
    }
    rbuf.resize(total);
    const int idummy = 0;
    double ddummy = 0;
    const auto ip = [&](const std::vector<int>& v) { return v.empty() ? &idummy : v.data(); };
    mpi_check(MPI_Neighbor_alltoallv(sbuf.empty() ? &ddummy : sbuf.data(), ip(scount), ip(sdispl), MPI_DOUBLE,
                                     rbuf.empty() ? &ddummy : rbuf.data(), ip(rcount), ip(rdispl), MPI_DOUBLE, graph_),
              "MPI_Neighbor_alltoallv");
    // The local columns as they are, the neighbours' columns as received, every other column NaN:
    // the mix reads nothing but what this process owns or was sent (a broken exchange shows in
    // the records, which tests/cli/mpi_cli.py compares with one process's).
    Eigen::MatrixXd in = Eigen::MatrixXd::Constant(X.rows(), X.cols(), std::numeric_limits<double>::quiet_NaN());
    in.middleCols(local_.begin, local_.size()) = X.middleCols(local_.begin, local_.size());
    std::size_t at = 0;
    for (const auto& cols : recv_cols_)
      for (int j : cols) {
        std::copy(rbuf.begin() + static_cast<std::ptrdiff_t>(at), rbuf.begin() + static_cast<std::ptrdiff_t>(at + d),
                  in.col(j).data());
        at += d;
      }
    X.middleCols(local_.begin, local_.size()) = core::mix_local_columns(W_rows_, in);
    share(X);  // every column current everywhere (Communicator::mix)
  }

  void share(Eigen::MatrixXd& X) const override { allgather(X.data(), static_cast<std::size_t>(X.rows())); }
  void share(std::vector<double>& v) const override { allgather(v.data(), 1); }

 private:
  int owner(int i) const {
    for (int r = 0; r < ranks_; ++r)
      if (blocks_[static_cast<std::size_t>(r)].contains(i)) return r;
    return -1;
  }
  /// Column-major blocks of `per_agent` numbers each: agent i's at data + i * per_agent.
  void allgather(double* data, std::size_t per_agent) const {
    std::vector<int> counts, displs;
    for (const auto& b : blocks_) {
      counts.push_back(mpi_count(static_cast<std::size_t>(b.size()) * per_agent, "a shared matrix"));
      displs.push_back(mpi_count(static_cast<std::size_t>(b.begin) * per_agent, "a shared matrix"));
    }
    double dummy = 0;
    mpi_check(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, data ? data : &dummy, counts.data(), displs.data(),
                             MPI_DOUBLE, MPI_COMM_WORLD),
              "MPI_Allgatherv");
  }

  Eigen::SparseMatrix<double, Eigen::RowMajor> W_, W_rows_;
  int rank_ = 0, ranks_ = 1, n_ = 0;
  core::AgentRange local_;
  std::vector<core::AgentRange> blocks_;
  std::vector<int> sources_, dests_;
  std::vector<std::vector<int>> recv_cols_, send_cols_;
  MPI_Comm graph_ = MPI_COMM_NULL;
};
#endif
}  // namespace

int launched_processes() {
  if (const int k = launcher_env("OMPI_COMM_WORLD_SIZE")) return k;
  return launcher_env("PMI_SIZE");
}

bool built_with_mpi() {
#ifdef MDNPG_HAVE_MPI
  return true;
#else
  return false;
#endif
}

ProcessSession::ProcessSession(int* argc, char*** argv) {
  const int k = launched_processes();
  if (k == 0) return;
#ifdef MDNPG_HAVE_MPI
  mpi_check(MPI_Init(argc, argv), "MPI_Init");
  g_mpi_started = true;
#else
  (void)argc;
  (void)argv;
  if (k > 1)
    throw InvalidInput("mpirun", "processes", "", std::to_string(k),
                       "1: this mdnpg was built without MPI (install libopenmpi-dev, bash .ci/setup.sh --tests, and "
                       "reconfigure), so " +
                           std::to_string(k) + " copies would each write the same files");
#endif
}

ProcessSession::~ProcessSession() {
#ifdef MDNPG_HAVE_MPI
  if (g_mpi_started) MPI_Finalize();
#endif
}

void ProcessSession::abort(int code) const {
#ifdef MDNPG_HAVE_MPI
  if (g_mpi_started) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

const core::ProcessGroup& processes() {
#ifdef MDNPG_HAVE_MPI
  static const MpiProcesses mpi;
  if (g_mpi_started) return mpi;
#endif
  return core::one_process();
}

std::unique_ptr<core::Communicator> make_communicator(const Eigen::SparseMatrix<double, Eigen::RowMajor>& W) {
#ifdef MDNPG_HAVE_MPI
  if (g_mpi_started && processes().size() > 1) return std::make_unique<MpiCommunicator>(W);
#endif
  return std::make_unique<core::InProcessCommunicator>(W);
}

}  // namespace mdnpg::cli

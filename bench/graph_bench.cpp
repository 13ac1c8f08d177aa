// Benchmark of rho = ||W - J/n||_2 (eq. `def rho`) with the sparse engine (matrix-free Lanczos,
// Spectra) on a ring and a 2-D torus of n = 10^4, 10^5, 10^6 agents (uniform weights: the
// paper's ring (I + A)/3 and its torus analogue (I + A)/5), and the sparse/dense time ratio at
// n = 2000 measured in the same run. Each rho is compared with its closed form:
//   ring:  rho = 1/3 + 2/3 cos(2 pi / n)                (1 - rho ~ 13.2 / n^2)
//   torus: rho = (3 + 2 cos(2 pi / L)) / 5, L = the longer side (-3/5 is smaller in modulus)
// so the table shows what the Lanczos run actually achieved against what it reports (status,
// residual, certified bracket). The circulant engine (the closed-form spectrum of a circulant W,
// lib/src/graph/circulant.cpp) runs on the ring of 4000 and 10^6 and the torus of 1000^2 beside
// the sparse engine on the same W in the same run: its time is reported as a ratio to Lanczos'.
// Run: build/bin/graph_bench (about three minutes on one core).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mdnpg/core/graph.hpp"

namespace {

using namespace mdnpg::graph;

const double kPi = std::acos(-1.0);

struct Shape {
  int rows, cols;  // rows = 1: ring of cols agents
};

Shape torus_shape(int n) {
  if (n == 10000) return {100, 100};
  if (n == 100000) return {250, 400};
  if (n == 1000000) return {1000, 1000};
  if (n == 2000) return {40, 50};
  return {0, 0};
}

const SparseMatrix& matrix(const std::string& kind, int n) {
  static std::map<std::pair<std::string, int>, SparseMatrix> cache;
  auto it = cache.find({kind, n});
  if (it != cache.end()) return it->second;
  const Graph g = kind == "ring" ? ring_graph(n) : torus_graph(torus_shape(n).rows, torus_shape(n).cols);
  return cache[{kind, n}] = mixing_matrix(g, WeightScheme::Uniform);
}

double exact_rho(const std::string& kind, int n) {
  if (kind == "ring") return 1.0 / 3.0 + 2.0 / 3.0 * std::cos(2 * kPi / n);
  const Shape s = torus_shape(n);
  return (3.0 + 2.0 * std::cos(2 * kPi / std::max(s.rows, s.cols))) / 5.0;
}

struct Row {
  std::string name;
  double seconds = 0, rho = 0, exact = 0, lower = 0, upper = 0, residual = 0, error_bound = 0;
  std::string status;
  int restarts = 0;
  long long matvecs = 0;
};
std::vector<Row> g_rows;
std::vector<std::string> g_ratios;

SpectralOptions sparse_options() { return {.engine = Engine::Sparse, .compute_extras = false}; }

void record(const std::string& name, const std::string& kind, int n, const SpectralReport& r, double seconds,
            benchmark::State& state) {
  Row row{name,
          seconds,
          r.rho.value,
          exact_rho(kind, n),
          r.rho_lower,
          r.rho_upper,
          r.rho.residual,
          r.rho.error_bound.value_or(0.0),
          status_name(r.rho.status),
          r.rho.restarts,
          r.rho.matvecs};
  state.counters["abs_err"] = std::abs(row.rho - row.exact);
  state.counters["one_minus_rho"] = 1.0 - row.exact;
  state.counters["residual"] = row.residual;
  state.counters["converged"] = r.rho.status == SolveStatus::Converged ? 1 : 0;
  state.counters["restarts"] = row.restarts;
  state.counters["matvecs"] = static_cast<double>(row.matvecs);
  g_rows.push_back(row);
}

void BM_SparseRho(benchmark::State& state, const std::string& kind) {
  const int n = static_cast<int>(state.range(0));
  const SparseMatrix& W = matrix(kind, n);  // built outside the timed region
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const SpectralReport r = spectral_analysis(W, sparse_options());
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(r.rho.value);
    record("sparse " + kind + " n=" + std::to_string(n), kind, n, r, dt, state);
  }
}

/// Dense and sparse on the same W in one iteration; the ratio is the headline counter.
void BM_SparseOverDense(benchmark::State& state, const std::string& kind) {
  const int n = static_cast<int>(state.range(0));
  const SparseMatrix& W = matrix(kind, n);
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    const SpectralReport d = spectral_analysis(W, {.engine = Engine::Dense, .compute_extras = false});
    const double td = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    const SpectralReport s = spectral_analysis(W, sparse_options());
    const double ts = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(d.rho.value + s.rho.value);
    state.counters["dense_s"] = td;
    state.counters["sparse_s"] = ts;
    state.counters["sparse_over_dense"] = ts / td;
    record("dense  " + kind + " n=" + std::to_string(n), kind, n, d, td, state);
    record("sparse " + kind + " n=" + std::to_string(n), kind, n, s, ts, state);
    char line[200];
    std::snprintf(line, sizeof line, "%s n=%d: sparse %.3f s / dense %.3f s = %.4f (|rho_s - rho_d| = %.2e)",
                  kind.c_str(), n, ts, td, ts / td, std::abs(s.rho.value - d.rho.value));
    g_ratios.emplace_back(line);
  }
}

/// The circulant engine and Lanczos on the same W in one iteration; the ratio is the headline.
void BM_CirculantOverSparse(benchmark::State& state, const std::string& kind) {
  const int n = static_cast<int>(state.range(0));
  const SparseMatrix& W = matrix(kind, n);
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    const SpectralReport c = spectral_analysis(W, {.engine = Engine::Circulant, .compute_extras = false});
    const double tc = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    const SpectralReport s = spectral_analysis(W, sparse_options());
    const double ts = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(c.rho.value + s.rho.value);
    state.counters["circulant_s"] = tc;
    state.counters["sparse_s"] = ts;
    state.counters["circulant_over_sparse"] = tc / ts;
    record("circulant " + kind + " n=" + std::to_string(n), kind, n, c, tc, state);
    record("sparse " + kind + " n=" + std::to_string(n), kind, n, s, ts, state);
    char line[240];
    std::snprintf(line, sizeof line,
                  "%s n=%d: circulant %.3f s / sparse %.3f s = %.4f (|rho_c - exact| = %.2e, |rho_s - exact| = %.2e)",
                  kind.c_str(), n, tc, ts, tc / ts, std::abs(c.rho.value - exact_rho(kind, n)),
                  std::abs(s.rho.value - exact_rho(kind, n)));
    g_ratios.emplace_back(line);
  }
}

BENCHMARK_CAPTURE(BM_SparseRho, ring, std::string("ring"))
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SparseRho, torus, std::string("torus"))
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SparseOverDense, ring, std::string("ring"))->Arg(2000)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SparseOverDense, torus, std::string("torus"))->Arg(2000)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_CirculantOverSparse, ring, std::string("ring"))
    ->Arg(4000)
    ->Arg(1000000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_CirculantOverSparse, torus, std::string("torus"))
    ->Arg(1000000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\nrho = ||W - J/n||_2, uniform weights; exact = closed form; [lower, upper] is the certified bracket\n");
  std::printf("%-26s %8s %-13s %8s %9s %20s %10s %10s %10s %10s\n", "case", "time s", "status", "restarts", "matvecs",
              "rho", "|rho-exact|", "1-exact", "residual", "upper-lower");
  for (const Row& r : g_rows)
    std::printf("%-26s %8.3f %-13s %8d %9lld %20.17f %10.2e %10.2e %10.2e %10.2e\n", r.name.c_str(), r.seconds,
                r.status.c_str(), r.restarts, r.matvecs, r.rho, std::abs(r.rho - r.exact), 1.0 - r.exact, r.residual,
                r.upper - r.lower);
  std::printf("\ntime ratios measured in the same run (sparse / dense at n = 2000; circulant / sparse):\n");
  for (const auto& l : g_ratios) std::printf("  %s\n", l.c_str());
  return 0;
}

// Probe parameters of the assumption group (random theta at several scales), deterministic in the seed.
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::proofs_checks {

std::vector<double> default_probe_scales() { return {1.0, 10.0, 100.0}; }

std::vector<std::vector<double>> probe_thetas(int d, const ProbeOptions& p) {
  std::vector<std::vector<double>> out;
  std::uint64_t stream = 0;
  for (double scale : p.scales)
    for (int k = 0; k < p.per_scale; ++k) {
      Rng rng(derive_seed(p.seed, 7000 + stream++));
      std::vector<double> th(static_cast<std::size_t>(d));
      for (auto& x : th) x = rng.uniform(-scale, scale);
      out.push_back(std::move(th));
    }
  return out;
}

}  // namespace mdnpg::proofs_checks

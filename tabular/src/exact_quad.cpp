// Explicit instantiation of the exact calculus for Quad.
#include "mdnpg/tabular/detail/exact_impl.hpp"

namespace mdnpg::tabular {
MDNPG_EXACT_DECLARE(Quad, )
template std::vector<Quad> value_hessian(const TabularMdp&, const SoftmaxPolicy<Quad>&);
}  // namespace mdnpg::tabular

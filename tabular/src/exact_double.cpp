// Explicit instantiation of the exact calculus for double.
#include "mdnpg/tabular/detail/exact_impl.hpp"

namespace mdnpg::tabular {
MDNPG_EXACT_DECLARE(double, )
template std::vector<double> value_hessian(const TabularMdp&, const SoftmaxPolicy<double>&);
}  // namespace mdnpg::tabular

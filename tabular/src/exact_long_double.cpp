// Explicit instantiation of the exact calculus for long double.
#include "mdnpg/tabular/detail/exact_impl.hpp"

namespace mdnpg::tabular {
MDNPG_EXACT_DECLARE(long double, )
template std::vector<long double> value_hessian(const TabularMdp&, const SoftmaxPolicy<long double>&);
}  // namespace mdnpg::tabular

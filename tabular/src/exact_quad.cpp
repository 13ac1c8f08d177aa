// Explicit instantiation of the exact calculus for Quad.
#include "mdnpg/tabular/detail/exact_impl.hpp"

namespace mdnpg::tabular {
MDNPG_EXACT_DECLARE(Quad, )
}  // namespace mdnpg::tabular

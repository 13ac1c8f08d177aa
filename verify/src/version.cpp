#include "mdnpg/verify/version.hpp"

namespace mdnpg::verify {
const char* version() { return "0.1.0"; }
}  // namespace mdnpg::verify

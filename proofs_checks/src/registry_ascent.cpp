#include "mdnpg/proofs_checks/suite.hpp"

namespace mdnpg::proofs_checks {

std::vector<Statement> ascent_statements() { return {}; }

}  // namespace mdnpg::proofs_checks

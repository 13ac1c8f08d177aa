#include "mdnpg/proofs_checks/suite.hpp"

namespace mdnpg::proofs_checks {

std::vector<Statement> assumption_statements() { return {}; }

}  // namespace mdnpg::proofs_checks

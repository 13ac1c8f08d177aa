#include "mdnpg/proofs_checks/suite.hpp"

namespace mdnpg::proofs_checks {

std::vector<Statement> theorem_statements() { return {}; }

}  // namespace mdnpg::proofs_checks

// Placeholder until the graph command lands (issue 3).
#include "command.hpp"
#include "mdnpg/tabular/error.hpp"
namespace mdnpg::cli {
Command make_graph_command() {
  return {"graph", "communication graphs, mixing matrices W and the spectral gap rho (not yet built)",
          [](const std::vector<std::string>&, std::ostream&, std::ostream&) -> int {
            throw InvalidInput("graph", "command", "", "graph", "not implemented yet");
          }};
}
}  // namespace mdnpg::cli

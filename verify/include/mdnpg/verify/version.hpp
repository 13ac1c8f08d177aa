// mdnpg::verify — the experiment runners (check suites, rate sweeps, paper reproductions) of
// later issues live here; the command line (verify/cli) is built on it.
#pragma once

namespace mdnpg::verify {
/// The toolkit's version, echoed in results files.
const char* version();
}  // namespace mdnpg::verify

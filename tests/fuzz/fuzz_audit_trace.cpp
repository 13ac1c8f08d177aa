// The audit trace reader and the auditor (format mdnpg-audit-1, verify/audit.hpp). Model paths
// resolve against verify/examples, so a trace naming a.json, b.json, c.json reaches the
// recomputations; an accepted trace must give a report whose counts add up.
#include <cstdlib>

#include "fuzz_common.hpp"
#include "mdnpg/verify/audit.hpp"

MDNPG_FUZZ_TARGET({
  const auto r = mdnpg::verify::audit_trace_text(in, "fuzz.json", MDNPG_EXAMPLES_DIR);
  long long violated = 0;
  for (const auto& c : r.checks) {
    if (c.violated > c.compared) std::abort();
    violated += c.violated;
  }
  if (violated != r.violation_count || r.violations.size() > mdnpg::verify::AuditReport::kMaxReported) std::abort();
  (void)mdnpg::verify::audit_report_json(r).dump();
})

#include <algorithm>
#include <cmath>

#include "mdnpg/proofs_checks/checks.hpp"

namespace mdnpg::proofs_checks {

CheckSummary summarize(const std::vector<CheckResult>& results) {
  CheckSummary s;
  if (results.empty()) return s;
  s.label = results[0].label;
  s.equation = results[0].equation;
  s.kind = results[0].kind;
  s.worst_ratio = -INFINITY;
  bool inconclusive = false;
  for (const auto& r : results) {
    ++s.evaluated;
    if (r.verdict != Verdict::NotApplicable) ++s.by_evidence[static_cast<int>(r.evidence)];
    if (r.evidence != Evidence::Independent && !r.evidence_note.empty() &&
        std::find(s.evidence_notes.begin(), s.evidence_notes.end(), r.evidence_note) == s.evidence_notes.end())
      s.evidence_notes.push_back(r.evidence_note);
    if (r.verdict == Verdict::Fails) ++s.violations;
    if (r.verdict == Verdict::Inconclusive) inconclusive = true;
    const double score =
        r.kind == CheckKind::Identity ? (r.tolerance > 0 ? std::abs(r.lhs - r.rhs) / r.tolerance : 0) : r.ratio;
    if (score > s.worst_ratio || std::isnan(score)) {
      s.worst_ratio = score;
      s.worst = r;
    }
  }
  // A failure anywhere fails the statement; otherwise one undecided [MC] comparison leaves the
  // statement undecided, whatever the worst ratio's case says.
  for (auto e : {Evidence::Independent, Evidence::Condition, Evidence::Structural, Evidence::Consistency})
    if (s.evaluations(e) > 0) {
      s.support = e;
      break;
    }
  s.verdict = s.violations > 0 ? Verdict::Fails : inconclusive ? Verdict::Inconclusive : s.worst.verdict;
  return s;
}

}  // namespace mdnpg::proofs_checks

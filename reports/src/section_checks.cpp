// The checks section (sections.hpp) from check.json: per statement of the paper its label, role,
// kind, verdict, worst ratio and a link to its witness, then one witness entry per statement.
#include <cmath>
#include <map>
#include <utility>
#include <vector>
#include <sstream>

#include "json_reader.hpp"
#include "sections.hpp"

namespace mdnpg::reports::detail {
namespace {

/// The details of one statement's worst case (everything check.json records about it), for the
/// witness section the checks table links to.
std::string witness_text(const Reader& r, const json& s, const std::string& p, const std::string& label,
                         const std::string& verdict, double ratio) {
  std::ostringstream os;
  os << label << ": " << verdict;
  if (std::isfinite(ratio)) os << ", worst ratio lhs/rhs " << fmt(ratio, 6);
  os << ".";
  const std::string equation = r.str(s, p, "equation", false);
  if (!equation.empty()) os << " Statement: " << equation << ".";
  if (s.contains("evaluated") && s.at("evaluated").is_number()) os << " Evaluated " << cell_text(s.at("evaluated"));
  if (s.contains("violations") && s.at("violations").is_number())
    os << ", violations " << cell_text(s.at("violations"));
  os << ".";
  if (s.contains("worst") && s.at("worst").is_object()) {
    const auto& w = s.at("worst");
    const std::string wp = p + "/worst";
    const char* keys[] = {"lhs", "rhs", "slack", "tolerance", "ci_low", "ci_high", "samples"};
    bool any = false;
    for (const char* k : keys) {
      if (!w.contains(k) || w.at(k).is_null()) continue;
      os << (any ? ", " : " Worst case: ") << k << " = " << fmt(r.number(w.at(k), wp + "/" + k), 10);
      any = true;
    }
    if (any) os << ".";
    const std::string wit = r.str(w, wp, "witness", false);
    if (!wit.empty()) os << " Witness: " << wit;
  }
  if (s.contains("error")) os << " Error: " << cell_text(s.at("error")) << ".";
  const std::string ref = r.str(s, p, "reference", false);
  if (!ref.empty()) os << " Reference: " << ref << ".";
  const std::string rerun = r.str(s, p, "rerun", false);
  if (!rerun.empty()) os << " Rerun: " << rerun;
  return os.str();
}

using VerdictCounts = std::map<std::string, std::map<std::string, int>>;  // group -> verdict -> count
using GroupMeanings = std::vector<std::pair<const char*, const char*>>;

/// " <meaning>: k verdict; ..." for each group of `groups` present in `counts`, in that order.
std::string grouped_counts(const GroupMeanings& groups, const VerdictCounts& counts) {
  std::string text;
  for (const auto& [group, meaning] : groups) {
    if (!counts.count(group)) continue;
    text += std::string(" ") + meaning + ":";
    for (const auto& [v, c] : counts.at(group)) text += " " + std::to_string(c) + " " + v + ";";
  }
  return text;
}

/// "N statements." then the verdict counts per role, as `mdnpg check` prints them.
std::string counts_text(std::size_t statements, const VerdictCounts& counts) {
  return std::to_string(statements) + " statements." +
         grouped_counts({{"claim", "Claims of the paper (a failure is a finding about the paper)"},
                         {"condition",
                          "Conditions of results on the suite's parameters (a failure: the run is outside the result)"},
                         {"informative", "Bounds evaluated outside their conditions (not claimed by the paper)"}},
                        counts);
}

/// The verdicts counted by the evidence they rest on: only independent evidence is support.
std::string support_text(const VerdictCounts& counts) {
  return "By the evidence each verdict rests on (proofs_checks/README.md, evidence classes):" +
         grouped_counts(
             {{"independent", "independent (two routes sharing no code below the statement; the only support)"},
              {"condition", "condition (arithmetic on parameters)"},
              {"structural", "structural only (cannot fail at these constants; not support)"},
              {"consistency", "consistency only (one route on both sides; not support)"},
              {"unrecorded", "evidence not recorded (a check.json from before the evidence classes)"}},
             counts);
}
}  // namespace

std::string witness_anchor(std::size_t k) { return "witness-" + std::to_string(k + 1); }

void check_blocks(const json& j, const std::string& file, std::vector<Block>& blocks) {
  const Reader r{file};
  const auto& st = r.at(j, "", "statements");
  if (!st.is_array()) r.fail("/statements", st, "an array");
  blocks.push_back(heading("Checks of the paper's statements (mdnpg check)"));
  Block tb;
  tb.kind = Block::Kind::Table;
  tb.table.id = "checks";
  tb.table.title = "Statements: verdict, worst ratio lhs/rhs and a link to the witness of the worst case";
  tb.table.columns = {"label",
                      "role",
                      "kind",
                      "verdict",
                      "evidence",
                      "worst ratio",
                      "flips at bound x",
                      "flips at iterate corruption",
                      "witness",
                      "reference"};
  tb.table.link_column = 8;
  std::vector<Block> witnesses;
  // Counted per role (claim of the paper / condition on the suite's parameters / informative
  // evaluation outside a condition), as `mdnpg check` prints them: a failed condition is not a
  // finding about the paper.
  std::map<std::string, std::map<std::string, int>> counts, by_support;
  for (std::size_t k = 0; k < st.size(); ++k) {
    const std::string p = "/statements/" + std::to_string(k);
    const auto& s = st[k];
    const std::string label = r.str(s, p, "label");
    const std::string verdict = r.str(s, p, "verdict");
    const std::string role = s.contains("role") ? r.str(s, p, "role") : "claim";
    ++counts[role][verdict];
    // The class of evidence the verdict rests on (mdnpg check's "support"; files written before
    // the evidence classes have none: "unrecorded").
    const std::string support = s.contains("support") ? r.str(s, p, "support") : "unrecorded";
    ++by_support[support][verdict];
    const double ratio = s.contains("worst_ratio") ? r.number(s.at("worst_ratio"), p + "/worst_ratio") : kNaN;
    const std::string anchor = witness_anchor(k);
    // The sensitivity (mdnpg check: the bound scale always, the iterate corruption with
    // --sensitivity); "-" when the file has none.
    std::string bound_scale = "-", corruption = "-";
    if (s.contains("sensitivity") && s.at("sensitivity").is_object()) {
      const auto& sn = s.at("sensitivity");
      const std::string sp = p + "/sensitivity";
      if (sn.contains("bound_scale"))
        bound_scale = r.boolean(sn, sp, "bound_scale_is_infinite") ? "none makes it hold"
                      : sn.at("bound_scale").is_null()             ? "-"
                                                       : fmt(r.number(sn.at("bound_scale"), sp + "/bound_scale"));
      if (sn.contains("iterate_corruption") && sn.at("iterate_corruption").is_object()) {
        const auto& ic = sn.at("iterate_corruption");
        corruption =
            r.boolean(ic, sp + "/iterate_corruption", "insensitive")
                ? "insensitive"
                : fmt(r.number(r.at(ic, sp + "/iterate_corruption", "delta"), sp + "/iterate_corruption/delta"));
      }
    }
    tb.table.rows.push_back({label, role, r.str(s, p, "kind", false), verdict, support, fmt(ratio), bound_scale,
                             corruption, s.contains("error") ? "error" : "witness", r.str(s, p, "reference", false)});
    tb.table.link_targets.push_back(anchor);
    Block w = paragraph(witness_text(r, s, p, label, verdict, ratio));
    w.anchor = anchor;
    witnesses.push_back(std::move(w));
  }
  blocks.push_back(paragraph(counts_text(st.size(), counts)));
  blocks.push_back(paragraph(support_text(by_support)));
  blocks.push_back(tb);
  blocks.push_back(heading("Witnesses of the checks"));
  blocks.push_back(
      paragraph("One entry per statement of the table above: the worst case's numbers, the configuration that "
                "produced it (enough to reproduce it) and the command that reruns the statement alone."));
  for (auto& w : witnesses) blocks.push_back(std::move(w));
}

}  // namespace mdnpg::reports::detail

// The report's first section (sections.hpp): the findings at a glance, from the documents and
// files already read and validated by the other sections (so field access cannot fail here): the
// rate slopes in nT with their verdicts, the claims of the paper that fail (linked to their
// witnesses) and by how much the vacuous ones are vacuous.
#include "json_reader.hpp"
#include "sections.hpp"

namespace mdnpg::reports::detail {
namespace {

/// The nT slopes of both rate studies; sets *n_slopes_mix_objective when a study fits in n on
/// multi-task models (independent Garnets, V changing with n).
Block rate_overview(const RateDocument* rate, const RateDocument* rate_theorem, bool* n_slopes_mix_objective) {
  const RateDocument* first = rate != nullptr ? rate : rate_theorem;
  Block tb;
  tb.kind = Block::Kind::Table;
  tb.table.id = "overview_rate";
  tb.table.title = "Rate studies: the slope of E||grad V(theta_out)||^2 in nT (claimed: " +
                   (first != nullptr ? exponent_text(first->claimed_exponent) : std::string("-")) + " or steeper)";
  tb.table.columns = {"schedule", "algorithm", "topology", "slope", "95% CI", "verdict"};
  for (const auto& [study, schedule] : {std::pair{rate, "Corollary, practical constants"},
                                        std::pair{rate_theorem, "Corollary, the Theorem's constants"}}) {
    if (study == nullptr) continue;
    const bool same_model = study->study.parameters.same_model;
    for (const auto& f : study->fits) {
      if (f.kind == "n" && !same_model) *n_slopes_mix_objective = true;
      if (f.kind != "nT") continue;
      tb.table.rows.push_back({schedule, f.algorithm, f.topology, fmt(f.slope),
                               "[" + fmt(f.ci_low) + ", " + fmt(f.ci_high) + "]", f.verdict});
    }
  }
  return tb;
}

/// The claims of check.json that fail, and those that hold but are vacuous (bound / quantity).
void claims_overview(const json& check, std::vector<Block>& out) {
  const auto& st = check.at("statements");
  Block fails, vacuous;
  fails.kind = vacuous.kind = Block::Kind::Table;
  fails.table.id = "overview_fails";
  fails.table.title = "Claims of the paper that fail on exact models (each with its numeric witness)";
  fails.table.columns = {"label", "kind", "worst ratio lhs/rhs", "witness", "reference"};
  fails.table.link_column = 3;
  vacuous.table.id = "overview_vacuous";
  vacuous.table.title = "Claims that hold but are vacuous: the bound exceeds the quantity by at least this factor";
  vacuous.table.columns = {"label", "bound / quantity (at least)", "witness", "reference"};
  vacuous.table.link_column = 2;
  for (std::size_t k = 0; k < st.size(); ++k) {
    const auto& s = st[k];
    const std::string role = s.contains("role") && s.at("role").is_string() ? s.at("role").get<std::string>() : "claim";
    if (role != "claim") continue;
    auto text = [&](const char* key) {
      return s.contains(key) && s.at(key).is_string() ? s.at(key).get<std::string>() : std::string();
    };
    const double ratio =
        s.contains("worst_ratio") && s.at("worst_ratio").is_number() ? s.at("worst_ratio").get<double>() : kNaN;
    const std::string anchor = witness_anchor(k);
    const std::string verdict = text("verdict");
    if (verdict == "fails") {
      fails.table.rows.push_back({text("label"), text("kind"), fmt(ratio), "witness", text("reference")});
      fails.table.link_targets.push_back(anchor);
    } else if (verdict == "vacuous") {
      vacuous.table.rows.push_back(
          {text("label"), ratio > 0 ? fmt(1.0 / ratio, 3) : "n/a", "witness", text("reference")});
      vacuous.table.link_targets.push_back(anchor);
    }
  }
  if (!fails.table.rows.empty()) out.push_back(fails);
  if (!vacuous.table.rows.empty()) out.push_back(vacuous);
}
}  // namespace

/// The slopes in n of the identical-task study (the speedup alone), one sentence.
std::string same_model_text(const RateDocument& same) {
  std::string s;
  for (const auto& f : same.fits) {
    if (f.kind != "n") continue;
    s += (s.empty() ? "" : "; ") + f.algorithm + " " + f.topology + " at T = " + std::to_string(f.fixed) + ": " +
         fmt(f.slope) + " [" + fmt(f.ci_low) + ", " + fmt(f.ci_high) + "], " + f.verdict;
  }
  return s.empty() ? std::string()
                   : "On identical tasks (V independent of n, so a slope in n is the speedup alone; "
                     "claimed: n^(-2/3) at fixed T): " +
                         s + ".";
}

std::vector<Block> overview_blocks(const RateDocument* rate, const RateDocument* rate_theorem,
                                   const RateDocument* rate_same_model, const json* check) {
  std::vector<Block> out;
  out.push_back(heading("Summary"));
  bool n_slopes_mix_objective = false;
  Block tb = rate_overview(rate, rate_theorem, &n_slopes_mix_objective);
  if (!tb.table.rows.empty()) out.push_back(tb);
  if (rate_theorem != nullptr && rate_theorem->theorem)
    out.push_back(paragraph("With the Theorem's own constants: " + rate_theorem->theorem->summary + "."));
  if (rate_same_model != nullptr) {
    const std::string same = same_model_text(*rate_same_model);
    if (!same.empty()) out.push_back(paragraph(same));
  }
  if (rate != nullptr && rate->controls) out.push_back(paragraph("Rate controls: " + rate->controls->summary + "."));
  if (rate != nullptr && rate->variance)
    out.push_back(paragraph("Variance-dominated instance: " + rate->variance->summary + "."));
  if (n_slopes_mix_objective)
    out.push_back(
        paragraph("Slopes in n (tables below) are measured on multi-task models whose averaged objective V = (1/n) "
                  "sum_i V_i changes with n: "
                  "for independent tasks ||grad V(theta^0)||^2 itself falls like 1/n, so a slope in n near -1 is "
                  "mostly the objective, not a "
                  "speedup of the algorithm (mdnpg rate --same-model isolates the speedup)."));
  if (check != nullptr) claims_overview(*check, out);
  return out;
}

}  // namespace mdnpg::reports::detail

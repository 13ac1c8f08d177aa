// The report (reports/include/mdnpg/reports/report.hpp) from a tiny real rate sweep, a check.json
// and generic experiment files with hostile strings: every referenced file exists, the HTML is
// self-contained and escapes everything; invalid inputs are rejected before anything is written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "mdnpg/reports/escape.hpp"
#include "mdnpg/reports/plot.hpp"
#include "mdnpg/reports/report.hpp"
#include "mdnpg/verify/rate.hpp"
#include "support/common.hpp"

namespace mdnpg::reports {
namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kHostileHtml = "</script><script>alert(1)</script>\"; system(\"rm\")";

using test::slurp;

fs::path fresh_report_dir(const std::string& name) {
  const auto p = fs::temp_directory_path() / ("mdnpg-report-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

void put(const fs::path& p, const json& j) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << j.dump(1);
}

/// DIR with rate.json from a real (tiny) sweep, a check.json and experiments/.
fs::path make_inputs(const std::string& name) {
  const auto dir = fresh_report_dir(name);
  verify::RateStudyOptions o;
  o.algorithms = {verify::RateAlgorithm::Mdnpg, verify::RateAlgorithm::Mdpgt};
  o.agents = {1, 3};
  o.iterations = {4, 16};
  o.topologies = {"ring"};
  o.seeds = 2;
  const auto res = verify::run_rate_study(o, (dir / "study").string());
  put(dir / "rate.json", verify::to_json(o, res));
  put(dir / "check.json", {{"statements",
                            {{{"label", kHostileHtml},
                              {"kind", "inequality"},
                              {"verdict", "holds"},
                              {"worst_ratio", 0.5},
                              {"worst", {{"witness", "t = 3 " + kHostileHtml}}},
                              {"reference", "Lemma x"}},
                             {{"label", "err"}, {"verdict", "error"}, {"error", "boom"}}}},
                           {"summary", {{"statements", 2}}}});
  put(dir / "experiments" / "curves.json",
      {{"kind", "figure"},
       {"id", "curves " + kHostileHtml},
       {"title", "Learning curves " + kHostileHtml},
       {"x_label", "t"},
       {"y_label", "V"},
       {"log_x", false},
       {"log_y", false},
       {"series",
        {{{"name", kHostileHtml},
          {"x", {0, 1, 2}},
          {"mean", {0.1, 0.2, 0.4}},
          {"lo", {0.0, 0.1, 0.3}},
          {"hi", {0.2, 0.3, 0.5}}},
         {{"name", "no band"}, {"x", {0, 1, 2}}, {"mean", {0.0, 0.1, nullptr}}}}}});
  put(dir / "experiments" / "more.json",
      json::array({{{"kind", "table"},
                    {"id", "t1"},
                    {"title", "A table " + kHostileHtml},
                    {"columns", {"a", kHostileHtml}},
                    {"rows", {{1.5, "x|y"}, {nullptr, true}}}},
                   {{"kind", "heatmap"}, {"id", "fisher"}, {"title", "F"}, {"matrix", {{1, 0.2}, {0.2, 2}}}}}));
  return dir;
}

TEST(Report, FromATinySweep) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed (apt-get install gnuplot-nox)";
  const auto in = make_inputs("in");
  const auto out = fresh_report_dir("out");
  const auto data = load_report(in.string());
  EXPECT_EQ(data.inputs.size(), 4u);
  const auto res = write_report(data, out.string());
  EXPECT_TRUE(res.warnings.empty()) << res.warnings.front();
  // rate_ring, speedup_ring, the two Fisher heat maps of rate.json, its variance-dominated
  // instance, the learning curves and the heat map.
  EXPECT_EQ(res.figures, 7);
  EXPECT_EQ(res.rendered, 7);
  for (const auto& f : res.files) EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const char* stem :
       {"rate_ring", "speedup_ring", "rate_fisher", "rate_fisher_final", "rate_variance_dominated", "exp_fisher"})
    for (const char* ext : {".svg", ".png", ".pdf", ".dat", ".gp"})
      EXPECT_TRUE(fs::exists(out / "figures" / (std::string(stem) + ext))) << stem << ext;
  // Every file the Markdown references exists.
  const auto md = slurp(out / "report.md");
  // Links "](figures/NAME)" (a plain scan: std::regex trips GCC 12's -Wmaybe-uninitialized under ASan).
  int links = 0;
  for (auto at = md.find("](figures/"); at != std::string::npos; at = md.find("](figures/", at + 1), ++links) {
    const auto end = md.find(')', at + 2);
    const std::string target = md.substr(at + 2, end - (at + 2));
    EXPECT_TRUE(fs::exists(out / target)) << target;
  }
  EXPECT_EQ(links, 7);
  for (const auto& e : fs::directory_iterator(out / "figures")) {
    const auto bytes = slurp(e.path());
    const auto ext = e.path().extension().string();
    if (ext == ".png") {
      EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << e.path();
    } else if (ext == ".svg") {
      EXPECT_TRUE(bytes.rfind("<?xml", 0) == 0 || bytes.rfind("<svg", 0) == 0) << e.path();
      EXPECT_NE(bytes.find("</svg>"), std::string::npos) << e.path();
    } else if (ext == ".pdf") {
      EXPECT_EQ(bytes.substr(0, 5), "%PDF-") << e.path();
    }
  }
  // Self-contained: no external resource. The SVGs are inlined as base64 data, so not even
  // their xmlns appears in clear.
  const auto html = slurp(out / "report.html");
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  std::size_t imgs = 0;
  for (std::size_t p = html.find("src=\"data:image/svg+xml;base64,"); p != std::string::npos;
       p = html.find("src=\"data:image/svg+xml;base64,", p + 1))
    ++imgs;
  EXPECT_EQ(imgs, 7u);  // one per figure (the two Fisher heat maps of rate.json included)
  // Hostile strings are escaped: no script element, the text is there as entities.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;&quot;; system(&quot;rm&quot;)"),
            std::string::npos);
  // Markdown: every '<' is backslash-escaped (CommonMark then shows it as text, never as HTML),
  // except the report's own generated anchors <a id="witness-N"></a> (digits only).
  int anchors = 0;
  for (std::size_t p = md.find('<'); p != std::string::npos; p = md.find('<', p + 1)) {
    if (md.compare(p, 15, "<a id=\"witness-") == 0) {
      const auto close = md.find("\"></a>", p);
      ASSERT_NE(close, std::string::npos);
      const std::string digits = md.substr(p + 15, close - (p + 15));
      EXPECT_EQ(digits.find_first_not_of("0123456789"), std::string::npos) << digits;
      ++anchors;
      p = close + 3;  // past the "</a" of the anchor
      continue;
    }
    ASSERT_GT(p, 0u);
    EXPECT_EQ(md[p - 1], '\\') << md.substr(p > 20 ? p - 20 : 0, 40);
  }
  // The checks table links each statement to its witness, in both formats; every link has its
  // target (2 statements in check.json).
  EXPECT_EQ(anchors, 2);
  for (const char* k : {"1", "2"}) {
    const std::string id = std::string("witness-") + k;
    EXPECT_NE(md.find("](#" + id + ")"), std::string::npos) << id;
    EXPECT_NE(html.find("<a href=\"#" + id + "\">"), std::string::npos) << id;
    EXPECT_NE(html.find("<p id=\"" + id + "\">"), std::string::npos) << id;
  }
  EXPECT_EQ(html.find("witness-3"), std::string::npos);  // negative control: no link without a statement
  // The witness section carries the full witness (escaped) and the error message.
  EXPECT_NE(html.find("Witness: t = 3 &lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("Error: boom"), std::string::npos);
  EXPECT_NE(md.find("\\</script\\>"), std::string::npos);
  // In the gnuplot script the hostile legend is one escaped single-quoted literal.
  std::string gp;
  for (const auto& e : fs::directory_iterator(out / "figures"))
    if (e.path().filename().string().rfind("exp_curves", 0) == 0 && e.path().extension() == ".gp") gp = slurp(e.path());
  ASSERT_FALSE(gp.empty());
  EXPECT_NE(gp.find("title '" + escape_gnuplot(kHostileHtml) + "'"), std::string::npos);
  // The rate fits table is in the report.
  EXPECT_NE(html.find("Log-log slopes"), std::string::npos);
  EXPECT_NE(html.find("n at T = 16"), std::string::npos);
  fs::remove_all(in);
  fs::remove_all(out);
}

void expect_rejected(const fs::path& in, const std::string& file_part) {
  const auto out = fresh_report_dir("rejected");
  try {
    const auto d = load_report(in.string());
    ADD_FAILURE() << "accepted an invalid input";
  } catch (const ReportInputError& e) {
    EXPECT_NE(e.file().find(file_part), std::string::npos) << e.what();
    EXPECT_FALSE(e.constraint().empty());
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(Report, InvalidInputsAreRejectedBeforeWriting) {
  expect_rejected(fresh_report_dir("nonexistent"), "nonexistent");
  const auto empty = fresh_report_dir("empty");
  fs::create_directories(empty);
  expect_rejected(empty, "empty");  // no results file at all
  const auto bad = fresh_report_dir("bad");
  put(bad / "experiments" / "x.json",
      {{"kind", "figure"}, {"id", "x"}, {"series", {{{"name", "a"}, {"x", {1, 2}}, {"mean", {1}}}}}});
  expect_rejected(bad, "experiments/x.json");
  put(bad / "experiments" / "x.json", {{"kind", "figure"},
                                       {"id", "x"},
                                       {"log_y", true},
                                       {"series", {{{"name", "a"}, {"x", {1, 2}}, {"mean", {1, -1}}}}}});
  expect_rejected(bad, "experiments/x.json");
  put(bad / "experiments" / "x.json", {{"kind", "movie"}, {"id", "x"}});
  expect_rejected(bad, "experiments/x.json");
  fs::remove_all(bad / "experiments");
  { std::ofstream(bad / "check.json") << "{\"statements\": [1, 2"; }
  expect_rejected(bad, "check.json");
  // Nested 100000 deep: refused by the nesting limit while parsing (no stack overflow), naming the file.
  { std::ofstream(bad / "check.json", std::ios::trunc) << std::string(100000, '[') << std::string(100000, ']'); }
  try {
    (void)load_report(bad.string());
    ADD_FAILURE() << "accepted a document nested 100000 deep";
  } catch (const ReportInputError& e) {
    EXPECT_EQ(e.file(), "check.json");
    EXPECT_EQ(e.field(), "nesting depth") << e.what();
  }
  fs::remove_all(empty);
  fs::remove_all(bad);
}

TEST(Report, AnIndexFileOrdersTheExperimentFiles) {
  const auto in = fresh_report_dir("ordered");
  auto figure = [](const std::string& id) {
    return json{{"kind", "figure"},
                {"id", id},
                {"title", "title of " + id},
                {"series", {{{"name", "s"}, {"x", {0, 1}}, {"mean", {1, 2}}}}}};
  };
  put(in / "experiments" / "a.json", figure("a"));
  put(in / "experiments" / "b.json", figure("b"));
  put(in / "experiments" / "c.json", figure("c"));
  // b first, then a; "missing.json" has no file (a partial run) and c is not listed: it follows.
  put(in / "experiments" / "index.json", {{"kind", "index"}, {"files", {"b.json", "missing.json", "a.json"}}});
  const auto d = load_report(in.string());
  std::vector<std::string> titles;
  for (const auto& b : d.blocks)
    if (b.kind == Block::Kind::Figure) titles.push_back(b.figure.title);
  EXPECT_EQ(titles, (std::vector<std::string>{"title of b", "title of a", "title of c"}));
  // Negative control: without the index, name order.
  fs::remove(in / "experiments" / "index.json");
  titles.clear();
  for (const auto& b : load_report(in.string()).blocks)
    if (b.kind == Block::Kind::Figure) titles.push_back(b.figure.title);
  EXPECT_EQ(titles, (std::vector<std::string>{"title of a", "title of b", "title of c"}));
  // An index naming a path outside the folder is rejected, naming the file and the entry.
  put(in / "experiments" / "index.json", {{"kind", "index"}, {"files", {"../rate.json"}}});
  try {
    (void)load_report(in.string());
    ADD_FAILURE() << "accepted an index entry with a path";
  } catch (const ReportInputError& e) {
    EXPECT_EQ(e.file(), "experiments/index.json");
    EXPECT_EQ(e.field(), "/files/0");
  }
  fs::remove_all(in);
}

TEST(Report, TheSummaryListsFailingAndVacuousClaimsWithLinks) {
  const auto in = fresh_report_dir("summary");
  put(in / "check.json",
      {{"statements",
        {{{"label", "a claim that fails"},
          {"role", "claim"},
          {"verdict", "fails"},
          {"worst_ratio", 3.0},
          {"kind", "identity"}},
         {{"label", "a vacuous claim"}, {"role", "claim"}, {"verdict", "vacuous"}, {"worst_ratio", 1e-4}},
         {{"label", "a failed condition"}, {"role", "condition"}, {"verdict", "fails"}, {"worst_ratio", 2.0}},
         {{"label", "a claim that holds"}, {"role", "claim"}, {"verdict", "holds"}, {"worst_ratio", 0.5}}}}});
  const auto d = load_report(in.string());
  ASSERT_GE(d.blocks.size(), 3u);
  EXPECT_EQ(d.blocks[0].kind, Block::Kind::Heading);
  EXPECT_EQ(d.blocks[0].text, "Summary");
  const Table* fails = nullptr;
  const Table* vacuous = nullptr;
  for (const auto& b : d.blocks) {
    if (b.kind != Block::Kind::Table) continue;
    if (b.table.id == "overview_fails") fails = &b.table;
    if (b.table.id == "overview_vacuous") vacuous = &b.table;
  }
  ASSERT_NE(fails, nullptr);
  ASSERT_NE(vacuous, nullptr);
  // Only claims: the failed condition (a run outside a result) and the claim that holds are not listed.
  ASSERT_EQ(fails->rows.size(), 1u);
  EXPECT_EQ(fails->rows[0][0], "a claim that fails");
  EXPECT_EQ(fails->link_targets, std::vector<std::string>{"witness-1"});
  ASSERT_EQ(vacuous->rows.size(), 1u);
  EXPECT_EQ(vacuous->rows[0][0], "a vacuous claim");
  EXPECT_EQ(vacuous->rows[0][1], "1e+04");  // 1 / worst ratio
  EXPECT_EQ(vacuous->link_targets, std::vector<std::string>{"witness-2"});
  fs::remove_all(in);
}

TEST(Report, Base64) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

}  // namespace
}  // namespace mdnpg::reports

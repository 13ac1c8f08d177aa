// The rate-study document (reports/include/mdnpg/reports/rate_document.hpp): rate.json read back
// and written again is the same JSON (the baseline's theorem-schedule rate.json kept in
// tests/reports/data, and tiny real sweeps of both schedules); a malformed document is rejected
// naming the file, the field (JSON pointer) and the constraint; the report draws the claimed
// exponent the document carries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "mdnpg/reports/rate_document.hpp"
#include "mdnpg/reports/report.hpp"
#include "mdnpg/verify/rate.hpp"
#include "support/common.hpp"

namespace mdnpg::reports {
namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;

fs::path data_dir() { return fs::path(MDNPG_REFERENCE_DATA_DIR) / ".." / ".." / "reports" / "data"; }

using test::slurp;

fs::path fresh_document_dir(const std::string& name) {
  const auto p = fs::temp_directory_path() / ("mdnpg-rate-document-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

/// A tiny real sweep's rate.json (both schedules exercise every record of the document).
json tiny_study(verify::RateScheduleKind schedule, const std::string& name) {
  verify::RateStudyOptions o;
  o.algorithms =
      schedule == verify::RateScheduleKind::Theorem
          ? std::vector<verify::RateAlgorithm>{verify::RateAlgorithm::Mdnpg}
          : std::vector<verify::RateAlgorithm>{verify::RateAlgorithm::Mdnpg, verify::RateAlgorithm::DecentralizedPg};
  o.schedule = schedule;
  o.agents = {1, 3};
  o.iterations = {4, 16};
  o.topologies = {"ring"};
  o.seeds = 2;
  const auto dir = fresh_document_dir(name);
  const auto res = verify::run_rate_study(o, dir.string());
  fs::remove_all(dir);
  return verify::to_json(o, res);
}

TEST(RateDocument, RoundTripOfTheBaselinesTheoremStudy) {
  // tests/reports/data/rate-theorem.json: rate-theorem/rate.json of `mdnpg verify` (root seed 0),
  // written by the code before the document type existed.
  const auto path = data_dir() / "rate-theorem.json";
  const std::string bytes = slurp(path);
  ASSERT_FALSE(bytes.empty()) << path;
  const json x = json::parse(bytes);
  const RateDocument d = rate_document_from_json(x, "rate-theorem.json");
  EXPECT_EQ(d.claimed_exponent, -2.0 / 3.0);
  ASSERT_TRUE(d.theorem.has_value());
  EXPECT_EQ(d.theorem->cells, static_cast<int>(d.cells.size()));
  EXPECT_EQ(to_json(d), x);
  EXPECT_EQ(to_json(d).dump(1) + "\n", bytes);  // the bytes mdnpg rate writes
}

TEST(RateDocument, RoundTripOfTheFilesNamedByTheEnvironment) {
  // MDNPG_RATE_DOCUMENTS=a/rate.json:b/rate.json: any rate.json of `mdnpg rate` (e.g. the main
  // job's DIR/rate.json), read and written again to the same bytes.
  const char* env = std::getenv("MDNPG_RATE_DOCUMENTS");
  if (env == nullptr || *env == '\0') GTEST_SKIP() << "MDNPG_RATE_DOCUMENTS not set";
  std::string list = env;
  for (std::size_t at = 0; at <= list.size();) {
    const auto end = std::min(list.find(':', at), list.size());
    const std::string path = list.substr(at, end - at);
    at = end + 1;
    if (path.empty()) continue;
    const std::string bytes = slurp(path);
    ASSERT_FALSE(bytes.empty()) << path;
    const json x = json::parse(bytes);
    EXPECT_EQ(to_json(rate_document_from_json(x, path)), x) << path;
    EXPECT_EQ(to_json(rate_document_from_json(x, path)).dump(1) + "\n", bytes) << path;
  }
}

TEST(RateDocument, RoundTripOfTinySweeps) {
  for (const auto schedule : {verify::RateScheduleKind::Practical, verify::RateScheduleKind::Theorem}) {
    const json x = tiny_study(schedule, verify::to_string(schedule));
    const RateDocument d = rate_document_from_json(x, "rate.json");
    EXPECT_EQ(d.theorem.has_value(), schedule == verify::RateScheduleKind::Theorem);
    // The variance-dominated instance rides with the practical multi-task study only.
    EXPECT_EQ(d.variance.has_value(), schedule == verify::RateScheduleKind::Practical);
    if (d.variance) {
      EXPECT_EQ(d.variance->fits.size(), 3u);
    }
    EXPECT_EQ(d.cells.front().theorem.has_value(), schedule == verify::RateScheduleKind::Theorem);
    EXPECT_EQ(to_json(d), x);
    EXPECT_EQ(to_json(d).dump(1), x.dump(1));
    // A cell file's result is the same record.
    EXPECT_EQ(to_json(rate_cell_from_json(x.at("cells").at(0), "cell")), x.at("cells").at(0));
  }
}

/// The error of reading `doc` after `edit`: it must be rejected, naming the file and `field`.
void expect_rejected(json doc, const std::function<void(json&)>& edit, const std::string& field,
                     const std::string& constraint_part) {
  edit(doc);
  try {
    (void)rate_document_from_json(doc, "some/rate.json");
    ADD_FAILURE() << "accepted a malformed document (" << field << ")";
  } catch (const ReportInputError& e) {
    EXPECT_EQ(e.file(), "some/rate.json") << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.constraint().find(constraint_part), std::string::npos) << e.what();
  }
}

TEST(RateDocument, MalformedDocumentsAreRejectedNamingTheField) {
  const json good = tiny_study(verify::RateScheduleKind::Theorem, "malformed");
  EXPECT_NO_THROW((void)rate_document_from_json(good, "some/rate.json"));  // the control: unedited, accepted
  expect_rejected(
      good, [](json& j) { j["kind"] = "figure"; }, "/kind", "rate-study");
  expect_rejected(
      good, [](json& j) { j.erase("claimed_exponent"); }, "/claimed_exponent", "present");
  expect_rejected(
      good, [](json& j) { j["claimed_exponent"] = nullptr; }, "/claimed_exponent", "finite");
  expect_rejected(
      good, [](json& j) { j["study"].erase("same_model"); }, "/study/same_model", "present");
  expect_rejected(
      good, [](json& j) { j["study"]["schedule_kind"] = "fast"; }, "/study/schedule_kind", "practical");
  expect_rejected(
      good, [](json& j) { j["study"]["agents"][1] = "three"; }, "/study/agents/1", "integer");
  expect_rejected(
      good, [](json& j) { j["cells"][2].erase("measured"); }, "/cells/2/measured", "present");
  expect_rejected(
      good, [](json& j) { j["cells"][2]["measured"] = "0.1"; }, "/cells/2/measured", "number");
  expect_rejected(
      good, [](json& j) { j["cells"][0]["agents"] = 1.5; }, "/cells/0/agents", "integer");
  expect_rejected(
      good, [](json& j) { j["cells"][0]["iterations"] = 0; }, "/cells/0", "iterations >= 1");
  expect_rejected(
      good, [](json& j) { j["cells"][1]["theorem"].erase("conditions_hold"); }, "/cells/1/theorem/conditions_hold",
      "present");
  expect_rejected(
      good, [](json& j) { j["fits"][0]["kind"] = "N"; }, "/fits/0/kind", "\"nT\"");
  expect_rejected(
      good, [](json& j) { j["fits"][0]["per_seed_slopes"][0] = true; }, "/fits/0/per_seed_slopes/0", "number");
  expect_rejected(
      good, [](json& j) { j["fisher"]["matrix"][1].erase(0); }, "/fisher/matrix/1", "rows of equal");
  expect_rejected(
      good,
      [](json& j) {
        j["fisher_final"]["matrix"] = json::array({json::array({1.0, 2.0})});
      },
      "/fisher_final/matrix/0", "square");
  expect_rejected(
      good, [](json& j) { j.erase("fisher_final"); }, "/fisher_final", "present");
  expect_rejected(
      good, [](json& j) { j["theorem"]["summary"] = 3; }, "/theorem/summary", "string");
  expect_rejected(
      good, [](json& j) { j["cells"] = json::object(); }, "/cells", "array");
}

TEST(RateDocument, MalformedVarianceDominatedRecordsAreRejectedNamingTheField) {
  const json good = tiny_study(verify::RateScheduleKind::Practical, "malformed-variance");
  ASSERT_TRUE(good.contains("variance_dominated"));
  EXPECT_NO_THROW((void)rate_document_from_json(good, "some/rate.json"));  // the control
  expect_rejected(
      good, [](json& j) { j["variance_dominated"]["fits"][1]["measured"][1].erase(0); },
      "/variance_dominated/fits/1/measured/1", "rows of equal");
  expect_rejected(
      good,
      [](json& j) {
        for (auto& row : j["variance_dominated"]["fits"][0]["measured"]) row.push_back(1.0);
      },
      "/variance_dominated/fits/0/measured/0", "one value per T");
  expect_rejected(
      good, [](json& j) { j["variance_dominated"].erase("difference"); }, "/variance_dominated/difference", "present");
  expect_rejected(
      good, [](json& j) { j["variance_dominated"]["separate"] = "yes"; }, "/variance_dominated/separate",
      "true or false");
  expect_rejected(
      good, [](json& j) { j["variance_dominated"]["fits"][2]["top_decade_slope"] = "steep"; },
      "/variance_dominated/fits/2/top_decade_slope", "number");
}

TEST(RateDocument, TheReportDrawsTheClaimedExponentOfTheDocument) {
  const auto in = fresh_document_dir("claimed");
  fs::create_directories(in);
  json doc = tiny_study(verify::RateScheduleKind::Practical, "claimed-study");
  const auto reference_of = [&](const json& d) {
    std::ofstream(in / "rate.json") << d.dump(1);
    const auto data = load_report(in.string());
    for (const auto& b : data.blocks)
      if (b.kind == Block::Kind::Figure && b.figure.name == "rate_ring") return b.figure.series.back();
    ADD_FAILURE() << "no rate_ring figure";
    return Series{};
  };
  const Series claimed = reference_of(doc);
  EXPECT_EQ(claimed.name, "claimed (nT)^(-2/3)");
  ASSERT_EQ(claimed.x.size(), 2u);
  EXPECT_NEAR(std::log(claimed.y[1] / claimed.y[0]) / std::log(claimed.x[1] / claimed.x[0]), -2.0 / 3.0, 1e-12);
  // Negative control: another exponent in the document changes the reference line and its name.
  doc["claimed_exponent"] = -0.5;
  const Series half = reference_of(doc);
  EXPECT_EQ(half.name, "claimed (nT)^(-1/2)");
  EXPECT_NEAR(std::log(half.y[1] / half.y[0]) / std::log(half.x[1] / half.x[0]), -0.5, 1e-12);
  // A malformed rate.json stops the report, naming the file and the field.
  doc["cells"][0].erase("seed_index");
  std::ofstream(in / "rate.json", std::ios::trunc) << doc.dump(1);
  try {
    (void)load_report(in.string());
    ADD_FAILURE() << "accepted a cell without seed_index";
  } catch (const ReportInputError& e) {
    EXPECT_EQ(e.file(), "rate.json");
    EXPECT_EQ(e.field(), "/cells/0/seed_index");
  }
  fs::remove_all(in);
}

}  // namespace
}  // namespace mdnpg::reports

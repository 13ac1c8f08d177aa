// The results files mdnpg report reads: the first byte picks the file (check.json, rate.json,
// experiments/<doc>.json, experiments/index.json), the rest is its content, written to a folder
// of this process and loaded as mdnpg report loads a results folder.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "fuzz_common.hpp"
#include "mdnpg/reports/input_error.hpp"
#include "mdnpg/reports/report.hpp"

namespace {
const std::filesystem::path& folder() {
  static const auto dir = std::filesystem::temp_directory_path() / ("mdnpg-fuzz-report-" + std::to_string(::getpid()));
  return dir;
}
}  // namespace

MDNPG_FUZZ_TARGET({
  if (in.empty()) return 0;
  static const char* const names[] = {"check.json", "rate.json", "experiments/doc.json", "experiments/index.json"};
  const auto& dir = folder();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "experiments");
  const auto file = dir / names[static_cast<unsigned char>(in[0]) % 4];
  std::ofstream(file, std::ios::binary) << in.substr(1);
  try {
    mdnpg::reports::load_report(dir.string());
  } catch (const mdnpg::reports::ReportInputError&) {
  }
})

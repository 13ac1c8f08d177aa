#include "mdnpg/verify/figure_data.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace mdnpg::verify {
namespace {
using json = nlohmann::json;

json numbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? json(x) : json());
  return a;
}
}  // namespace

std::string figure_json(const Figure& f) {
  json series = json::array();
  for (const auto& s : f.series) {
    const auto& lo = s.lo.empty() ? s.mean : s.lo;
    const auto& hi = s.hi.empty() ? s.mean : s.hi;
    if (s.x.size() != s.mean.size() || lo.size() != s.mean.size() || hi.size() != s.mean.size())
      throw std::invalid_argument("figure '" + f.id + "', series '" + s.name + "': x, mean, lo, hi differ in length");
    series.push_back({{"name", s.name}, {"x", numbers(s.x)}, {"mean", numbers(s.mean)}, {"lo", numbers(lo)}, {"hi", numbers(hi)}});
  }
  const json j = {{"kind", "figure"}, {"id", f.id},         {"title", f.title}, {"x_label", f.x_label}, {"y_label", f.y_label},
                  {"log_x", f.log_x}, {"log_y", f.log_y}, {"series", series}, {"notes", f.notes}};
  return j.dump() + "\n";
}

std::string matrix_json(const MatrixFigure& m) {
  if (m.rows < 0 || m.cols < 0 || m.values.size() != static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols))
    throw std::invalid_argument("matrix '" + m.id + "': values must have rows * cols entries");
  json rows = json::array();
  for (int r = 0; r < m.rows; ++r)
    rows.push_back(numbers(std::vector<double>(m.values.begin() + static_cast<std::ptrdiff_t>(r) * m.cols,
                                               m.values.begin() + static_cast<std::ptrdiff_t>(r + 1) * m.cols)));
  const json j = {{"kind", "matrix"}, {"id", m.id}, {"title", m.title}, {"rows", m.rows}, {"cols", m.cols}, {"values", rows}, {"notes", m.notes}};
  return j.dump() + "\n";
}

}  // namespace mdnpg::verify

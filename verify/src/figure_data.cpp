#include "mdnpg/verify/figure_data.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace mdnpg::verify {
using json = nlohmann::json;
namespace {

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
    series.push_back(
        {{"name", s.name}, {"x", numbers(s.x)}, {"mean", numbers(s.mean)}, {"lo", numbers(lo)}, {"hi", numbers(hi)}});
  }
  const json j = {{"kind", "figure"},     {"id", f.id},           {"title", f.title},
                  {"x_label", f.x_label}, {"y_label", f.y_label}, {"log_x", f.log_x},
                  {"log_y", f.log_y},     {"series", series},     {"notes", f.notes}};
  return j.dump() + "\n";
}

std::string matrix_json(const MatrixFigure& m) {
  if (m.rows < 0 || m.cols < 0 ||
      m.values.size() != static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols))
    throw std::invalid_argument("matrix '" + m.id + "': values must have rows * cols entries");
  json rows = json::array();
  for (int r = 0; r < m.rows; ++r)
    rows.push_back(numbers(std::vector<double>(m.values.begin() + static_cast<std::ptrdiff_t>(r) * m.cols,
                                               m.values.begin() + static_cast<std::ptrdiff_t>(r + 1) * m.cols)));
  const json j = {{"kind", "heatmap"}, {"id", m.id},     {"title", m.title}, {"x_label", "column"}, {"y_label", "row"},
                  {"rows", m.rows},    {"cols", m.cols}, {"matrix", rows},   {"notes", m.notes}};
  return j.dump() + "\n";
}

reports::Figure plot_figure(const Figure& f) {
  reports::Figure p;
  p.name = reports::file_stem(f.id);
  p.title = f.title;
  p.x_label = f.x_label;
  p.y_label = f.y_label;
  p.log_x = f.log_x;
  p.log_y = f.log_y;
  const double nan = std::nan("");
  auto drawable = [](double v, bool log) { return std::isfinite(v) && (!log || v > 0); };
  for (const auto& s : f.series) {
    reports::Series q;
    q.name = s.name;
    const bool band = !s.lo.empty() && s.lo != s.mean;
    q.style = band ? reports::SeriesStyle::Band : reports::SeriesStyle::LinesPoints;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!drawable(s.x[k], f.log_x)) continue;  // a point with x <= 0 cannot be placed on a log axis
      q.x.push_back(s.x[k]);
      q.y.push_back(drawable(s.mean[k], f.log_y) ? s.mean[k] : nan);  // NaN: not drawn (e.g. a residual exactly 0)
      if (band) {
        q.lo.push_back(drawable(s.lo[k], f.log_y) ? s.lo[k] : nan);
        q.hi.push_back(drawable(s.hi[k], f.log_y) ? s.hi[k] : nan);
      }
    }
    p.series.push_back(std::move(q));
  }
  return p;
}

reports::Heatmap plot_heatmap(const MatrixFigure& m) {
  reports::Heatmap h;
  h.name = reports::file_stem(m.id);
  h.title = m.title;
  h.x_label = "column";
  h.y_label = "row";
  for (int r = 0; r < m.rows; ++r)
    h.matrix.emplace_back(m.values.begin() + static_cast<std::ptrdiff_t>(r) * m.cols,
                          m.values.begin() + static_cast<std::ptrdiff_t>(r + 1) * m.cols);
  return h;
}

}  // namespace mdnpg::verify

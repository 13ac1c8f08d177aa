// Figure data of the demos (and later reports): the pinned generic JSON formats that the report
// module renders with gnuplot.
//   curve figure: {"kind":"figure","id","title","x_label","y_label","log_x","log_y",
//                  "series":[{"name","x","mean","lo","hi"}],"notes"}  (lo = hi = mean: no band)
//   heat map:     {"kind":"heatmap","id","title","x_label","y_label","rows","cols","matrix":[[...]],"notes"}
// (the formats of reports/FORMAT.md, which `mdnpg report` and the demos render with gnuplot).
// Non-finite numbers are written as JSON null. The files keep the exact numbers (tests recompute
// from them); plot_figure / plot_heatmap give the gnuplot description of reports/plot.hpp, where
// values a log axis cannot show (<= 0, e.g. an identity residual exactly 0) are left undrawn.
#pragma once

#include <string>
#include <vector>

#include "mdnpg/reports/plot.hpp"

namespace mdnpg::verify {

struct Series {
  std::string name;
  std::vector<double> x, mean;
  std::vector<double> lo, hi;  ///< empty: no band (written as copies of mean)
};

struct Figure {
  std::string id, title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<Series> series;
  std::string notes;
};

struct MatrixFigure {
  std::string id, title;
  int rows = 0, cols = 0;
  std::vector<double> values;  ///< row-major, rows * cols
  std::string notes;
};

/// The JSON text of a figure (one line per series is not promised; it is one JSON document).
/// Throws std::invalid_argument when a series' x, mean, lo, hi lengths differ or a matrix's
/// values do not have rows * cols entries.
std::string figure_json(const Figure& f);
std::string matrix_json(const MatrixFigure& m);

/// The plot of a figure / heat map (reports::render writes .dat, .gp, .svg, .png, .pdf).
reports::Figure plot_figure(const Figure& f);
reports::Heatmap plot_heatmap(const MatrixFigure& m);

}  // namespace mdnpg::verify

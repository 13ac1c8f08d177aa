// A small gnuplot driver: a figure description -> <name>.dat (the data, one block per series),
// <name>.gp (the script, kept beside the figure so it can be edited and rerun by hand) and the
// renderings <name>.svg (terminal svg), <name>.png (pngcairo) and <name>.pdf (pdfcairo); all three
// terminals exist in Debian's gnuplot-nox 5.4. gnuplot is started with posix_spawnp (no shell),
// in the figure's folder, on the script's relative name; every user string in the script goes
// through escape_gnuplot and file stems are restricted to [A-Za-z0-9_-].
#pragma once

#include <string>
#include <vector>

namespace mdnpg::reports {

enum class SeriesStyle {
  Points,       ///< markers at (x, y)
  Lines,        ///< a line through (x, y)
  LinesPoints,  ///< both
  ErrorBars,    ///< markers at (x, y) with vertical bars [lo, hi] (e.g. a 95% CI)
  Band          ///< a filled band [lo, hi] with a line through (x, y) (e.g. learning curves)
};

struct Series {
  std::string name;  ///< legend entry (any text: escaped)
  SeriesStyle style = SeriesStyle::LinesPoints;
  std::vector<double> x, y, lo, hi;  ///< lo, hi: only for ErrorBars and Band (same length as x)
  bool dashed = false;               ///< reference lines
  int color = 0;                     ///< gnuplot linetype colour; 0: by series position (1, 2, ...)
};

struct Figure {
  std::string name;  ///< file stem, [A-Za-z0-9_-]+ (see file_stem)
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<Series> series;
};

/// A matrix shown as an image (e.g. a Fisher matrix F, entry (r, c) at column c, row r, row 0 on top).
struct Heatmap {
  std::string name;
  std::string title, x_label, y_label;
  std::vector<std::vector<double>> matrix;  ///< rows of equal length
};

/// A safe file stem from any id: characters outside [A-Za-z0-9_-] become '_', empty -> "figure",
/// at most 64 characters.
std::string file_stem(const std::string& id);

/// Throws std::invalid_argument (name not a stem, series lengths differ, x or y <= 0 on a log axis).
void validate(const Figure& f);
void validate(const Heatmap& h);

/// The data file: per series a block "x y lo hi" (NaN where absent), blocks separated by two
/// blank lines (gnuplot's `index`).
std::string gnuplot_data(const Figure& f);
std::string gnuplot_data(const Heatmap& h);
/// The script: one plot, written to <name>.svg, then replotted to <name>.png and <name>.pdf.
std::string gnuplot_script(const Figure& f);
std::string gnuplot_script(const Heatmap& h);

struct RenderResult {
  std::string name;
  std::vector<std::string> files;  ///< file names (in the folder) that exist after rendering
  bool rendered = false;           ///< gnuplot ran and produced svg, png and pdf
  std::string message;             ///< why not (gnuplot missing, its exit status and log)
};

/// Path of the gnuplot program: $MDNPG_GNUPLOT if set, else "gnuplot" (found on PATH).
std::string gnuplot_program();
bool gnuplot_available();

/// Writes <dir>/<name>.dat and .gp and runs gnuplot in <dir>. Throws std::invalid_argument for
/// an invalid figure and std::runtime_error when a file cannot be written; a failed or missing
/// gnuplot is reported in the result (the .dat and .gp stay).
RenderResult render(const Figure& f, const std::string& dir);
RenderResult render(const Heatmap& h, const std::string& dir);

}  // namespace mdnpg::reports

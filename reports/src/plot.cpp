#include "mdnpg/reports/plot.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>

#include "mdnpg/reports/escape.hpp"
#include "mdnpg/tabular/text.hpp"

extern char** environ;

namespace mdnpg::reports {
namespace fs = std::filesystem;

std::string file_stem(const std::string& id) {
  std::string o;
  for (unsigned char c : id) {
    if (o.size() >= 64) break;
    o.push_back((std::isalnum(c) != 0 && c < 0x80) || c == '_' || c == '-' ? static_cast<char>(c) : '_');
  }
  return o.empty() ? "figure" : o;
}

namespace {
/// Runs are reproducible byte for byte, figures included: cairo stamps the PDF with the time of
/// rendering (/CreationDate (D:YYYYMMDDhhmmssZ)); it is replaced by the epoch, a string of the
/// same length, so the PDF's cross-reference offsets stay valid.
void fix_pdf_creation_date(const std::filesystem::path& p) {
  std::string bytes;
  {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream os;
    os << f.rdbuf();
    bytes = os.str();
  }
  const std::string key = "/CreationDate (D:";
  const auto at = bytes.find(key);
  if (at == std::string::npos) return;
  const auto start = at + key.size(), end = bytes.find(')', start);
  if (end == std::string::npos) return;
  const std::string epoch = "19700101000000Z";
  if (end - start != epoch.size()) return;  // another date form: leave the file as cairo wrote it
  bytes.replace(start, epoch.size(), epoch);
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << bytes;
}
}  // namespace

namespace {
bool is_stem(const std::string& s) { return !s.empty() && file_stem(s) == s; }

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  f.flush();
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

/// Data-file numbers: 17 significant digits (round-trip), NaN spelled as gnuplot reads it.
std::string num(double x) { return std::isnan(x) ? "NaN" : format_general(x, 17); }

/// The common head: terminal svg, labels, axes.
std::string head(const std::string& name, const std::string& title, const std::string& x_label,
                 const std::string& y_label) {
  std::ostringstream s;
  s << "# mdnpg figure " << name << ": data in " << name << ".dat; rerun with: gnuplot " << name << ".gp\n"
    << "set encoding utf8\n"
    << "set terminal svg size 800,520 enhanced font 'Sans,12' background rgb 'white'\n"
    << "set output '" << name << ".svg'\n"
    << "set title '" << escape_gnuplot(paper_symbols(title)) << "'\n"
    << "set xlabel '" << escape_gnuplot(paper_symbols(x_label)) << "'\n"
    << "set ylabel '" << escape_gnuplot(paper_symbols(y_label)) << "'\n";
  return s.str();
}

std::string tail(const std::string& name) {
  std::ostringstream s;
  s << "set terminal pngcairo size 800,520 enhanced font 'Sans,10' background rgb 'white'\n"
    << "set output '" << name << ".png'\n"
    << "replot\n"
    << "set terminal pdfcairo size 6in,3.9in enhanced font 'Sans,10'\n"
    << "set output '" << name << ".pdf'\n"
    << "replot\n"
    << "unset output\n";
  return s.str();
}

RenderResult run_gnuplot(const std::string& name, const fs::path& dir) {
  RenderResult r;
  r.name = name;
  r.files = {name + ".dat", name + ".gp"};
  const std::string program = gnuplot_program();
  const std::string script = name + ".gp";
  const std::string log = name + ".log";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string dir_s = dir.string();
  posix_spawn_file_actions_addchdir_np(&fa, dir_s.c_str());
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> argv = {const_cast<char*>(program.c_str()), const_cast<char*>(script.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, program.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    r.message = "gnuplot could not be started (" + program + ": " + std::strerror(rc) + "); install gnuplot-nox";
    std::error_code ec;
    fs::remove(dir / log, ec);
    return r;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string log_text;
  {
    std::ifstream f(dir / log);
    std::ostringstream os;
    os << f.rdbuf();
    log_text = os.str();
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    r.message = "gnuplot failed on " + script + " (status " + std::to_string(status) + "): " + log_text.substr(0, 2000);
    r.files.push_back(log);
    return r;
  }
  std::error_code ec;
  fs::remove(dir / log, ec);
  bool all = true;
  for (const char* ext : {".svg", ".png", ".pdf"}) {
    const auto p = dir / (name + ext);
    if (fs::exists(p) && fs::file_size(p) > 0)
      r.files.push_back(name + ext);
    else
      all = false;
  }
  r.rendered = all;
  if (!all) r.message = "gnuplot ran but did not produce every rendering: " + log_text.substr(0, 2000);
  if (fs::exists(dir / (name + ".pdf"))) fix_pdf_creation_date(dir / (name + ".pdf"));
  return r;
}
}  // namespace

void validate(const Figure& f) {
  if (!is_stem(f.name)) throw std::invalid_argument("figure name '" + f.name + "' is not a file stem [A-Za-z0-9_-]");
  if (f.series.empty()) throw std::invalid_argument("figure " + f.name + ": no series");
  for (const auto& s : f.series) {
    const bool bars = s.style == SeriesStyle::ErrorBars || s.style == SeriesStyle::Band;
    if (s.x.empty() || s.x.size() != s.y.size() || (bars && (s.lo.size() != s.x.size() || s.hi.size() != s.x.size())))
      throw std::invalid_argument("figure " + f.name + ": series lengths differ or are empty");
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (f.log_x && !(s.x[k] > 0)) throw std::invalid_argument("figure " + f.name + ": x <= 0 on a log axis");
      if (f.log_y && !(s.y[k] > 0) && !std::isnan(s.y[k]))
        throw std::invalid_argument("figure " + f.name + ": y <= 0 on a log axis");
    }
  }
}

void validate(const Heatmap& h) {
  if (!is_stem(h.name)) throw std::invalid_argument("heat map name '" + h.name + "' is not a file stem [A-Za-z0-9_-]");
  if (h.matrix.empty() || h.matrix[0].empty()) throw std::invalid_argument("heat map " + h.name + ": empty matrix");
  for (const auto& row : h.matrix)
    if (row.size() != h.matrix[0].size())
      throw std::invalid_argument("heat map " + h.name + ": rows of different lengths");
}

std::string gnuplot_data(const Figure& f) {
  std::ostringstream os;
  os << "# x y lo hi; one block per series (index 0, 1, ...)\n";
  for (std::size_t i = 0; i < f.series.size(); ++i) {
    const auto& s = f.series[i];
    if (i > 0) os << "\n\n";
    os << "# series " << i << "\n";
    for (std::size_t k = 0; k < s.x.size(); ++k)
      os << num(s.x[k]) << ' ' << num(s.y[k]) << ' ' << num(k < s.lo.size() ? s.lo[k] : NAN) << ' '
         << num(k < s.hi.size() ? s.hi[k] : NAN) << '\n';
  }
  return os.str();
}

std::string gnuplot_data(const Heatmap& h) {
  std::ostringstream os;
  for (const auto& row : h.matrix) {
    for (std::size_t c = 0; c < row.size(); ++c) os << (c ? " " : "") << num(row[c]);
    os << '\n';
  }
  return os.str();
}

std::string gnuplot_script(const Figure& f) {
  std::ostringstream s;
  s << head(f.name, f.title, f.x_label, f.y_label);
  if (f.log_x) s << "set logscale x 10\n";
  if (f.log_y) s << "set logscale y 10\nset format y '10^{%L}'\n";
  s << "set grid\nset key below\nset datafile missing 'NaN'\n";
  s << "plot";
  for (std::size_t i = 0; i < f.series.size(); ++i) {
    const auto& se = f.series[i];
    const std::string src = "'" + f.name + ".dat' index " + std::to_string(i);
    const std::string lc = " lc " + std::to_string(se.color > 0 ? se.color : static_cast<int>(i) + 1);
    const std::string title = " title '" + escape_gnuplot(paper_symbols(se.name)) + "'";
    const std::string dt = se.dashed ? " dt 2" : "";
    s << (i ? ", \\\n     " : " ");
    switch (se.style) {
      case SeriesStyle::Points: s << src << " using 1:2 with points" << lc << " pt 7" << title; break;
      case SeriesStyle::Lines: s << src << " using 1:2 with lines" << lc << " lw 2" << dt << title; break;
      case SeriesStyle::LinesPoints:
        s << src << " using 1:2 with linespoints" << lc << " pt 7 lw 2" << dt << title;
        break;
      case SeriesStyle::ErrorBars: s << src << " using 1:2:3:4 with yerrorbars" << lc << " pt 7" << title; break;
      case SeriesStyle::Band:
        s << src << " using 1:3:4 with filledcurves" << lc << " fs transparent solid 0.25 noborder notitle, \\\n     "
          << src << " using 1:2 with lines" << lc << " lw 2" << dt << title;
        break;
    }
  }
  s << "\n" << tail(f.name);
  return s.str();
}

std::string gnuplot_script(const Heatmap& h) {
  std::ostringstream s;
  s << head(h.name, h.title, h.x_label, h.y_label);
  // Entry (r, c) at x = c, y = r, row 0 on top as in a printed matrix.
  s << "set size ratio -1\nset autoscale fix\nset yrange [*:*] reverse\nset palette rgbformulae 33,13,10\n"
    << "plot '" << h.name << ".dat' matrix with image notitle\n"
    << tail(h.name);
  return s.str();
}

std::string gnuplot_program() {
  const char* p = std::getenv("MDNPG_GNUPLOT");
  return p != nullptr && *p != '\0' ? std::string(p) : std::string("gnuplot");
}

bool gnuplot_available() {
  const std::string program = gnuplot_program();
  std::vector<char*> argv = {const_cast<char*>(program.c_str()), const_cast<char*>("--version"), nullptr};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, program.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return false;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

RenderResult render(const Figure& f, const std::string& dir) {
  validate(f);
  fs::create_directories(dir);
  write_text(fs::path(dir) / (f.name + ".dat"), gnuplot_data(f));
  write_text(fs::path(dir) / (f.name + ".gp"), gnuplot_script(f));
  return run_gnuplot(f.name, dir);
}

RenderResult render(const Heatmap& h, const std::string& dir) {
  validate(h);
  fs::create_directories(dir);
  write_text(fs::path(dir) / (h.name + ".dat"), gnuplot_data(h));
  write_text(fs::path(dir) / (h.name + ".gp"), gnuplot_script(h));
  return run_gnuplot(h.name, dir);
}

}  // namespace mdnpg::reports

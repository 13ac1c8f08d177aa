// The gnuplot driver (reports/include/mdnpg/reports/plot.hpp) and the escaping it relies on:
// real renderings (file signatures), hostile strings kept inert, a missing gnuplot reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "mdnpg/reports/escape.hpp"
#include "mdnpg/reports/plot.hpp"
#include "support/common.hpp"

namespace mdnpg::reports {
namespace {
namespace fs = std::filesystem;

using test::kHostile;

using test::slurp;

fs::path fresh_plot_dir(const std::string& name) {
  const auto p = fs::temp_directory_path() / ("mdnpg-plot-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(PaperSymbols, WholeWordsBecomeGreekLetters) {
  EXPECT_EQ(paper_symbols("rho"), "\u03c1");
  EXPECT_EQ(paper_symbols("exact V(thetabar^t)"), "exact V(\u03b8\u0304^t)");
  EXPECT_EQ(paper_symbols("MDNPG eta=0.001, beta=0.2"), "MDNPG \u03b7=0.001, \u03b2=0.2");
  EXPECT_EQ(paper_symbols("1 - rho^2 and mu_F"), "1 - \u03c1^2 and \u03bc_F");
  // Negative controls: parts of words, other cases and other words stay.
  EXPECT_EQ(paper_symbols("theta"), "\u03b8");  // not theta with an eta inside
  EXPECT_EQ(paper_symbols("betas Beta metadata etamax"), "betas Beta metadata etamax");
  // The Greek bytes pass escape_gnuplot unchanged; its escapes still apply around them.
  EXPECT_EQ(escape_gnuplot(paper_symbols("rho_i's")), "\u03c1\\_i''s");
}

TEST(EscapeGnuplot, KeepsStringsInertAndLiteral) {
  EXPECT_EQ(escape_gnuplot("it's"), "it''s");       // the single-quote escape
  EXPECT_EQ(escape_gnuplot("a\nb\rc"), "abc");      // no line break can end the command
  EXPECT_EQ(escape_gnuplot("x_1^2"), "x\\_1\\^2");  // one backslash: literal in enhanced text
  EXPECT_EQ(escape_gnuplot("{@&~}"), "\\{\\@\\&\\~\\}");
  EXPECT_EQ(escape_gnuplot("a\\b"), "a\\\\b");  // two backslashes show one
  // After escaping, the only quotes are doubled ones: the literal cannot be closed early.
  const auto e = escape_gnuplot(kHostile);
  for (std::size_t k = 0; k < e.size(); ++k)
    if (e[k] == '\'') {
      ASSERT_LT(k + 1, e.size());
      EXPECT_EQ(e[k + 1], '\'');
      ++k;
    }
}

TEST(EscapeHtml, NoMarkupSurvives) {
  const auto e = escape_html(kHostile);
  EXPECT_EQ(e.find('<'), std::string::npos);
  EXPECT_EQ(e.find('"'), std::string::npos);
  EXPECT_NE(e.find("&lt;/script&gt;"), std::string::npos);
}

TEST(Plot, FileStem) {
  EXPECT_EQ(file_stem("rate_ring-1"), "rate_ring-1");
  EXPECT_EQ(file_stem("../../etc/passwd"), "______etc_passwd");
  EXPECT_EQ(file_stem(""), "figure");
  EXPECT_EQ(file_stem(std::string(100, 'a')).size(), 64u);
}

Figure sample(const std::string& name) {
  Figure f;
  f.name = name;
  f.title = "rate " + kHostile;
  f.x_label = "nT";
  f.y_label = "E||grad V||^2";
  f.log_x = f.log_y = true;
  Series pts{kHostile,          SeriesStyle::ErrorBars, {10, 100, 1000}, {1, 0.2, 0.05},
             {0.8, 0.15, 0.04}, {1.2, 0.25, 0.06},      false,           0};
  Series band{"band",           SeriesStyle::Band, {10, 100, 1000}, {0.9, 0.3, 0.1},
              {0.7, 0.2, 0.05}, {1.1, 0.4, 0.15},  false,           2};
  Series ref{"ref", SeriesStyle::Lines, {10, 1000}, {1, 1 * std::pow(100.0, -2.0 / 3.0)}, {}, {}, true, 0};
  f.series = {pts, band, ref};
  return f;
}

TEST(Plot, ValidatesFigures) {
  auto f = sample("ok");
  EXPECT_NO_THROW(validate(f));
  f.name = "bad/name";
  EXPECT_THROW(validate(f), std::invalid_argument);
  f = sample("ok");
  f.series[0].x[0] = 0;  // log axis
  EXPECT_THROW(validate(f), std::invalid_argument);
  f = sample("ok");
  f.series[1].lo.pop_back();
  EXPECT_THROW(validate(f), std::invalid_argument);
}

TEST(Plot, ScriptAndData) {
  const auto f = sample("fig");
  const auto script = gnuplot_script(f);
  EXPECT_NE(script.find("set terminal svg"), std::string::npos);
  EXPECT_NE(script.find("set terminal pngcairo"), std::string::npos);
  EXPECT_NE(script.find("set terminal pdfcairo"), std::string::npos);
  EXPECT_NE(script.find("'fig.dat' index 2"), std::string::npos);
  EXPECT_NE(script.find("title '" + escape_gnuplot(kHostile) + "'"), std::string::npos);
  // Every line of the script has balanced single quotes (doubled quotes count twice).
  std::istringstream lines(script);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(std::count(line.begin(), line.end(), '\'') % 2, 0) << line;
  const auto data = gnuplot_data(f);
  EXPECT_EQ(data.find("script"), std::string::npos);  // names never reach the data file
  EXPECT_NE(data.find("\n\n\n# series 1\n"), std::string::npos);
}

TEST(Plot, RendersSvgPngPdfAndHostileNamesStayInert) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed (apt-get install gnuplot-nox)";
  const auto dir = fresh_plot_dir("render");
  const auto r = render(sample("fig"), dir.string());
  ASSERT_TRUE(r.rendered) << r.message;
  for (const char* ext : {".dat", ".gp", ".svg", ".png", ".pdf"})
    EXPECT_TRUE(fs::exists(dir / (std::string("fig") + ext))) << ext;
  EXPECT_FALSE(fs::exists(dir / "fig.log"));
  const auto png = slurp(dir / "fig.png");
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(slurp(dir / "fig.pdf").substr(0, 5), "%PDF-");
  const auto svg = slurp(dir / "fig.svg");
  EXPECT_TRUE(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // The hostile legend is shown as text (XML-escaped by gnuplot), not executed or interpreted.
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;/script>&lt;script>alert(1)&lt;/script>\"; system(\"rm\") ' ; system('touch PWNED')"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "PWNED"));
  EXPECT_FALSE(fs::exists(dir / "x"));
  fs::remove_all(dir);
}

TEST(Plot, HeatmapRendersAnEmbeddedImage) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const auto dir = fresh_plot_dir("heat");
  Heatmap h{"fisher", "Fisher matrix F(theta)", "column", "row", {{1, 0.5, 0}, {0.5, 2, 0.1}, {0, 0.1, 3}}};
  const auto r = render(h, dir.string());
  ASSERT_TRUE(r.rendered) << r.message;
  const auto svg = slurp(dir / "fisher.svg");
  // gnuplot's svg terminal embeds the image as a data URI: no file beside it is referenced.
  EXPECT_NE(svg.find("href='data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(slurp(dir / "fisher.dat"), "1 0.5 0\n0.5 2 0.10000000000000001\n0 0.10000000000000001 3\n");
  fs::remove_all(dir);
}

TEST(Plot, MissingGnuplotIsReportedAndTheScriptStays) {
  const auto dir = fresh_plot_dir("missing");
  ::setenv("MDNPG_GNUPLOT", "mdnpg-no-such-gnuplot-program", 1);
  const auto r = render(sample("fig"), dir.string());
  ::unsetenv("MDNPG_GNUPLOT");
  EXPECT_FALSE(r.rendered);
  EXPECT_NE(r.message.find("gnuplot"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "fig.gp"));
  EXPECT_TRUE(fs::exists(dir / "fig.dat"));
  EXPECT_FALSE(fs::exists(dir / "fig.svg"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mdnpg::reports

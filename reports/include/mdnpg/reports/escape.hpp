// Escaping of every string that reaches a report (HTML, Markdown, gnuplot): model names and
// option values come from users and must never be interpreted by the renderer.
#pragma once

#include <string>

namespace mdnpg::reports {

/// HTML text and attribute values: & < > " ' become entities; control bytes are dropped.
std::string escape_html(const std::string& s);
/// A gnuplot string literal body for use inside single quotes: ' doubles, control bytes are
/// dropped, and a backslash precedes a backslash and enhanced-text markup (^ _ @ & ~ { }) so a title
/// shows literally (in single quotes one backslash does this).
std::string escape_gnuplot(const std::string& s);
/// A figure label with the paper's symbols: the whole words theta, thetabar, rho, eta, beta,
/// gamma, omega, lambda, sigma and mu become the Greek letters (UTF-8; thetabar is theta with a
/// combining macron), so that gnuplot's svg, pngcairo and pdfcairo terminals (set encoding utf8)
/// show them. Whole words only: "beta" in "betas", or "eta" in "theta", stays. Applied before
/// escape_gnuplot, which passes the UTF-8 bytes through.
std::string paper_symbols(const std::string& s);
/// Markdown inline text: characters with meaning ( \ ` * _ { } [ ] ( ) # + - ! | < > ) are
/// backslash-escaped.
std::string escape_markdown(const std::string& s);

}  // namespace mdnpg::reports

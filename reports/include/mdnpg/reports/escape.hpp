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
/// Markdown inline text: characters with meaning ( \ ` * _ { } [ ] ( ) # + - ! | < > ) are
/// backslash-escaped.
std::string escape_markdown(const std::string& s);

}  // namespace mdnpg::reports

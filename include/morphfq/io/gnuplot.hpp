#pragma once
// Plots through gnuplot (Debian's gnuplot-nox), when it is installed.
#include <string>
#include <vector>

namespace morphfq {

/// Text for a double-quoted gnuplot enhanced-text string: the operators _ ^ @ & ~ { } and the
/// backslash escaped so they print as themselves ("Tf_s" gives Tf\\_s), the quote escaped for
/// the string. Only for double-quoted strings: gnuplot keeps a single-quoted string's
/// backslashes, so there the escape itself would print.
std::string gnuplot_escape(const std::string& text);

/// True when a `gnuplot` executable is on PATH.
bool gnuplot_available();

/// Runs a gnuplot script for each of the terminals "pngcairo" (or "png") and "svg", writing
/// `<stem>.png` and `<stem>.svg` in `directory`. The script must not set terminal or output;
/// `data` files it reads are referenced by absolute path. Each picture is written to a
/// temporary name and renamed when gnuplot succeeds. Returns the files written; throws
/// ToolError with gnuplot's message (or its exit status when it printed nothing) when it fails.
std::vector<std::string> plot_png_and_svg(const std::string& script, const std::string& directory,
                                          const std::string& stem, int width_px = 900,
                                          int height_px = 700);

}  // namespace morphfq

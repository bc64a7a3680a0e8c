// gnuplot_escape: enhanced-text operators in a label print as themselves. Checked by the
// expected escape sequences and by gnuplot itself, whose SVG output then holds the label as
// one plain text run (no subscript or superscript tspans).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "morphfq/io/gnuplot.hpp"
#include "support/run_cli.hpp"

namespace morphfq {
namespace {

TEST(GnuplotEscape, UnderscoreCaretAndBracesGetTheEnhancedTextEscape) {
  // In a double-quoted gnuplot string "\\" is one backslash, which makes the next
  // enhanced-text operator literal.
  EXPECT_EQ(gnuplot_escape("Tf_s"), R"(Tf\\_s)");
  EXPECT_EQ(gnuplot_escape("Kp_V"), R"(Kp\\_V)");
  EXPECT_EQ(gnuplot_escape("a^{b}"), R"(a\\^\\{b\\})");
  EXPECT_EQ(gnuplot_escape(R"(say "x")"), R"(say \"x\")");
  EXPECT_EQ(gnuplot_escape("plain 1.5 m/s"), "plain 1.5 m/s");
}

// The text of the SVG <text> element gnuplot draws for `set xlabel "<escaped label>"`.
std::string rendered_xlabel(const std::string& label) {
  const std::string dir = test::make_temp_dir("gnuplot_escape");
  const std::string gp = dir + "/l.gp", svg = dir + "/l.svg";
  std::ofstream(gp) << "set terminal svg enhanced\nset output '" << svg << "'\nunset tics\n"
                    << "set xlabel \"" << gnuplot_escape(label) << "\"\nplot x notitle\n";
  const int status = std::system(("gnuplot '" + gp + "' > /dev/null 2>&1").c_str());
  std::ifstream in(svg);
  std::stringstream all;
  all << in.rdbuf();
  std::filesystem::remove_all(dir);
  if (status != 0) return "gnuplot failed";
  const std::string text = all.str();
  const std::size_t open = text.find("<text>");
  if (open == std::string::npos) return "no text element";
  return text.substr(open, text.find("</text>", open) - open);
}

TEST(GnuplotEscape, GnuplotPrintsTheEscapedLabelsAsWritten) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  for (const std::string label : {"Tf_s", "Kp_V", "a^{b}"}) {
    const std::string text = rendered_xlabel(label);
    // One plain run: a subscript or superscript would be a second tspan (with dy).
    EXPECT_NE(text.find(">" + label + "</tspan>"), std::string::npos) << label << ": " << text;
    EXPECT_EQ(text.find("dy="), std::string::npos) << label << ": " << text;
  }
}

}  // namespace
}  // namespace morphfq

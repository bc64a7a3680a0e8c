// The robust plot data: a sample without a figure (untrimmed, or a non-finite margin) is
// gnuplot's missing value, so that the histograms neither plot nor count it.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "morphfq/control/design.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/report/robust_report.hpp"
#include "morphfq/robust/monte_carlo.hpp"
#include "morphfq/robust/uncertainty.hpp"
#include "support/run_cli.hpp"

namespace morphfq {
namespace {

struct SamplesFixture {
  Problem problem = default_problem();
  AircraftModel model = AircraftModel::from_problem(problem);
  UncertaintyModel uncertainty = [this] {
    UncertaintySpec spec;
    spec.fit_covariance = false;
    spec.quantities[static_cast<int>(UncertainQuantity::mass)] = {0.05, Distribution::normal};
    spec.quantities[static_cast<int>(UncertainQuantity::Cmq)] = {0.1, Distribution::uniform};
    return UncertaintyModel(model, spec);
  }();
  // Three samples: trimmed with every margin 0.25; untrimmed (the evaluation's -10 ranks it);
  // trimmed with a non-finite phugoid-damping margin.
  MonteCarloResult mc = [] {
    MonteCarloResult r;
    CandidateEvaluation trimmed;
    trimmed.trimmed = true;
    trimmed.feasible = true;
    trimmed.level = 1;
    trimmed.margin = 0.25;
    for (double& m : trimmed.quality_margins) m = 0.25;
    trimmed.decay_margin = trimmed.gain_margin_normalised = trimmed.phase_margin_normalised =
        trimmed.bandwidth_margin = trimmed.pole_margin = trimmed.sampled_loop_margin =
            trimmed.throttle_margin = trimmed.elevator_margin = 0.25;
    for (double& m : trimmed.command_margins) m = 0.25;
    CandidateEvaluation untrimmed;
    untrimmed.trimmed = false;
    untrimmed.trim_excess = 0.3;
    CandidateEvaluation no_phugoid = trimmed;
    no_phugoid.quality_margins[0] = std::numeric_limits<double>::quiet_NaN();
    r.evaluations = {trimmed, untrimmed, no_phugoid};
    r.samples = 3;
    return r;
  }();
};

std::vector<std::vector<std::string>> sample_rows(const std::string& data) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(data);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    rows.emplace_back();
    for (std::string f; fields >> f;) rows.back().push_back(f);
  }
  return rows;
}

TEST(RobustSamplesData, FiguresASampleDoesNotHaveAreNaNNotMinusTen) {
  const SamplesFixture f;
  const auto rows = sample_rows(robust_samples_data(f.mc, f.uncertainty, 1u, 0, 1));
  ASSERT_EQ(rows.size(), 3u);
  const std::size_t columns = 4 + kRequirementCount + 2;
  for (const auto& row : rows) ASSERT_EQ(row.size(), columns);
  for (std::size_t c = 3; c < 4 + kRequirementCount; ++c) {
    EXPECT_DOUBLE_EQ(std::stod(rows[0][c]), 0.25) << "column " << c + 1;
    EXPECT_EQ(rows[1][c], "NaN") << "column " << c + 1;  // untrimmed: no margin at all
  }
  EXPECT_EQ(rows[1][1], "5");    // the "no trim" class
  EXPECT_EQ(rows[2][4], "NaN");  // the non-finite phugoid margin
  EXPECT_DOUBLE_EQ(std::stod(rows[2][5]), 0.25);
}

// gnuplot itself, with the histogram script's datafile settings, counts and bins only the
// samples that have the figure: two in the design-margin column, one in the phugoid column.
TEST(RobustSamplesData, HistogramSettingsLeaveMissingSamplesUncounted) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const SamplesFixture f;
  const std::string dir = test::make_temp_dir("robust_samples_nan");
  const std::string data = dir + "/samples.dat", table = dir + "/table.txt";
  std::ofstream(data) << robust_samples_data(f.mc, f.uncertainty, 1u, 0, 1);
  const std::string script =
      robust_histogram_script(data, "t", design_options_from_problem(f.problem));
  const std::string settings = script.substr(0, script.find("set multiplot"));
  ASSERT_NE(settings.find("set datafile missing"), std::string::npos) << script;
  // Column 4: the design margin; column 5: the phugoid-damping margin (bin width 0.1).
  const std::string gp = dir + "/count.gp";
  std::ofstream(gp) << settings << "set table '" << table << "'\n"
                    << "bin(x, w) = w * floor(x / w) + w / 2\n"
                    << "plot '" << data << "' using (bin($4, 0.1)):(1.0) smooth frequency, \\\n"
                    << "     '" << data << "' using (bin($5, 0.1)):(1.0) smooth frequency\n";
  ASSERT_EQ(std::system(("gnuplot '" + gp + "' > /dev/null 2>&1").c_str()), 0);
  std::ifstream in(table);
  std::vector<std::vector<double>> blocks(1);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# Curve", 0) == 0 && !blocks.back().empty()) blocks.emplace_back();
    std::istringstream fields(line);
    double x = 0.0, count = 0.0;
    if (line.empty() || line[0] == '#' || !(fields >> x >> count)) continue;
    blocks.back().push_back(count);
    EXPECT_NEAR(x, 0.25, 1e-9) << line;  // the one bin [0.2, 0.3) of the finite margins
  }
  ASSERT_EQ(blocks.size(), 2u);
  ASSERT_EQ(blocks[0].size(), 1u);
  EXPECT_EQ(blocks[0][0], 2.0);  // the untrimmed sample is not counted
  ASSERT_EQ(blocks[1].size(), 1u);
  EXPECT_EQ(blocks[1][0], 1.0);  // nor the one without a phugoid margin
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace morphfq

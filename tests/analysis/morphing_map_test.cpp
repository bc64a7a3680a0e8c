#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "morphfq/analysis/morphing_map.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/model/longitudinal_equations.hpp"

namespace morphfq {
namespace {

// One CSV line split into cells ("..." quoted cells with "" for a quote).
std::vector<std::string> split_map_csv_line(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted && ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += ch;
    }
  }
  return cells;
}

// The default problem at 42 m/s: most morphing states need more than the 25 deg of elevator
// to trim (7 of the 5 x 5 states trim, `morphfq map --grid 5 --speed 42`).
constexpr double kPartlyTrimmedSpeed_m_s = 42.0;

struct PartlyTrimmedMap {
  AircraftModel model;
  OperatingPoint point;
  RequirementsSpec requirements;
  MorphingMap map;
};

PartlyTrimmedMap partly_trimmed_map() {
  const Problem problem = default_problem();
  PartlyTrimmedMap m{AircraftModel::from_problem(problem),
                     make_operating_point(problem.flight_condition),
                     problem.requirements,
                     {}};
  m.point.speed_m_s = kPartlyTrimmedSpeed_m_s;
  m.map = evaluate_morphing_map(m.model, m.point, m.requirements, 5);
  return m;
}

// Every row of map.csv against a fresh evaluate_open_loop of its (lambda, rho): an untrimmed
// state has empty figure cells and the trim's own message as its reason, never a 0.
TEST(MorphingMap, UntrimmedStatesHaveEmptyFiguresAndTheReason) {
  const PartlyTrimmedMap m = partly_trimmed_map();
  ASSERT_GT(m.map.trimmed_points(), 0);
  ASSERT_LT(m.map.trimmed_points(), 25);
  std::istringstream csv(morphing_map_csv(m.map));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split_map_csv_line(line);
  ASSERT_EQ(header.size(), 17u);
  EXPECT_EQ(header[15], "margin");
  EXPECT_EQ(header[16], "reason");
  int rows = 0, untrimmed = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = split_map_csv_line(line);
    ASSERT_EQ(cells.size(), 17u) << line;
    OperatingPoint p = m.point;
    p.lambda = std::stod(cells[0]);
    p.rho = std::stod(cells[1]);
    const OpenLoopResult fresh = evaluate_open_loop(m.model, p, m.requirements);
    EXPECT_EQ(cells[2], fresh.ok() ? "1" : "0") << line;
    if (fresh.ok()) {
      EXPECT_NEAR(std::stod(cells[15]), fresh.qualities.margin,
                  1e-5 * std::max(1.0, std::abs(fresh.qualities.margin)))
          << line;
      EXPECT_EQ(std::stoi(cells[14]), fresh.qualities.level) << line;
      EXPECT_EQ(cells[16], "") << line;
    } else {
      ++untrimmed;
      for (std::size_t k = 4; k <= 15; ++k) EXPECT_EQ(cells[k], "") << header[k] << ": " << line;
      EXPECT_FALSE(fresh.trim.message.empty());
      EXPECT_EQ(cells[16], fresh.trim.message) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 25);
  EXPECT_EQ(untrimmed, 25 - m.map.trimmed_points());
}

// The plot data gives an untrimmed state no margin (NaN, which gnuplot leaves out of the
// Level-1 contour) and the grey "no trim" class 5; a trimmed state its margin.
TEST(MorphingMap, PlotDataSkipsTheMarginOfUntrimmedStates) {
  const PartlyTrimmedMap m = partly_trimmed_map();
  std::istringstream data(morphing_map_gnuplot_data(m.map));
  int nan_rows = 0, rows = 0;
  for (std::string line; std::getline(data, line);) {
    if (line.empty()) continue;
    std::istringstream fields(line);
    double lambda = 0, rho = 0;
    int level = 0, trim_ok = 0;
    std::string margin;
    fields >> lambda >> rho >> level >> margin >> trim_ok;
    ASSERT_TRUE(fields) << line;
    const MorphingMapPoint& p = m.map.points[std::size_t(rows)];
    EXPECT_EQ(trim_ok, p.trim_ok ? 1 : 0) << line;
    if (p.trim_ok) {
      EXPECT_NEAR(std::stod(margin), std::clamp(p.margin, -1.0, 1.0), 1e-5) << line;
    } else {
      EXPECT_EQ(margin, "NaN") << line;
      EXPECT_EQ(level, 5) << line;
      ++nan_rows;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 25);
  EXPECT_EQ(nan_rows, 25 - m.map.trimmed_points());
}

}  // namespace
}  // namespace morphfq

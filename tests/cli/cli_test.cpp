// The command line: exit codes, the documented JSON keys, errors that name their cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace morphfq {
namespace {

using nlohmann::json;
using test::run_cli;

TEST(Cli, VersionAndHelp) {
  const auto version = run_cli("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("morphfq "), std::string::npos);
  const auto help = run_cli("fit --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--basis"), std::string::npos);
}

TEST(Cli, FitJsonHasTheDocumentedKeys) {
  const auto run = run_cli("fit --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json j = json::parse(run.out);
  for (const char* name : {"CL0", "CL_alpha", "CD0", "CD_alpha", "CD_alpha2", "Cm0", "Cm_alpha"}) {
    ASSERT_TRUE(j["coefficients"].contains(name)) << name;
    const json& c = j["coefficients"][name];
    for (const char* key :
         {"basis", "terms", "values", "stderr", "rmse", "r2", "max_residual", "loo_rmse"}) {
      EXPECT_TRUE(c.contains(key)) << name << "." << key;
    }
    EXPECT_EQ(c["basis"], "poly22");
    EXPECT_EQ(c["terms"], json({"1", "lambda", "rho", "lambda^2", "lambda*rho", "rho^2"}));
  }
  // The constant term of CL0 at (0, 0) is near the measured 0.0760.
  EXPECT_NEAR(j["coefficients"]["CL0"]["values"][0].get<double>(), 0.076, 0.002);
}

TEST(Cli, FitBiquadraticTermsAndNullStatistics) {
  const auto run = run_cli("fit --basis biquadratic --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json c = json::parse(run.out)["coefficients"]["Cm0"];
  EXPECT_EQ(c["terms"].size(), 9u);
  EXPECT_EQ(c["terms"][8], "lambda^2*rho^2");
  EXPECT_TRUE(c["loo_rmse"].is_null());  // 9 points, 9 terms: no degrees of freedom
  EXPECT_LT(c["max_residual"].get<double>(), 1e-12);
}

TEST(Cli, AnalyzeJsonHasTheDocumentedKeys) {
  const auto run = run_cli("analyze --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json j = json::parse(run.out);
  for (const char* key : {"speed_m_s", "altitude_m", "density_kg_m3", "lambda", "rho"}) {
    EXPECT_TRUE(j["condition"].contains(key)) << key;
  }
  for (const char* key : {"alpha_rad", "elevator_rad", "thrust_N"})
    EXPECT_TRUE(j["trim"].contains(key));
  EXPECT_EQ(j["state_space"]["states"], json({"V", "alpha", "q", "theta"}));
  EXPECT_EQ(j["state_space"]["inputs"], json({"elevator", "throttle"}));
  EXPECT_EQ(j["state_space"]["A"].size(), 4u);
  EXPECT_EQ(j["state_space"]["B"][0].size(), 2u);
  EXPECT_EQ(j["eigenvalues"].size(), 4u);
  EXPECT_TRUE(j["eigenvalues"][0].contains("re") && j["eigenvalues"][0].contains("im"));
  for (const char* key : {"wn_rad_s", "zeta", "level"}) {
    EXPECT_TRUE(j["modes"]["phugoid"].contains(key));
    EXPECT_TRUE(j["modes"]["short_period"].contains(key));
  }
  EXPECT_TRUE(j["modes"]["short_period"].contains("cap"));
  EXPECT_TRUE(j["level"].is_number_integer());
  // ISA density at 2000 m.
  EXPECT_NEAR(j["condition"]["density_kg_m3"].get<double>(), 1.0066, 0.001);
}

TEST(Cli, AnalyzeJsonJudgesEveryClosedLoopPoleAndTheBandwidth) {
  // The default problem has no controller gains: the bare airframe with the pilot's command
  // at the elevator (4 aircraft states + the actuator).
  const auto run = run_cli("analyze --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json j = json::parse(run.out);
  EXPECT_EQ(j["closed_loop"]["controller"]["structure"], "pitch_damper");
  const json& poles = j["closed_loop"]["poles"];
  ASSERT_EQ(poles.size(), 3u);  // short-period pair, phugoid pair, actuator root
  double share = 0.0;
  for (const json& p : poles) {
    for (const char* key : {"re", "im", "kind", "dominant_state", "participation", "theta_share",
                            "time_constant_s", "time_to_decay_s", "judged", "met"}) {
      EXPECT_TRUE(p.contains(key)) << key;
    }
    share += p["theta_share"].get<double>();
  }
  EXPECT_NEAR(share, 1.0, 1e-9);  // the residue shares add up
  for (const char* key : {"omega_bw_phase_rad_s", "omega_bw_gain_rad_s", "omega_bw_rad_s",
                          "omega_180_rad_s", "tau_p_s", "level"}) {
    EXPECT_TRUE(j["bandwidth"].contains(key)) << key;
  }
  EXPECT_EQ(j["bandwidth"]["input"], "delta_pilot");
  EXPECT_TRUE(j.contains("dropback"));
}

// The default design's closed-loop phugoid is the lone speed root of attitude hold: the
// summary shows the root and its time constant T = -1/s (taken here from the JSON's root),
// not a zeta of 1 with a margin that never limits the design.
TEST(Cli, DesignSummaryShowsALoneRealPhugoidAsRootAndTimeConstant) {
  const auto json_run = run_cli("design --json --no-validation");
  ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
  const json phugoid = json::parse(json_run.out)["closed_loop"]["modes"]["phugoid"];
  ASSERT_TRUE(phugoid["single_root"].get<bool>());
  const double root = phugoid["roots"][0]["re"].get<double>();
  ASSERT_LT(root, 0.0);
  char expected[64];
  std::snprintf(expected, sizeof expected, "real %.4g  T %.3g s", root, -1.0 / root);
  const auto run = run_cli("design --no-validation");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find(expected), std::string::npos) << expected << "\n" << run.out;
  EXPECT_NE(run.out.find("real root (L1, pole table)"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("+24.00"), std::string::npos) << run.out;
}

// The approach's trim reserves on its open-loop trim (analyze) and on its design's trim (design):
// the margins from the printed trim by hand, (min(dt, 1 - dt) - r) / r and (25 - |de| - r) / r.
TEST(Cli, AnalyzeAndDesignJudgeTheTrimReserves) {
  const std::string problem =
      std::string(MORPHFQ_SOURCE_DIR) + "/problems/morphing_approach_c.yaml";
  double open_loop_throttle = 0.0;
  for (const std::string command : {"analyze", "design --no-validation"}) {
    const auto run = run_cli(command + " " + problem + " --json");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const json j = json::parse(run.out);
    const json& t = j["throttle_reserve_requirement"];
    const double throttle = t["throttle"].get<double>();
    EXPECT_EQ(t["reserve"].get<double>(), 0.05);
    EXPECT_NEAR(t["margin"].get<double>(), (std::min(throttle, 1.0 - throttle) - 0.05) / 0.05,
                1e-12);
    const json& e = j["elevator_reserve_requirement"];
    EXPECT_EQ(e["reserve_deg"].get<double>(), 7.0);
    EXPECT_NEAR(e["margin"].get<double>(),
                (25.0 - std::abs(e["elevator_deg"].get<double>()) - 7.0) / 7.0, 1e-9);
    if (command == "analyze") {
      open_loop_throttle = throttle;
      EXPECT_LT(throttle, 0.05);  // unmorphed, near idle on the -3 deg path: below the reserve
      EXPECT_LT(t["margin"].get<double>(), 0.0);
    } else {
      EXPECT_GE(t["margin"].get<double>(), 0.0);  // the design morphed for drag
    }
  }
  // The summary line prints the same trim throttle and the margin worked by hand above.
  char line[160];
  std::snprintf(line, sizeof line,
                "Throttle reserve 0.05 each side (requirements.throttle_reserve): trim throttle "
                "%.4f, margin %+.3f, NOT met",
                open_loop_throttle, (open_loop_throttle - 0.05) / 0.05);
  const auto text = run_cli("analyze " + problem);
  EXPECT_NE(text.out.find(line), std::string::npos) << line << "\n" << text.out;
}

TEST(Cli, AnalyzeSeedConditionExitsOneNamingTheLift) {
  const auto run = run_cli("analyze --speed 29.9");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("CL = 1.59"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("cl_max"), std::string::npos) << run.err;
}

TEST(Cli, BadOptionValuesExitTwo) {
  for (const char* args :
       {"analyze --lambda 1.5", "analyze --speed nan", "analyze --altitude 12000",
        "analyze --rho -0.1", "fit --basis cubic", "analyze --lambda abc", "no-such-command",
        "analyze /nonexistent/problem.yaml"}) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args << ": " << run.err;
    EXPECT_FALSE(run.err.empty()) << args;
  }
  EXPECT_NE(run_cli("analyze --lambda 1.5").err.find("--lambda"), std::string::npos);
}

TEST(Cli, UnwritableOutFailsBeforeAnyWork) {
  const std::string dir = test::make_temp_dir("morphfq-ro");
  const std::string file = dir + "/a-file";
  std::ofstream(file) << "x";
  const auto run = run_cli("fit --out '" + file + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("not a directory"), std::string::npos) << run.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, FitOutWritesJsonAndCsvAndNoTemporaries) {
  const std::string dir = test::make_temp_dir("morphfq-fit");
  const auto run = run_cli("fit --out '" + dir + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(files, 3);  // fit.json, fit_data_vs_fit.csv and the run's manifest
  std::ifstream json_file(dir + "/fit.json");
  EXPECT_NO_THROW(json::parse(json_file));
  std::filesystem::remove_all(dir);
}

TEST(Cli, MapWritesCsvWithOneRowPerState) {
  const std::string dir = test::make_temp_dir("morphfq-map");
  const auto run = run_cli("map --grid 5 --out '" + dir + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream csv(dir + "/map.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1 + 25);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace morphfq

#pragma once
// The open-loop aircraft over an N x N grid of morphing states at one flight condition:
// where it trims and which flying-quality level it has (the picture an engineer looks at first).
#include <limits>
#include <string>
#include <vector>

#include "morphfq/analysis/open_loop.hpp"

namespace morphfq {

// A state that does not trim has no figures: every double below is NaN and every level 0
// (written as empty CSV cells), and `reason` says why.
struct MorphingMapPoint {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double lambda = 0.0, rho = 0.0;
  bool trim_ok = false;
  std::string trim_failure;  ///< to_string(TrimFailure), "none" when trimmed
  std::string reason;        ///< the trim's message when untrimmed, empty when trimmed
  Trim trim;                 ///< only meaningful when trim_ok
  double zeta_phugoid = kNone, zeta_short_period = kNone;
  double wn_phugoid_rad_s = kNone, wn_short_period_rad_s = kNone;
  double cap = kNone;
  int level_phugoid = 0, level_short_period = 0, level = 0;  ///< 0 when untrimmed
  double margin = kNone;  ///< smallest normalised Level-1 margin (NaN when untrimmed)
};

struct MorphingMap {
  int grid = 0;                          ///< points per axis
  std::vector<MorphingMapPoint> points;  ///< rho-major: index = i_rho * grid + i_lambda
  int level1_points() const;
  int trimmed_points() const;
};

/// Evaluates lambda, rho = 0, 1/(N-1), ..., 1 at the point's speed, altitude and flight path.
/// Throws InputError when grid < 2 or grid > 1001.
MorphingMap evaluate_morphing_map(const AircraftModel& model, const OperatingPoint& point,
                                  const RequirementsSpec& requirements, int grid);

/// CSV with header lambda,rho,trim_ok,trim_failure,alpha_deg,elevator_deg,throttle,
/// zeta_p,zeta_sp,wn_p_rad_s,wn_sp_rad_s,cap,level_p,level_sp,level,margin,reason. A state
/// that does not trim has empty cells from alpha_deg to margin and the trim's message as
/// reason (double-quoted, quotes doubled); a trimmed state has an empty reason.
std::string morphing_map_csv(const MorphingMap& map);

/// Gnuplot script of the level over (lambda, rho) with the Level-1 boundary (margin = 0)
/// and the trim-feasible boundary, reading `data_path` (written by morphing_map_gnuplot_data).
std::string morphing_map_gnuplot_script(const std::string& data_path, const std::string& title);
/// Grid data for gnuplot: "lambda rho level margin trim_ok" with blank lines between rows;
/// an untrimmed state has level 5 (the grey "no trim" class) and margin NaN (not contoured).
std::string morphing_map_gnuplot_data(const MorphingMap& map);

}  // namespace morphfq

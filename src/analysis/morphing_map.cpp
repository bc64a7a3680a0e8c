#include "morphfq/analysis/morphing_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/csv_text.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/gnuplot.hpp"

namespace morphfq {

int MorphingMap::level1_points() const {
  return int(std::count_if(points.begin(), points.end(),
                           [](const MorphingMapPoint& p) { return p.level == 1; }));
}

int MorphingMap::trimmed_points() const {
  return int(std::count_if(points.begin(), points.end(),
                           [](const MorphingMapPoint& p) { return p.trim_ok; }));
}

MorphingMap evaluate_morphing_map(const AircraftModel& model, const OperatingPoint& point,
                                  const RequirementsSpec& requirements, int grid) {
  if (grid < 2 || grid > 1001) {
    throw InputError("map grid must be between 2 and 1001 points per axis (got " +
                     std::to_string(grid) + ")");
  }
  MorphingMap map;
  map.grid = grid;
  map.points.reserve(std::size_t(grid) * std::size_t(grid));
  for (int j = 0; j < grid; ++j) {
    for (int i = 0; i < grid; ++i) {
      OperatingPoint p = point;
      p.lambda = double(i) / double(grid - 1);
      p.rho = double(j) / double(grid - 1);
      const OpenLoopResult r = evaluate_open_loop(model, p, requirements);
      MorphingMapPoint m;
      m.lambda = p.lambda;
      m.rho = p.rho;
      m.trim_ok = r.ok();
      m.trim_failure = to_string(r.trim.failure);
      m.trim = r.trim.trim;
      if (!r.ok()) m.reason = r.trim.message.empty() ? m.trim_failure : r.trim.message;
      if (r.ok()) {
        m.zeta_phugoid = r.modes.phugoid.zeta;
        m.zeta_short_period = r.modes.short_period.zeta;
        m.wn_phugoid_rad_s = r.modes.phugoid.wn_rad_s;
        m.wn_short_period_rad_s = r.modes.short_period.wn_rad_s;
        m.cap = r.qualities.cap.value;
        m.level_phugoid = r.qualities.phugoid_damping.level;
        m.level_short_period =
            std::max(r.qualities.short_period_damping.level,
                     std::max(r.qualities.cap.level, r.qualities.short_period_frequency.required
                                                         ? r.qualities.short_period_frequency.level
                                                         : 1));
        m.level = r.qualities.level;
        m.margin = r.qualities.margin;
      }
      map.points.push_back(m);
    }
  }
  return map;
}

namespace {

// A map CSV cell: empty for a figure the state does not have (NaN).
std::string map_csv_number(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace

std::string morphing_map_csv(const MorphingMap& map) {
  std::ostringstream out;
  out << "lambda,rho,trim_ok,trim_failure,alpha_deg,elevator_deg,throttle,zeta_p,zeta_sp,"
         "wn_p_rad_s,wn_sp_rad_s,cap,level_p,level_sp,level,margin,reason\n";
  for (const MorphingMapPoint& p : map.points) {
    out << map_csv_number(p.lambda) << ',' << map_csv_number(p.rho) << ',' << (p.trim_ok ? 1 : 0)
        << ',' << p.trim_failure;
    if (p.trim_ok) {
      for (double v : {rad_to_deg(p.trim.alpha_rad), rad_to_deg(p.trim.elevator_rad),
                       p.trim.throttle, p.zeta_phugoid, p.zeta_short_period, p.wn_phugoid_rad_s,
                       p.wn_short_period_rad_s, p.cap})
        out << ',' << map_csv_number(v);
      out << ',' << p.level_phugoid << ',' << p.level_short_period << ',' << p.level << ','
          << map_csv_number(p.margin) << ",\n";
    } else {
      // The 12 figure cells alpha_deg .. margin empty, then the reason.
      out << std::string(13, ',') << detail::csv_text(p.reason) << '\n';
    }
  }
  return out.str();
}

std::string morphing_map_gnuplot_data(const MorphingMap& map) {
  std::ostringstream out;
  for (int j = 0; j < map.grid; ++j) {
    for (int i = 0; i < map.grid; ++i) {
      const MorphingMapPoint& p = map.points[std::size_t(j) * map.grid + i];
      // Untrimmed points: level 5 (the grey class), no margin (NaN: gnuplot skips it in the
      // Level-1 contour), feasibility 0 (the trim-feasible contour at 0.5).
      out << p.lambda << ' ' << p.rho << ' ' << (p.trim_ok ? p.level : 5) << ' ';
      if (p.trim_ok && std::isfinite(p.margin))
        out << std::clamp(p.margin, -1.0, 1.0);
      else
        out << "NaN";
      out << ' ' << (p.trim_ok ? 1 : 0) << '\n';
    }
    out << '\n';
  }
  return out.str();
}

std::string morphing_map_gnuplot_script(const std::string& data_path, const std::string& title) {
  std::ostringstream s;
  s << "set title \"" << gnuplot_escape(title) << "\"\n"
    << "set xlabel 'span morphing ratio {/Symbol l}'\nset ylabel 'wing-angle morphing ratio "
       "{/Symbol r}'\n"
    << "set xrange [0:1]\nset yrange [0:1]\nset size ratio -1\n"
    << "set cbrange [0.5:5.5]\nset cbtics ('Level 1' 1, 'Level 2' 2, 'Level 3' 3, "
       "'worse' 4, 'no trim' 5)\n"
    << "set palette defined (0.5 '#2e9e44', 1.5 '#2e9e44', 1.5 '#f2d43d', 2.5 '#f2d43d', "
       "2.5 '#f08a24', 3.5 '#f08a24', 3.5 '#d62728', 4.5 '#d62728', 4.5 '#9e9e9e', 5.5 '#9e9e9e')\n"
    << "set contour base\nset cntrparam levels discrete 0\nunset surface\nset view map\n"
    << "set table '" << data_path << ".margin.tmp'\nsplot '" << data_path << "' using 1:2:4\n"
    << "set table '" << data_path << ".trim.tmp'\nset cntrparam levels discrete 0.5\n"
    << "splot '" << data_path << "' using 1:2:5\nunset table\nunset contour\n"
    << "plot '" << data_path << "' using 1:2:3 with image notitle, \\\n"
    << "     '" << data_path
    << ".margin.tmp' with lines lw 2 lc rgb 'black' title 'Level-1 boundary', \\\n"
    << "     '" << data_path
    << ".trim.tmp' with lines lw 2 dt 2 lc rgb 'blue' title 'trim-feasible boundary'\n"
    << "system('rm -f \"" << data_path << ".margin.tmp\" \"" << data_path << ".trim.tmp\"')\n";
  return s.str();
}

}  // namespace morphfq

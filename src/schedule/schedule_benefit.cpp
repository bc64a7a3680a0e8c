#include "morphfq/schedule/schedule_benefit.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "morphfq/io/gnuplot.hpp"
#include "morphfq/model/atmosphere.hpp"

namespace morphfq {

using nlohmann::json;

namespace {

OperatingPoint condition(const ScheduleOptions& o, double speed_m_s, double altitude_m) {
  OperatingPoint p;
  p.speed_m_s = speed_m_s;
  p.altitude_m = altitude_m;
  p.flight_path_rad = o.flight_path_rad;
  p.density_kg_m3 = isa_troposphere(altitude_m).density_kg_m3;
  return p;
}

MorphingBenefit benefit_at(const AircraftModel& model, const ScheduleOptions& o, double speed_m_s,
                           double altitude_m, const DesignPoint& scheduled,
                           const ScheduleBenefitOptions& bo) {
  DesignOptions d = o.design;
  d.requirements.category =
      envelope_category(o.envelope, o.design.requirements.category, speed_m_s);
  d.max_evaluations = bo.unmorphed_design_evaluations;
  std::optional<UnmorphedWarmStart> start;
  if (bo.warm_start_evaluations > 0)
    start = UnmorphedWarmStart{scheduled.gains, bo.warm_start_evaluations};
  return morphing_benefit(model, condition(o, speed_m_s, altitude_m), scheduled.lambda,
                          scheduled.rho, d, start);
}

json figure(bool available, double value) { return available ? json(value) : json(nullptr); }

json point_json(const MorphingBenefit& b) {
  const bool m = b.morphed.trimmed, u = b.unmorphed.trimmed, c = b.comparable;
  return {{"speed_m_s", b.speed_m_s},
          {"altitude_m", b.altitude_m},
          {"lambda", b.morphed.lambda},
          {"rho", b.morphed.rho},
          {"drag_N", figure(m, b.morphed.drag_N)},
          {"unmorphed_drag_N", figure(u, b.unmorphed.drag_N)},
          {"drag_saving_pct", figure(c, b.drag_saving_pct)},
          {"lift_to_drag", figure(m, b.morphed.lift_to_drag)},
          {"unmorphed_lift_to_drag", figure(u, b.unmorphed.lift_to_drag)},
          {"lift_to_drag_gain_pct", figure(c, b.lift_to_drag_gain_pct)},
          {"power_W", figure(m, b.morphed.power_required_W)},
          {"unmorphed_power_W", figure(u, b.unmorphed.power_required_W)},
          {"power_saving_pct", figure(c, b.power_saving_pct)},
          {"throttle", figure(m, b.morphed.throttle)},
          {"unmorphed_throttle", figure(u, b.unmorphed.throttle)},
          {"unmorphed_level1", b.unmorphed_level1},
          {"morphed_level1", b.morphed_level1},
          {"unmorphed_margin", figure(u, b.unmorphed_margin)}};
}

json envelope_json(const EnvelopeBenefit& e) {
  json points = json::array();
  for (const MorphingBenefit& b : e.points) points.push_back(point_json(b));
  return {{"comparable_points", e.comparable_points},
          {"enabling_points", e.enabling_points},
          {"mean_drag_saving_pct", e.mean_drag_saving_pct},
          {"max_drag_saving_pct", e.max_drag_saving_pct},
          {"mean_power_saving_pct", e.mean_power_saving_pct},
          {"max_power_saving_pct", e.max_power_saving_pct},
          {"morphing_helps", e.morphing_helps},
          {"note", e.note},
          {"enabling_note", e.enabling_note},
          {"points", points}};
}

std::string cell(bool available, double value) {
  if (!available) return "";
  std::ostringstream s;
  s.precision(8);
  s << value;
  return s.str();
}

}  // namespace

ScheduleBenefit schedule_benefit(const AircraftModel& model, const ScheduleOptions& options,
                                 const ScheduleResult& result, const ScheduleBenefitOptions& bo) {
  std::vector<MorphingBenefit> grid, verification;
  for (const SchedulePoint& p : result.points) {
    grid.push_back(benefit_at(model, options, p.speed_m_s, p.altitude_m, p.design, bo));
    grid.back().morphed_level1 = p.feasible;
  }
  for (const VerificationPoint& p : result.verification.points) {
    verification.push_back(benefit_at(model, options, p.speed_m_s, p.altitude_m, p.scheduled, bo));
    verification.back().morphed_level1 = p.feasible;
  }
  return {summarise_benefit(std::move(grid)), summarise_benefit(std::move(verification))};
}

json schedule_benefit_json(const ScheduleBenefit& benefit) {
  return {{"grid", envelope_json(benefit.grid)},
          {"verification", envelope_json(benefit.verification)}};
}

std::string benefit_csv_header() {
  return "drag_N,unmorphed_drag_N,drag_saving_pct,lift_to_drag,unmorphed_lift_to_drag,power_W,"
         "unmorphed_power_W,power_saving_pct,throttle,unmorphed_throttle,unmorphed_level1";
}

std::string benefit_csv_cells(const MorphingBenefit& b) {
  const bool m = b.morphed.trimmed, u = b.unmorphed.trimmed, c = b.comparable;
  return cell(m, b.morphed.drag_N) + "," + cell(u, b.unmorphed.drag_N) + "," +
         cell(c, b.drag_saving_pct) + "," + cell(m, b.morphed.lift_to_drag) + "," +
         cell(u, b.unmorphed.lift_to_drag) + "," + cell(m, b.morphed.power_required_W) + "," +
         cell(u, b.unmorphed.power_required_W) + "," + cell(c, b.power_saving_pct) + "," +
         cell(m, b.morphed.throttle) + "," + cell(u, b.unmorphed.throttle) + "," +
         (b.unmorphed_level1 ? "1" : "0");
}

std::string benefit_plot_data(const ScheduleBenefit& benefit, const ScheduleResult& result) {
  std::ostringstream out;
  out.precision(8);
  const std::size_t speeds = result.speeds_m_s.size();
  for (std::size_t h = 0; h < result.altitudes_m.size(); ++h) {
    out << "# altitude " << result.altitudes_m[h] << " m: V drag_saving_pct power_saving_pct\n";
    for (std::size_t v = 0; v < speeds; ++v) {
      const MorphingBenefit& b = benefit.grid.points[h * speeds + v];
      if (b.comparable)
        out << b.speed_m_s << " " << b.drag_saving_pct << " " << b.power_saving_pct << "\n";
    }
    out << "\n\n";
  }
  return out.str();
}

std::string benefit_gnuplot_script(const std::string& data_path, const std::string& title,
                                   const ScheduleResult& result) {
  std::ostringstream s;
  // Each line of the title escaped, joined by gnuplot's "\n".
  std::string lines;
  std::istringstream in(title);
  for (std::string line; std::getline(in, line);) {
    lines += (lines.empty() ? "" : "\\n") + gnuplot_escape(line);
  }
  s << "set title \"" << lines << "\"\nset grid\nset key outside right top\n"
    << "set xlabel 'speed V (m/s)'\nset ylabel 'trim drag saving over the unmorphed aircraft (%)'\n"
    << "plot ";
  for (std::size_t h = 0; h < result.altitudes_m.size(); ++h) {
    if (h) s << ", \\\n     ";
    s << "'" << data_path << "' index " << h << " using 1:2 with linespoints lw 2 title '"
      << result.altitudes_m[h] << " m'";
  }
  s << "\n";
  return s.str();
}

}  // namespace morphfq

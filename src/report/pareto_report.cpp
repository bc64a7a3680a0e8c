#include "morphfq/report/pareto_report.hpp"

#include <sstream>

#include "morphfq/io/gnuplot.hpp"
#include "morphfq/report/design_report.hpp"

namespace morphfq {

using nlohmann::json;

namespace {

json point_json(const ParetoPoint& p, const ControllerSpec& controller) {
  return {{"required_margin", p.required_margin},
          {"margin", p.margin},
          {"limiting", p.limiting},
          {"lambda", p.design.lambda},
          {"rho", p.design.rho},
          {"gains", gains_json(p.design.gains, controller)},
          {"drag_N", p.drag_N},
          {"power_W", p.power_W},
          {"objective", p.objective}};
}

}  // namespace

json pareto_json(const ParetoResult& result, const ParetoOptions& options,
                 const ControllerSpec& controller) {
  json front = json::array(), designs = json::array();
  for (const ParetoPoint& p : result.front) front.push_back(point_json(p, controller));
  const bool trimmed = result.max_margin_design.evaluation.trimmed;
  for (const ParetoPoint& p : result.designs) {
    json d = point_json(p, controller);
    d["feasible"] = p.feasible;
    d["dominated"] = p.dominated;
    designs.push_back(d);
  }
  return {{"objective", to_string(options.objective)},
          {"points", options.points},
          // No trim, no margin: null with the reason, never the search's internal penalty.
          {"max_margin", trimmed ? json(result.max_margin) : json(nullptr)},
          {"max_margin_requirement",
           trimmed ? json(nullptr) : json(result.max_margin_design.failed_requirement)},
          {"max_margin_reason",
           trimmed ? json(nullptr) : json(result.max_margin_design.failed_requirement_text)},
          {"evaluations", result.evaluations},
          {"time_s", result.time_s},
          {"front", front},
          {"designs", designs}};
}

std::string pareto_csv(const ParetoResult& result, const ControllerSpec& controller) {
  std::ostringstream out;
  out.precision(10);
  const json gain_names = gains_json(Gains{}, controller);
  out << "required_margin,margin,feasible,dominated,limiting,lambda,rho";
  for (const auto& [name, value] : gain_names.items()) out << "," << name;
  out << ",drag_N,power_W\n";
  for (const ParetoPoint& p : result.designs) {
    out << p.required_margin << "," << p.margin << "," << (p.feasible ? 1 : 0) << ","
        << (p.dominated ? 1 : 0) << "," << p.limiting << "," << p.design.lambda << ","
        << p.design.rho;
    const json gains = gains_json(p.design.gains, controller);
    for (const auto& [name, value] : gains.items()) out << "," << value.get<double>();
    out << "," << p.drag_N << "," << p.power_W << "\n";
  }
  return out.str();
}

std::string pareto_gnuplot_data(const ParetoResult& result) {
  std::ostringstream out;
  out.precision(10);
  out << "# front: margin objective lambda rho\n";
  for (const ParetoPoint& p : result.front) {
    out << p.margin << " " << p.objective << " " << p.design.lambda << " " << p.design.rho << "\n";
  }
  out << "\n\n# every feasible design: margin objective\n";
  for (const ParetoPoint& p : result.designs) {
    if (p.feasible) out << p.margin << " " << p.objective << "\n";
  }
  return out.str();
}

std::string pareto_gnuplot_script(const std::string& data_path, const std::string& title,
                                  const std::string& objective_label, double max_margin) {
  std::ostringstream s;
  s << "set multiplot layout 2,1 title \"" << gnuplot_escape(title) << "\"\n"
    << "set grid\nset key outside right top\n"
    << "set xrange [0:" << 1.05 * max_margin << "]\n"
    << "set xlabel 'design margin (smallest normalised margin over every requirement)'\n"
    << "set ylabel \"" << gnuplot_escape(objective_label) << "\"\n"
    << "plot '" << data_path << "' index 0 using 1:2 with linespoints lw 2 pt 7 title 'front', \\\n"
    << "     '' index 1 using 1:2 with points pt 6 ps 1.5 title 'designs'\n"
    << "set ylabel 'morphing ratio'\nset yrange [-0.05:1.05]\n"
    << "plot '" << data_path
    << "' index 0 using 1:3 with linespoints lw 2 pt 7 title 'span ratio lambda', \\\n"
    << "     '' index 0 using 1:4 with linespoints lw 2 pt 5 title 'wing-angle ratio rho'\n"
    << "unset multiplot\n";
  return s.str();
}

}  // namespace morphfq

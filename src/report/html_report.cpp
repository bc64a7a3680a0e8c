#include "morphfq/report/html_report.hpp"

#include "morphfq/io/design_file.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <set>
#include <sstream>
#include <string_view>

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/report/json_report.hpp"
#include "morphfq/report/svg_plot.hpp"

namespace morphfq {

using nlohmann::json;

namespace {

constexpr const char* kClosedColor = "#1f4e9c";
constexpr const char* kOpenColor = "#d2691e";
constexpr const char* kRequirementColor = "#b22222";

// ---- numbers and cells ----------------------------------------------------------------------

std::string fmt(double v, const char* pattern = "%.4g") {
  if (!std::isfinite(v)) return std::isinf(v) ? (v > 0 ? "&infin;" : "&minus;&infin;") : "&mdash;";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, v);
  return buffer;
}

// A JSON value as table text: numbers with 4 significant digits, null as a dash (the JSON
// writes non-finite numbers as null), strings escaped.
std::string cell(const json& v, const char* pattern = "%.4g") {
  if (v.is_null()) return "&mdash;";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return fmt(v.get<double>(), pattern);
  if (v.is_string()) return html_escape(v.get<std::string>());
  return html_escape(v.dump());
}

const json& at(const json& object, const char* key) {
  static const json null_value;  // a constant: what an absent key reads as
  if (!object.is_object()) return null_value;
  const auto it = object.find(key);
  return it == object.end() ? null_value : *it;
}

double number(const json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

std::string verdict(bool ok, const std::string& yes = "passed", const std::string& no = "FAILED") {
  return std::string("<span class=\"") + (ok ? "pass\">" : "fail\">") + (ok ? yes : no) + "</span>";
}

std::string level_cell(const json& level) {
  if (!level.is_number_integer()) return "&mdash;";
  const int l = level.get<int>();
  return "<span class=\"level l" + std::to_string(std::min(l, 4)) + "\">Level " +
         std::to_string(l) + "</span>";
}

std::string signed_margin(const json& margin) {
  if (!margin.is_number()) return "&mdash;";
  const double m = margin.get<double>();
  return std::string("<span class=\"") + (m >= 0 ? "pass" : "fail") + "\">" + fmt(m, "%+.3f") +
         "</span>";
}

class Table {
 public:
  explicit Table(std::vector<std::string> header, std::string css_class = "")
      : header_(std::move(header)), class_(std::move(css_class)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  bool empty() const { return rows_.empty(); }
  std::string html() const {
    std::ostringstream o;
    o << "<table" << (class_.empty() ? "" : " class=\"" + class_ + "\"") << "><thead><tr>";
    for (const std::string& h : header_) o << "<th>" << h << "</th>";
    o << "</tr></thead><tbody>\n";
    for (const auto& r : rows_) {
      o << "<tr>";
      for (const std::string& c : r) o << "<td>" << c << "</td>";
      o << "</tr>\n";
    }
    o << "</tbody></table>\n";
    return o.str();
  }

 private:
  std::vector<std::string> header_;
  std::string class_;
  std::vector<std::vector<std::string>> rows_;
};

std::string figure(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + caption + "</figcaption></figure>\n";
}

std::string section(const std::string& id, const std::string& title, const std::string& body) {
  return "<section id=\"" + id + "\"><h2>" + title + "</h2>\n" + body + "</section>\n";
}

// ---- generic JSON blocks (blocks other stages add to the design object) ---------------------

bool numeric_array(const json& v) {
  if (!v.is_array() || v.empty()) return false;
  for (const json& e : v) {
    if (!e.is_number() && !e.is_null()) return false;
  }
  return true;
}

bool object_array(const json& v) {
  if (!v.is_array() || v.empty()) return false;
  for (const json& e : v) {
    if (!e.is_object()) return false;
  }
  return true;
}

std::string pretty_key(const std::string& key) {
  std::string s = key;
  for (char& c : s) {
    if (c == '_') c = ' ';
  }
  return html_escape(s);
}

// Numeric arrays of one length >= 3, as (key, values): the first is the x axis.
using JsonSeries = std::vector<std::pair<std::string, const json*>>;

// Scalars and numeric arrays shorter than 3 in a key/value table; longer numeric arrays
// collected as series.
std::string json_scalars(const json& block, JsonSeries& series) {
  Table scalars({"quantity", "value"}, "kv");
  for (auto it = block.begin(); it != block.end(); ++it) {
    const json& v = it.value();
    if (v.is_primitive()) {
      scalars.row({pretty_key(it.key()), cell(v)});
    } else if (numeric_array(v) && v.size() < 3) {
      std::string text;
      for (const json& e : v) text += (text.empty() ? "" : ", ") + cell(e);
      scalars.row({pretty_key(it.key()), text});
    } else if (numeric_array(v)) {
      series.emplace_back(it.key(), &v);
    }
  }
  return scalars.empty() ? std::string() : scalars.html();
}

// The series of the first one's length plotted against the first (a log axis when the first
// is a frequency), and their samples in a folded table.
std::string json_series_figure(const JsonSeries& series) {
  std::ostringstream o;
  const std::size_t n = series.front().second->size();
  SvgPlotOptions po;
  po.x_label = series.front().first;
  po.log_x = series.front().first.find("rad_s") != std::string::npos ||
             series.front().first.find("frequency") != std::string::npos;
  SvgPlot plot(po);
  const char* colors[] = {kClosedColor, kOpenColor, "#2e8b57", "#6a5acd", "#708090"};
  std::vector<double> x;
  for (const json& e : *series.front().second) x.push_back(number(e));
  std::vector<std::string> header = {pretty_key(series.front().first)};
  for (std::size_t k = 1, c = 0; k < series.size(); ++k) {
    if (series[k].second->size() != n) continue;
    SvgSeries s;
    s.x = x;
    for (const json& e : *series[k].second) s.y.push_back(number(e));
    s.label = series[k].first;
    s.color = colors[c++ % 5];
    plot.add(std::move(s));
    header.push_back(pretty_key(series[k].first));
  }
  o << figure(plot.svg(), "From the JSON arrays of this block.");
  Table data(header, "data");
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::string> r;
    for (const auto& [key, values] : series) {
      if (values->size() == n) r.push_back(cell((*values)[i]));
    }
    data.row(std::move(r));
  }
  o << "<details><summary>" << n << " samples</summary>" << data.html() << "</details>\n";
  return o.str();
}

// An array of objects as one table: a column per scalar key, in order of first appearance.
std::string json_object_table(const json& objects) {
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (const json& e : objects) {
    for (auto k = e.begin(); k != e.end(); ++k) {
      if (k.value().is_primitive() && seen.insert(k.key()).second) keys.push_back(k.key());
    }
  }
  std::vector<std::string> header;
  for (const std::string& k : keys) header.push_back(pretty_key(k));
  Table t(header, "data");
  for (const json& e : objects) {
    std::vector<std::string> r;
    for (const std::string& k : keys) r.push_back(cell(at(e, k.c_str())));
    t.row(std::move(r));
  }
  return t.html();
}

// Renders any JSON object: scalars in a key/value table, arrays of objects as tables, numeric
// arrays of one length >= 3 as a plot of the first against the others (and a table), nested
// objects as sub-blocks.
std::string json_block(const json& block, const std::string& title, int depth) {
  std::ostringstream o;
  if (!title.empty())
    o << "<h" << std::min(3 + depth, 6) << ">" << title << "</h" << std::min(3 + depth, 6) << ">\n";
  if (!block.is_object()) {
    o << "<p>" << cell(block) << "</p>\n";
    return o.str();
  }
  JsonSeries series;
  o << json_scalars(block, series);
  if (series.size() >= 2) o << json_series_figure(series);
  for (auto it = block.begin(); it != block.end(); ++it) {
    const json& v = it.value();
    if (object_array(v)) {
      o << "<h" << std::min(4 + depth, 6) << ">" << pretty_key(it.key()) << "</h"
        << std::min(4 + depth, 6) << ">\n"
        << json_object_table(v);
    } else if (v.is_object()) {
      o << json_block(v, pretty_key(it.key()), depth + 1);
    }
  }
  return o.str();
}

// ---- the sections ----------------------------------------------------------------------------

// "Kp = 0.535, Ki = 0.31, Kd = 0.0179": the gains in the order of the control law.
std::string gains_text(const json& gains) {
  std::string text;
  for (const GainInfo& gain : kGainTable) {
    const std::string name(gain.name);
    if (gains.is_object() && gains.contains(name)) {
      text += (text.empty() ? "" : ", ") + name + " = " + cell(gains.at(name));
    }
  }
  return text;
}

// A morphing state in [0, 1], to four decimals.
std::string morphing_text(const json& value) { return cell(value, "%.4f"); }

std::string problem_section(const HtmlReportInput& in) {
  const json& d = in.design;
  const json& design = at(d, "design");
  const json& trim = at(d, "trim");
  Table t({"problem", ""}, "kv");
  t.row({"name", html_escape(in.problem_name)});
  t.row({"source", html_escape(in.problem_source)});
  if (!in.problem_description.empty()) t.row({"description", html_escape(in.problem_description)});
  t.row({"speed", fmt(in.speed_m_s, "%.2f") + " m/s"});
  t.row({"altitude", fmt(in.altitude_m, "%.0f") + " m"});
  t.row({"flight path angle", fmt(in.flight_path_deg, "%.2f") + " deg"});
  t.row({"flight-phase category / class", cell(at(d, "category")) + " / " + cell(at(d, "class"))});
  t.row(
      {"controller", cell(at(design, "structure")) +
                         (at(design, "auto_throttle") == json(true) ? " with auto-throttle" : "")});
  t.row({"actuator time constant", cell(at(design, "actuator_time_constant_s")) + " s"});
  Table p({"design point", ""}, "kv");
  p.row({"&lambda; (span ratio)", morphing_text(at(design, "lambda"))});
  p.row({"&rho; (wing-angle ratio)", morphing_text(at(design, "rho"))});
  p.row({"gains", gains_text(at(design, "gains"))});
  if (at(trim, "ok") == json(false)) {
    p.row({"trim", "<span class=\"fail\">none</span>: " + cell(at(trim, "message"))});
  } else {
    p.row({"trim &alpha;", cell(at(trim, "alpha_deg")) + " deg"});
    p.row({"trim elevator", cell(at(trim, "elevator_deg")) + " deg"});
    p.row({"trim throttle", cell(at(trim, "throttle"))});
    p.row({"trim drag", cell(at(trim, "drag_N")) + " N"});
  }
  p.row({"objective",
         cell(at(at(d, "objective"), "name")) + " = " + cell(at(at(d, "objective"), "value"))});
  return section(
      "problem", "Problem and flight condition",
      "<div class=\"side\"><div>" + t.html() + "</div><div>" + p.html() + "</div></div>\n");
}

// A mode named from one real root (a non-oscillatory phugoid): no wn or zeta to judge, its
// root and time constant instead, and its verdict in the pole table (as the design summary).
bool lone_real_root(const json& mode) {
  return at(mode, "found") == json(true) && mode.value("single_root", false);
}

std::string mode_text(const json& mode) {
  if (at(mode, "found") != json(true)) return "&mdash;";
  if (lone_real_root(mode)) {
    const double re = number(at(at(mode, "roots")[0], "re"));
    return "real " + fmt(re, "%.4g") + " 1/s" +
           (re < 0.0 ? ", T " + fmt(-1.0 / re, "%.3g") + " s" : std::string());
  }
  return "&omega;<sub>n</sub> " + cell(at(mode, "wn_rad_s")) + " rad/s, &zeta; " +
         cell(at(mode, "zeta"));
}

std::string loops_section(const HtmlReportInput& in) {
  const json& d = in.design;
  const json& open = in.figures.open_loop;
  const json& closed = at(d, "closed_loop");
  std::ostringstream o;
  Table modes({"", "open loop", "level", "closed loop", "level"});
  for (const char* m : {"phugoid", "short_period"}) {
    const json& om = at(at(open, "modes"), m);
    const json& cm = at(at(closed, "modes"), m);
    modes.row({pretty_key(m), mode_text(om), level_cell(at(om, "level")), mode_text(cm),
               level_cell(at(cm, "level"))});
  }
  o << "<h3>Modes</h3>\n" << modes.html();

  Table checks({"requirement", "open loop", "level", "margin", "closed loop", "level", "margin",
                "Level-1 band"});
  const json& oc = at(at(open, "flying_qualities"), "checks");
  const json& cc = at(at(closed, "flying_qualities"), "checks");
  for (const char* name :
       {"phugoid_damping", "short_period_damping", "cap", "short_period_frequency"}) {
    const json& a = at(oc, name);
    const json& b = at(cc, name);
    if (at(b, "required") != json(true) && at(a, "required") != json(true)) continue;
    // The damping of a lone real phugoid root is no figure: the pole table judges the root.
    const bool phugoid = std::string_view(name) == "phugoid_damping";
    const auto value = [&](const json& check, const json& loop) {
      return phugoid && lone_real_root(at(at(loop, "modes"), "phugoid")) ? std::string("real root")
                                                                         : cell(at(check, "value"));
    };
    const auto margin = [&](const json& check, const json& loop) {
      return phugoid && lone_real_root(at(at(loop, "modes"), "phugoid"))
                 ? std::string("pole table")
                 : signed_margin(at(check, "margin"));
    };
    checks.row({pretty_key(name), value(a, open), level_cell(at(a, "level")), margin(a, open),
                value(b, closed), level_cell(at(b, "level")), margin(b, closed),
                cell(at(b, "requirement"))});
  }
  checks.row({"<b>overall</b>", "", level_cell(at(open, "level")),
              signed_margin(at(open, "margin")), "",
              level_cell(at(at(closed, "flying_qualities"), "level")),
              signed_margin(at(at(closed, "flying_qualities"), "margin")), ""});
  o << "<h3>MIL-F-8785C levels (signed normalised margins: positive inside Level 1)</h3>\n"
    << checks.html();
  o << "<p class=\"limiting\">Limiting requirement: <b>" << cell(at(d, "limiting"))
    << "</b> (design margin " << signed_margin(at(d, "margin")) << ", "
    << level_cell(at(d, "level")) << "). " << cell(at(d, "message")) << "</p>\n";
  if (d.contains("failed_requirement")) {
    o << "<p class=\"fail\">Failed requirement " << cell(at(d, "failed_requirement")) << ": "
      << cell(at(d, "failed_requirement_text")) << "</p>\n";
  }

  auto pole_table = [](const json& eigenvalues) {
    Table t({"re (1/s)", "im (rad/s)", "&omega;<sub>n</sub> (rad/s)", "&zeta;"}, "poles");
    for (const json& e : eigenvalues) {
      const std::complex<double> s(number(at(e, "re")), number(at(e, "im")));
      const double wn = std::abs(s);
      t.row({fmt(s.real(), "%.5g"), fmt(s.imag(), "%.5g"), fmt(wn, "%.4g"),
             fmt(wn > 0 ? -s.real() / wn : std::nan(""), "%.4f")});
    }
    return t.html();
  };
  o << "<div class=\"side\"><div><h3>Open-loop poles</h3>\n"
    << pole_table(at(open, "eigenvalues")) << "</div><div><h3>Every closed-loop pole</h3>\n"
    << pole_table(at(closed, "eigenvalues")) << "</div></div>\n";
  return section("loops", "Open and closed loop", o.str());
}

std::string poles_section(const HtmlReportInput& in) {
  const json& open = in.figures.open_loop;
  const json& closed = at(in.design, "closed_loop");
  if (!at(closed, "eigenvalues").is_array()) {
    return section("poles", "Pole map with the MIL-F-8785C damping lines",
                   "<p>No trimmed design point: no poles.</p>\n");
  }
  SvgPlotOptions po;
  po.title = "Poles: open loop (o) and closed loop (x)";
  po.x_label = "Re s (1/s)";
  po.y_label = "Im s (rad/s)";
  po.height_px = 360;
  SvgPlot plot(po);
  // The zoom on the slow poles: a square around the origin of twice the largest phugoid wn.
  const double zoom =
      2.0 * std::max({number(at(at(at(open, "modes"), "phugoid"), "wn_rad_s")),
                      number(at(at(at(closed, "modes"), "phugoid"), "wn_rad_s")), 0.05});
  SvgPlotOptions zo = po;
  zo.title = "Near the origin (phugoid)";
  zo.x_min = -zoom, zo.x_max = 0.25 * zoom, zo.y_min = -zoom, zo.y_max = zoom;
  zo.width_px = 420;
  SvgPlot near(zo);
  auto poles = [](const json& eigenvalues, SvgMark mark, const char* color, const char* label) {
    SvgSeries s;
    for (const json& e : eigenvalues) {
      s.x.push_back(number(at(e, "re")));
      s.y.push_back(number(at(e, "im")));
    }
    s.mark = mark;
    s.color = color;
    s.label = label;
    return s;
  };
  SvgSeries o = poles(at(open, "eigenvalues"), SvgMark::circle, kOpenColor, "open loop");
  SvgSeries c = poles(at(closed, "eigenvalues"), SvgMark::cross, kClosedColor, "closed loop");
  double reach = 0.5;
  for (const SvgSeries* s : {&o, &c}) {
    for (std::size_t i = 0; i < s->x.size(); ++i) {
      if (std::isfinite(s->x[i]) && std::isfinite(s->y[i]))
        reach = std::max(reach, std::hypot(s->x[i], s->y[i]));
    }
  }
  // The MIL-F-8785C Level-1 damping limits as rays Re = -zeta wn, Im = +-wn sqrt(1 - zeta^2).
  Table lines({"line", "&zeta;", "requirement"});
  const json& checks = at(at(closed, "flying_qualities"), "checks");
  for (const char* name : {"phugoid_damping", "short_period_damping"}) {
    const json& check = at(checks, name);
    for (const char* bound : {"level1_min", "level1_max"}) {
      const double zeta = number(at(check, bound));
      if (!(zeta > 0.0 && zeta < 1.0)) continue;
      const double r = 1.2 * reach;
      const std::string label =
          std::string(name[0] == 'p' ? "ζp" : "ζsp") + " = " + fmt(zeta, "%.2f");
      for (SvgPlot* p : {&plot, &near}) {
        const double reach_here = p == &plot ? r : 0.9 * zoom;
        p->add(SvgSegment{0.0, 0.0, -zeta * reach_here, reach_here * std::sqrt(1 - zeta * zeta),
                          label, kRequirementColor});
        p->add(SvgSegment{0.0, 0.0, -zeta * reach_here, -reach_here * std::sqrt(1 - zeta * zeta),
                          "", kRequirementColor});
      }
      lines.row({pretty_key(name) + " (" + bound + ")", fmt(zeta, "%.3g"),
                 cell(at(check, "requirement"))});
    }
  }
  for (SvgPlot* p : {&plot, &near}) {
    p->add(SvgReferenceLine{true, 0.0, "", "#444444"});
    p->add(o);
    p->add(c);
  }
  return section("poles", "Pole map with the MIL-F-8785C damping lines",
                 "<div class=\"side\">" +
                     figure(plot.svg(),
                            "Dashed rays: constant damping &zeta; at the Level-1 limits; "
                            "a pole left of its ray has more damping.") +
                     figure(near.svg(), "The same near the origin, where the phugoid lies.") +
                     "</div>\n" + lines.html());
}

std::string bode_section(const HtmlReportInput& in) {
  const HtmlReportFigures& f = in.figures;
  const json& closed = at(in.design, "closed_loop");
  const double gm = number(at(closed, "gain_margin_db")),
               pm = number(at(closed, "phase_margin_deg"));
  const double wc = number(at(closed, "gain_crossover_rad_s")),
               w180 = number(at(closed, "phase_crossover_rad_s"));
  std::ostringstream o;
  if (f.has_loop) {
    SvgPlotOptions po;
    po.log_x = true;
    po.height_px = 260;
    po.x_label = "ω (rad/s)";
    po.title = "Loop gain |L(jω)| at the actuator input";
    po.y_label = "|L| (dB)";
    SvgPlot mag(po);
    mag.add(SvgSeries{f.omega_rad_s, f.loop_magnitude_db, "", kClosedColor, SvgMark::line});
    mag.add(SvgReferenceLine{false, 0.0, "0 dB", "#444444"});
    if (std::isfinite(wc))
      mag.add(SvgReferenceLine{true, wc, "ωc = " + fmt(wc, "%.3g"), kRequirementColor});
    if (std::isfinite(w180)) {
      mag.add(SvgReferenceLine{true, w180, "ω180: GM " + fmt(gm, "%.1f") + " dB", "#2e8b57"});
    }
    po.title = "Loop phase arg L(jω)";
    po.y_label = "phase (deg)";
    SvgPlot phase(po);
    phase.add(SvgSeries{f.omega_rad_s, f.loop_phase_deg, "", kClosedColor, SvgMark::line});
    phase.add(SvgReferenceLine{false, -180.0, "-180 deg", "#444444"});
    if (std::isfinite(wc)) {
      phase.add(SvgReferenceLine{true, wc, "PM " + fmt(pm, "%.1f") + " deg", kRequirementColor});
    }
    o << "<div class=\"side\">" << figure(mag.svg(), "Magnitude; dashed: the crossovers.")
      << figure(phase.svg(), "Phase (unwrapped); the phase margin is read at &omega;<sub>c</sub>.")
      << "</div>\n";
  }
  Table t({"margin", "value", "at (rad/s)"});
  t.row({"gain margin", fmt(gm, "%.2f") + " dB", fmt(w180, "%.4g")});
  t.row({"phase margin", fmt(pm, "%.2f") + " deg", fmt(wc, "%.4g")});
  o << t.html();
  return section("bode", "Loop Bode plot with the margins", o.str());
}

std::vector<double> scaled(const std::vector<double>& v, double factor, double offset = 0.0) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = offset + factor * v[i];
  return out;
}

// The pitch-attitude step: theta and the elevator against the +-2 % band and the settling
// time, beside the step's figures.
std::string step_response_part(const HtmlReportInput& in) {
  const HtmlReportFigures& f = in.figures;
  const json& step = at(at(in.design, "validation"), "step_response");
  const double to_deg = rad_to_deg(1.0);
  std::ostringstream o;
  const TimeHistory& h = f.step_closed.history;
  SvgPlotOptions po;
  po.title = "θref step of " + fmt(in.pitch_step_deg, "%.3g") + " deg (linear, sampled loop)";
  po.x_label = "t (s)";
  po.y_label = "Δθ (deg)";
  SvgPlot plot(po);
  plot.add(SvgSeries{h.t, scaled(h.theta, to_deg), "Δθ", kClosedColor, SvgMark::line});
  plot.add(SvgSeries{h.t, scaled(h.elevator, to_deg), "Δδe", "#2e8b57", SvgMark::dashed_line});
  plot.add(SvgReferenceLine{false, in.pitch_step_deg, "", "#444444"});
  plot.add(SvgReferenceLine{false, 1.02 * in.pitch_step_deg, "θref ± 2 %", kRequirementColor});
  plot.add(SvgReferenceLine{false, 0.98 * in.pitch_step_deg, "", kRequirementColor});
  const double ts = number(at(step, "settling_time_s"));
  if (std::isfinite(ts))
    plot.add(SvgReferenceLine{true, ts, "settled " + fmt(ts, "%.3g") + " s", kRequirementColor});
  o << "<div class=\"side\">"
    << figure(plot.svg(),
              "Pitch attitude and elevator after a step in &theta;<sub>ref</sub>; dashed "
              "grey: &theta;<sub>ref</sub>; dashed red: the &plusmn;2 % settling band and the "
              "settling time.");
  Table t({"figure", "value"}, "kv");
  t.row({"step", cell(at(step, "step_deg")) + " deg"});
  t.row({"rise time (10-90 %)", cell(at(step, "rise_time_s")) + " s"});
  t.row({"settling time (2 %)", cell(at(step, "settling_time_s")) + " s"});
  t.row({"overshoot", cell(at(step, "overshoot_pct")) + " %"});
  t.row({"settled", cell(at(step, "settled"))});
  t.row({"peak elevator", cell(at(step, "peak_elevator_deg")) + " deg (limit " +
                              fmt(in.elevator_limit_deg, "%.3g") + " deg)"});
  t.row({"peak elevator rate", cell(at(step, "peak_elevator_rate_deg_s")) + " deg/s"});
  t.row({"time at the elevator limit", cell(at(step, "elevator_at_limit_fraction"))});
  if (at(step, "throttle_saturated_fraction").is_number() &&
      at(step, "throttle_saturated_fraction").get<double>() > 0.0) {
    t.row({"time at a throttle limit", cell(at(step, "throttle_saturated_fraction"))});
  }
  o << "<div>" << t.html() << "</div></div>\n";
  return o.str();
}

// The alpha disturbance with and without the controller, and the Level-1 decay envelope.
std::string disturbance_part(const HtmlReportInput& in) {
  const HtmlReportFigures& f = in.figures;
  const double to_deg = rad_to_deg(1.0);
  std::ostringstream o;
  const TimeHistory& c = f.disturbance_closed.history;
  const TimeHistory& u = f.disturbance_open.history;
  SvgPlotOptions po;
  po.title = "α disturbance of " + fmt(in.alpha_disturbance_deg, "%.3g") + " deg";
  po.x_label = "t (s)";
  po.y_label = "Δα (deg)";
  SvgPlot plot(po);
  plot.add(SvgSeries{c.t, scaled(c.alpha, to_deg), "closed loop", kClosedColor, SvgMark::line});
  plot.add(SvgSeries{u.t, scaled(u.alpha, to_deg), "open loop", kOpenColor, SvgMark::dashed_line});
  // The Level-1 requirement drawn as a decay envelope: a short period with the minimum Level-1
  // damping at the closed-loop frequency decays as alpha0 exp(-zeta_min wn t).
  const json& sp = at(at(at(in.design, "closed_loop"), "modes"), "short_period");
  const double zeta_min =
      number(at(at(at(at(at(in.design, "closed_loop"), "flying_qualities"), "checks"),
                   "short_period_damping"),
                "level1_min"));
  const double wn = number(at(sp, "wn_rad_s"));
  Table t({"quantity", "value"}, "kv");
  if (std::isfinite(zeta_min) && std::isfinite(wn) && wn > 0) {
    SvgSeries up{{}, {}, "Level-1 ζsp envelope", kRequirementColor, SvgMark::dashed_line};
    SvgSeries down{{}, {}, "", kRequirementColor, SvgMark::dashed_line};
    for (double time : c.t) {
      const double e = in.alpha_disturbance_deg * std::exp(-zeta_min * wn * time);
      up.x.push_back(time), up.y.push_back(e), down.x.push_back(time), down.y.push_back(-e);
    }
    plot.add(std::move(up));
    plot.add(std::move(down));
    t.row({"envelope",
           "&plusmn;&Delta;&alpha;<sub>0</sub> exp(&minus;&zeta;<sub>min</sub> &omega;<sub>n</sub> "
           "t), &zeta;<sub>min</sub> = " +
               fmt(zeta_min, "%.3g") + ", &omega;<sub>n</sub> = " + fmt(wn, "%.4g") + " rad/s"});
  }
  o << "<div class=\"side\">"
    << figure(plot.svg(),
              "Angle of attack after an initial disturbance, with and without the controller.");
  t.row({"closed loop", html_escape(f.disturbance_closed.summary.one_line())});
  t.row({"open loop", html_escape(f.disturbance_open.summary.one_line())});
  t.row({"closed-loop peak elevator",
         fmt(rad_to_deg(f.disturbance_closed.summary.peak_elevator_rad), "%.4g") + " deg"});
  o << "<div>" << t.html() << "</div></div>\n";
  return o.str();
}

std::string responses_section(const HtmlReportInput& in) {
  if (!in.figures.has_responses) {
    return section("responses", "Time responses",
                   "<p>No trimmed design point: no time responses.</p>\n");
  }
  std::string html = in.figures.has_step ? step_response_part(in) : std::string();
  html += disturbance_part(in);
  return section("responses", "Time responses", html);
}

std::string map_color(int level) {
  switch (level) {
    case 1: return "#8fd18f";
    case 2: return "#f3e37a";
    case 3: return "#f2a65a";
    case 0: return "#bbbbbb";
    default: return "#e06666";
  }
}

std::string map_section(const HtmlReportInput& in) {
  const MorphingMap& map = in.figures.map;
  std::ostringstream o;
  if (map.grid < 2) return section("map", "Open-loop level map", "<p>Not computed.</p>\n");
  const double h = 0.5 / (map.grid - 1);
  SvgPlotOptions po;
  po.title = "Open-loop level over (λ, ρ)";
  po.x_label = "λ (span ratio)";
  po.y_label = "ρ (wing-angle ratio)";
  po.x_min = -h, po.x_max = 1 + h, po.y_min = -h, po.y_max = 1 + h;
  po.width_px = 460;
  po.height_px = 420;
  SvgPlot plot(po);
  Table t({"&lambda;", "&rho;", "trimmed", "level", "margin", "&zeta;<sub>p</sub>",
           "&zeta;<sub>sp</sub>", "&omega;<sub>sp</sub> (rad/s)"},
          "data");
  int counts[5] = {0, 0, 0, 0, 0};
  for (const MorphingMapPoint& p : map.points) {
    const int level = p.trim_ok ? std::min(p.level, 4) : 0;
    ++counts[level];
    plot.add(SvgCell{p.lambda - h, p.rho - h, p.lambda + h, p.rho + h, map_color(level),
                     "lambda " + fmt(p.lambda, "%.3f") + ", rho " + fmt(p.rho, "%.3f") + ": " +
                         (p.trim_ok ? "Level " + std::to_string(p.level) : "no trim")});
    t.row({fmt(p.lambda, "%.3f"), fmt(p.rho, "%.3f"),
           p.trim_ok ? "yes" : html_escape(p.trim_failure),
           p.trim_ok ? std::to_string(p.level) : "&mdash;",
           p.trim_ok ? fmt(p.margin, "%+.3f") : "&mdash;",
           p.trim_ok ? fmt(p.zeta_phugoid, "%.4f") : "&mdash;",
           p.trim_ok ? fmt(p.zeta_short_period, "%.4f") : "&mdash;",
           p.trim_ok ? fmt(p.wn_short_period_rad_s, "%.4g") : "&mdash;"});
  }
  const json& design = at(in.design, "design");
  plot.add(SvgSeries{{number(at(design, "lambda"))},
                     {number(at(design, "rho"))},
                     "design point",
                     "#000000",
                     SvgMark::cross});
  std::ostringstream legend;
  legend << "<ul class=\"legend\">";
  const char* names[] = {"no trim", "Level 1", "Level 2", "Level 3", "worse than Level 3"};
  for (int l = 1; l <= 4; ++l) {
    legend << "<li><span class=\"swatch\" style=\"background:" << map_color(l) << "\"></span>"
           << names[l] << ": " << counts[l] << "</li>";
  }
  legend << "<li><span class=\"swatch\" style=\"background:" << map_color(0) << "\"></span>"
         << names[0] << ": " << counts[0] << "</li></ul>\n";
  o << "<div class=\"side\">"
    << figure(plot.svg(),
              "Cells coloured by the open-loop level at the flight "
              "condition; &times;: the design point.")
    << "<div>" << legend.str() << "<p>" << map.grid << " &times; " << map.grid
    << " grid: " << map.level1_points() << " Level-1 points, " << map.trimmed_points()
    << " trimmed.</p></div></div>\n";
  o << "<details><summary>Every grid point</summary>" << t.html() << "</details>\n";
  return section("map", "Open-loop level map over (&lambda;, &rho;)", o.str());
}

std::string validation_section(const json& v) {
  if (!v.is_object()) return section("validation", "Validation", "<p>Not run.</p>\n");
  std::ostringstream o;
  o << "<p>Overall: " << verdict(at(v, "passed") == json(true)) << " &mdash; "
    << cell(at(v, "message")) << "</p>\n";
  Table t({"check", "verdict", "detail"});
  for (const char* m : {"phugoid", "short_period"}) {
    const json& mv = at(v, m);
    t.row({pretty_key(m) + " (simulated vs eigen-analysis)",
           verdict(at(mv, "passed") == json(true)),
           "&zeta; " + cell(at(mv, "zeta_sim")) + " vs " + cell(at(mv, "zeta_eig")) + " (error " +
               cell(at(mv, "zeta_error")) + "), &omega;<sub>n</sub> " + cell(at(mv, "wn_sim")) +
               " vs " + cell(at(mv, "wn_eig")) + " (error " + cell(at(mv, "wn_error")) +
               "), tolerance " + cell(at(mv, "tolerance"))});
  }
  const json& nl = at(v, "nonlinear");
  t.row({"nonlinear vs linear", verdict(at(nl, "passed") == json(true)),
         "max deviation " + cell(at(nl, "max_deviation")) + " at " +
             cell(at(nl, "perturbation_deg")) + " deg (tolerance " + cell(at(nl, "tolerance")) +
             "), agrees up to " + cell(at(nl, "agrees_up_to_deg")) + " deg"});
  const json& sl = at(v, "sampled_loop");
  t.row({"sampled loop (T = " + cell(at(sl, "sample_time_s")) + " s)",
         verdict(at(sl, "passed") == json(true)),
         "spectral radius " + cell(at(sl, "spectral_radius")) + "; " + cell(at(sl, "message"))});
  const json& st = at(v, "step_response");
  if (at(st, "available") == json(true)) {
    t.row({"step response", verdict(at(st, "settled") == json(true), "settled", "not settled"),
           "rise " + cell(at(st, "rise_time_s")) + " s, settling " +
               cell(at(st, "settling_time_s")) + " s, overshoot " + cell(at(st, "overshoot_pct")) +
               " %"});
    const json& lv = at(st, "linear_validity");
    if (at(lv, "within") == json(false)) {
      t.row({"linear model's range", "left", cell(at(lv, "message"))});
    }
  }
  o << t.html();
  if (object_array(at(nl, "sweep"))) {
    Table s({"perturbation (deg)", "max deviation", "saturated", "diverged", "agrees", "status"},
            "data");
    for (const json& c : at(nl, "sweep")) {
      s.row({cell(at(c, "perturbation_deg")), cell(at(c, "max_deviation")),
             cell(at(c, "saturated")), cell(at(c, "diverged")), cell(at(c, "agrees")),
             cell(at(c, "status"))});
    }
    o << "<h3>Nonlinear perturbation sweep</h3>\n" << s.html();
  }
  return section("validation", "Validation verdicts", o.str());
}

std::string optimizer_section(const json& d) {
  const json& opt = at(d, "optimizer");
  Table t({"quantity", "value"}, "kv");
  for (auto it = opt.begin(); it != opt.end(); ++it)
    t.row({pretty_key(it.key()), cell(it.value())});
  return section("optimizer", "Optimizer", t.html());
}

constexpr const char* kStyle = R"CSS(
body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;color:#222;max-width:1320px;margin:0 auto;padding:12px 24px;line-height:1.35;font-size:14px}
header{border-bottom:3px solid #1f4e9c;margin-bottom:8px}
h1{font-size:22px;margin:4px 0}
h2{font-size:18px;color:#1f4e9c;border-bottom:1px solid #ccd;margin:22px 0 8px;padding-bottom:2px}
h3{font-size:15px;margin:12px 0 4px}
h4,h5,h6{font-size:14px;margin:10px 0 4px}
nav{font-size:13px;margin:6px 0 10px}
nav a{margin-right:12px;color:#1f4e9c;text-decoration:none}
table{border-collapse:collapse;margin:6px 0 10px;font-size:13px}
th,td{border:1px solid #ccd;padding:3px 8px;text-align:left;vertical-align:top}
th{background:#eef1f8}
td{font-variant-numeric:tabular-nums}
table.data td,table.poles td{text-align:right}
.side{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}
.side>*{flex:1 1 420px;min-width:0}
figure{margin:6px 0}
figure svg{max-width:100%;height:auto;border:1px solid #dde}
figcaption{font-size:12px;color:#555}
.pass{color:#1d7a1d;font-weight:bold}
.fail{color:#b22222;font-weight:bold}
.level{padding:0 5px;border-radius:3px;white-space:nowrap}
.l1{background:#8fd18f}.l2{background:#f3e37a}.l3{background:#f2a65a}.l4{background:#e06666}
.verdict{font-size:16px;margin:6px 0}
.legend{list-style:none;padding:0}
.legend li{margin:2px 0}
.swatch{display:inline-block;width:14px;height:14px;margin-right:6px;vertical-align:middle;border:1px solid #999}
details summary{cursor:pointer;color:#1f4e9c;margin:4px 0}
footer{margin-top:24px;font-size:12px;color:#666;border-top:1px solid #ccd}
@media print{
 body{max-width:none;padding:0;font-size:10.5pt}
 nav,details summary{display:none}
 details>*{display:block}
 section{break-inside:auto}
 figure,table{break-inside:avoid}
 h2{break-after:avoid}
 a{color:inherit;text-decoration:none}
 @page{size:A4;margin:14mm}
}
)CSS";

}  // namespace

HtmlReportInput html_report_input(const Problem& problem, json design,
                                  const HtmlReportOptions& options) {
  if (!(options.disturbance_duration_s > 0.0)) {
    throw InputError("report option disturbance_duration_s = " +
                     std::to_string(options.disturbance_duration_s) + ": must be > 0 s");
  }
  if (options.map_grid < 2 || options.map_grid > 1001) {
    throw InputError("report option map_grid = " + std::to_string(options.map_grid) +
                     ": must be in [2, 1001]");
  }
  if (!(options.bode_min_rad_s > 0.0 && options.bode_max_rad_s > options.bode_min_rad_s) ||
      options.bode_points < 2) {
    throw InputError(
        "report options bode_min_rad_s, bode_max_rad_s, bode_points: need 0 < min < max and >= 2 "
        "points");
  }
  HtmlReportInput in;
  in.problem_name = problem.name;
  in.problem_source = problem.source;
  in.problem_description = problem.description;
  in.speed_m_s = problem.flight_condition.speed_m_s;
  in.altitude_m = problem.flight_condition.altitude_m;
  in.flight_path_deg = rad_to_deg(problem.flight_condition.flight_path_rad);
  in.elevator_limit_deg = rad_to_deg(problem.elevator.position_limit_rad);
  in.pitch_step_deg = rad_to_deg(problem.simulation.pitch_step_rad);
  in.alpha_disturbance_deg = rad_to_deg(problem.simulation.alpha_disturbance_rad);

  FlightCondition condition = problem.flight_condition;
  // The design's own control law and gains (every gain of the gain table, the structure,
  // auto-throttle and actuator of the report), as `morphfq simulate --design` flies them.
  // The design's own control law and gains, read as `morphfq simulate --design` reads them.
  const DesignFile file = design_from_report(design, problem.controller, "design");
  ControllerSpec controller = file.controller;
  const Gains& gains = file.point.gains;
  condition.lambda = file.point.lambda;
  condition.rho = file.point.rho;
  in.design = std::move(design);

  const AircraftModel model = AircraftModel::from_problem(problem);
  const OperatingPoint point = make_operating_point(condition);
  const OpenLoopResult open = evaluate_open_loop(model, point, problem.requirements);
  HtmlReportFigures& f = in.figures;
  f.open_loop = open_loop_json(open);
  f.map = evaluate_morphing_map(model, point, problem.requirements, options.map_grid);
  if (!open.ok()) return in;

  const LoopTransfer loop = loop_at_actuator_input(open.model, controller, gains);
  f.has_loop = true;
  double previous = 0.0;
  for (int k = 0; k < options.bode_points; ++k) {
    const double w =
        options.bode_min_rad_s * std::pow(options.bode_max_rad_s / options.bode_min_rad_s,
                                          double(k) / (options.bode_points - 1));
    const std::complex<double> L = loop_response(loop, w);
    double phase = rad_to_deg(std::arg(L));
    // Unwrap: the branch of arg L nearest the previous sample.
    if (k > 0) phase -= 360.0 * std::round((phase - previous) / 360.0);
    previous = phase;
    f.omega_rad_s.push_back(w);
    f.loop_magnitude_db.push_back(20.0 * std::log10(std::abs(L)));
    f.loop_phase_deg.push_back(phase);
  }

  SimulationOptions sim = simulation_options(problem);
  if (options.response_duration_s > 0.0) sim.spec.duration_s = options.response_duration_s;
  const SimulationSetup closed_setup = make_simulation_setup(open, controller, gains);
  const SimulationSetup open_setup = make_simulation_setup(open, controller, Gains{});
  SimulationOptions disturbance = sim;
  disturbance.spec.scenario = Scenario::alpha_disturbance;
  disturbance.spec.duration_s = std::min(sim.spec.duration_s, options.disturbance_duration_s);
  f.disturbance_closed = simulate_linear(closed_setup, disturbance);
  f.disturbance_open = simulate_linear(open_setup, disturbance);
  f.has_responses = true;
  if (controller.structure == ControllerStructure::pitch_attitude_pid) {
    sim.spec.scenario = Scenario::pitch_step;
    f.step_closed = simulate_linear(closed_setup, sim);
    f.has_step = true;
  }
  return in;
}

namespace {

// The design report's blocks rendered by their own sections; everything else is rendered
// generically.
bool has_own_section(const std::string& key) {
  static const std::set<std::string> keys = {"design",
                                             "feasible",
                                             "message",
                                             "category",
                                             "class",
                                             "trim",
                                             "open_loop",
                                             "closed_loop",
                                             "level",
                                             "margin",
                                             "limiting",
                                             "failed_requirement",
                                             "failed_requirement_text",
                                             "objective",
                                             "optimizer",
                                             "validation",
                                             "command_response",
                                             "speed_response",
                                             "bandwidth",
                                             "equivalent_system",
                                             "robust",
                                             "robust_analysis",
                                             "schedule",
                                             "files",
                                             "note"};
  return keys.count(key) > 0;
}

// The title line: the design's verdict, validation, morphing state, gains and margin.
std::string report_header(const HtmlReportInput& in) {
  const json& d = in.design;
  std::ostringstream o;
  const bool feasible = at(d, "feasible") == json(true);
  const json& validation = at(d, "validation");
  o << "<header><h1>MorphFQ design report: <span id=\"problem-name\">"
    << html_escape(in.problem_name) << "</span></h1>\n<p class=\"verdict\">Design "
    << verdict(feasible, "Level 1 (feasible)", "NOT Level 1") << "; validation "
    << (validation.is_object() ? verdict(at(validation, "passed") == json(true))
                               : std::string("not run"))
    << ". &lambda; = " << morphing_text(at(at(d, "design"), "lambda"))
    << ", &rho; = " << morphing_text(at(at(d, "design"), "rho")) << ", "
    << gains_text(at(at(d, "design"), "gains")) << "; margin " << signed_margin(at(d, "margin"))
    << " limited by " << cell(at(d, "limiting")) << ".</p></header>\n";
  return o.str();
}

// A block of the design JSON rendered generically, under its own section.
struct Block {
  std::string key, title;
};

// The further blocks: the figures of the design (command response, bandwidth, equivalent
// system, unknown blocks) go after the time responses; the robust analysis and the schedule,
// which look beyond the design point, after the validation.
struct FurtherBlocks {
  std::vector<Block> figures, beyond;
};

FurtherBlocks further_blocks(const json& d) {
  FurtherBlocks b;
  for (const auto& [key, title] :
       {std::pair<std::string, std::string>{"command_response", "Command response"},
        {"speed_response", "Speed response (exact: the airspeed in the command step, per degree)"},
        {"bandwidth", "Bandwidth"},
        {"equivalent_system", "Equivalent system"}}) {
    if (d.contains(key)) b.figures.push_back({key, title});
  }
  for (auto it = d.begin(); it != d.end(); ++it) {
    if (!has_own_section(it.key()) && it.value().is_structured())
      b.figures.push_back({it.key(), pretty_key(it.key())});
  }
  for (const auto& [key, title] : {std::pair<std::string, std::string>{"robust", "Robust analysis"},
                                   {"robust_analysis", "Robust analysis"},
                                   {"schedule", "Schedule"}}) {
    if (d.contains(key)) b.beyond.push_back({key, title});
  }
  return b;
}

}  // namespace

std::string html_report(const HtmlReportInput& in) {
  const json& d = in.design;
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>MorphFQ design report: " << html_escape(in.problem_name) << "</title>\n"
    << "<style>" << kStyle << "</style>\n</head>\n<body>\n";
  o << report_header(in);
  const auto [figures, beyond] = further_blocks(d);
  auto links = [](const std::vector<Block>& blocks) {
    std::string html;
    for (const Block& b : blocks)
      html += "<a href=\"#" + html_escape(b.key) + "\">" + b.title + "</a>";
    return html;
  };
  auto sections = [&d](const std::vector<Block>& blocks) {
    std::string html;
    for (const Block& b : blocks)
      html += section(html_escape(b.key), b.title, json_block(d.at(b.key), "", 0));
    return html;
  };
  o << "<nav><a href=\"#problem\">Problem</a><a href=\"#loops\">Open/closed loop</a><a "
       "href=\"#poles\">Poles</a>"
       "<a href=\"#bode\">Bode</a><a href=\"#responses\">Responses</a>"
    << links(figures) << "<a href=\"#map\">Level map</a><a href=\"#validation\">Validation</a>"
    << links(beyond) << "<a href=\"#optimizer\">Optimizer</a></nav>\n";
  o << problem_section(in) << loops_section(in) << poles_section(in) << bode_section(in)
    << responses_section(in) << sections(figures) << map_section(in)
    << validation_section(at(d, "validation")) << sections(beyond);
  o << optimizer_section(d);
  o << "<footer>MorphFQ " << MORPHFQ_VERSION
    << " &mdash; linear figures recomputed at the design point from "
    << html_escape(in.problem_source)
    << "; every number of the figures is also in a table.</footer>\n"
    << "</body>\n</html>\n";
  return o.str();
}

}  // namespace morphfq

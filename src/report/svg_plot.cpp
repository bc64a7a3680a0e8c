#include "morphfq/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace morphfq {

namespace {

constexpr double kLeft = 62.0, kRight = 14.0, kTop = 26.0, kBottom = 40.0;

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

// Tick text: %g with up to 4 significant digits, "0" for values within rounding of zero.
std::string tick_text(double v, double step) {
  if (std::abs(v) < 1e-9 * step) v = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void include(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

// Step of 1, 2 or 5 x 10^k giving about `count` intervals over `span`.
double nice_step(double span, int count) {
  const double raw = span / count;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / decade;
  return decade * (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0);
}

// A data range for an axis: the option's when given, else the data's with 5 % padding.
void settle(Range& r, double option_min, double option_max, bool log) {
  if (option_min < option_max) {
    r.lo = option_min;
    r.hi = option_max;
    return;
  }
  if (r.empty()) {
    r.lo = log ? 1.0 : 0.0;
    r.hi = log ? 10.0 : 1.0;
    return;
  }
  if (log) {
    r.lo = std::pow(10.0, std::floor(std::log10(r.lo)));
    r.hi = std::pow(10.0, std::ceil(std::log10(r.hi)));
    if (r.hi <= r.lo) r.hi = r.lo * 10.0;
    return;
  }
  if (r.hi - r.lo < 1e-12 * std::max(1.0, std::abs(r.hi))) {
    const double pad = std::max(1e-3, 0.1 * std::abs(r.hi));
    r.lo -= pad;
    r.hi += pad;
    return;
  }
  const double pad = 0.05 * (r.hi - r.lo);
  r.lo -= pad;
  r.hi += pad;
}

// The plot area in pixels and the data ranges it shows, with the maps between them.
struct SvgFrame {
  Range xr, yr;
  bool log_x = false;
  double pw = 0.0, ph = 0.0;    ///< the plot area (inside the margins), px
  double lx0 = 0.0, lx1 = 0.0;  ///< the x range in axis units (decades on a log axis)
  /// Pixel coordinates inside the plot area (the inner <svg>, which clips).
  double px(double x) const { return ((log_x ? std::log10(x) : x) - lx0) / (lx1 - lx0) * pw; }
  double py(double y) const { return ph - (y - yr.lo) / (yr.hi - yr.lo) * ph; }
  double clamp_x(double p) const { return std::clamp(p, 2.0, pw - 2.0); }
  double clamp_y(double p) const { return std::clamp(p, 10.0, ph - 4.0); }
  /// A vertical line at this x cannot be drawn on a log axis.
  bool off_log_axis(double x) const { return log_x && !(x > 0.0); }
};

// The ranges of everything drawn (the options' where given), on a plot area of pw x ph.
SvgFrame svg_frame(const SvgPlotOptions& options, const std::vector<SvgSeries>& series,
                   const std::vector<SvgCell>& cells, const std::vector<SvgReferenceLine>& lines,
                   double pw, double ph) {
  SvgFrame f;
  f.log_x = options.log_x;
  f.pw = pw;
  f.ph = ph;
  for (const SvgSeries& s : series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i]) || f.off_log_axis(s.x[i])) continue;
      f.xr.include(s.x[i]);
      f.yr.include(s.y[i]);
    }
  }
  for (const SvgCell& c : cells) {
    f.xr.include(c.x0), f.xr.include(c.x1), f.yr.include(c.y0), f.yr.include(c.y1);
  }
  for (const SvgReferenceLine& l : lines) {
    if (l.vertical && !f.off_log_axis(l.value)) f.xr.include(l.value);
    if (!l.vertical) f.yr.include(l.value);
  }
  settle(f.xr, options.x_min, options.x_max, f.log_x);
  settle(f.yr, options.y_min, options.y_max, false);
  f.lx0 = f.log_x ? std::log10(f.xr.lo) : f.xr.lo;
  f.lx1 = f.log_x ? std::log10(f.xr.hi) : f.xr.hi;
  return f;
}

// The grid and tick labels (decades and their 2..9 lines on a log axis) and the axis labels.
void write_svg_axes(std::ostringstream& o, const SvgFrame& f, const SvgPlotOptions& options) {
  if (f.log_x) {
    for (int k = int(std::floor(f.lx0)); k <= int(std::ceil(f.lx1)); ++k) {
      for (int m = 1; m <= 9; ++m) {
        const double x = m * std::pow(10.0, k);
        if (x < f.xr.lo * (1 - 1e-9) || x > f.xr.hi * (1 + 1e-9)) continue;
        const double p = f.px(x);
        o << "<line x1=\"" << num(p) << "\" y1=\"0\" x2=\"" << num(p) << "\" y2=\"" << num(f.ph)
          << "\" stroke=\"" << (m == 1 ? "#cccccc" : "#eeeeee") << "\"/>\n";
        if (m == 1) {
          o << "<text x=\"" << num(p) << "\" y=\"" << num(f.ph + 14) << "\" text-anchor=\"middle\">"
            << tick_text(x, x) << "</text>\n";
        }
      }
    }
  } else {
    const double step = nice_step(f.xr.hi - f.xr.lo, 6);
    for (double x = std::ceil(f.xr.lo / step) * step; x <= f.xr.hi + 1e-9 * step; x += step) {
      const double p = f.px(x);
      o << "<line x1=\"" << num(p) << "\" y1=\"0\" x2=\"" << num(p) << "\" y2=\"" << num(f.ph)
        << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << num(p) << "\" y=\"" << num(f.ph + 14)
        << "\" text-anchor=\"middle\">" << tick_text(x, step) << "</text>\n";
    }
  }
  const double ystep = nice_step(f.yr.hi - f.yr.lo, 5);
  for (double y = std::ceil(f.yr.lo / ystep) * ystep; y <= f.yr.hi + 1e-9 * ystep; y += ystep) {
    const double p = f.py(y);
    o << "<line x1=\"0\" y1=\"" << num(p) << "\" x2=\"" << num(f.pw) << "\" y2=\"" << num(p)
      << "\" stroke=\"#e4e4e4\"/>\n<text x=\"-5\" y=\"" << num(p + 4) << "\" text-anchor=\"end\">"
      << tick_text(y, ystep) << "</text>\n";
  }
  o << "<text x=\"" << num(f.pw / 2) << "\" y=\"" << num(f.ph + 32) << "\" text-anchor=\"middle\">"
    << html_escape(options.x_label) << "</text>\n";
  o << "<text transform=\"translate(-46," << num(f.ph / 2)
    << ") rotate(-90)\" text-anchor=\"middle\">" << html_escape(options.y_label) << "</text>\n";
}

// The filled cells, the dashed segments and the dashed reference lines.
void write_svg_cells_and_lines(std::ostringstream& o, const SvgFrame& f,
                               const std::vector<SvgCell>& cells,
                               const std::vector<SvgSegment>& segments,
                               const std::vector<SvgReferenceLine>& lines) {
  for (const SvgCell& c : cells) {
    const double x0 = f.px(c.x0), x1 = f.px(c.x1), y0 = f.py(c.y0), y1 = f.py(c.y1);
    o << "<rect x=\"" << num(std::min(x0, x1)) << "\" y=\"" << num(std::min(y0, y1))
      << "\" width=\"" << num(std::abs(x1 - x0)) << "\" height=\"" << num(std::abs(y1 - y0))
      << "\" fill=\"" << c.fill << "\"><title>" << html_escape(c.tooltip) << "</title></rect>\n";
  }
  for (const SvgSegment& s : segments) {
    o << "<line x1=\"" << num(f.px(s.x0)) << "\" y1=\"" << num(f.py(s.y0)) << "\" x2=\""
      << num(f.px(s.x1)) << "\" y2=\"" << num(f.py(s.y1)) << "\" stroke=\"" << s.color
      << "\" stroke-dasharray=\"4 3\"/>\n";
  }
  for (const SvgReferenceLine& l : lines) {
    if (l.vertical && f.off_log_axis(l.value)) continue;
    if (l.vertical) {
      const double p = f.px(l.value);
      o << "<line x1=\"" << num(p) << "\" y1=\"0\" x2=\"" << num(p) << "\" y2=\"" << num(f.ph)
        << "\" stroke=\"" << l.color << "\" stroke-dasharray=\"6 3\"/>\n";
    } else {
      const double p = f.py(l.value);
      o << "<line x1=\"0\" y1=\"" << num(p) << "\" x2=\"" << num(f.pw) << "\" y2=\"" << num(p)
        << "\" stroke=\"" << l.color << "\" stroke-dasharray=\"6 3\"/>\n";
    }
  }
}

// A line series as one path; a non-finite point (or x <= 0 on a log axis) lifts the pen.
void write_svg_line(std::ostringstream& o, const SvgFrame& f, const SvgSeries& s) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  std::string path;
  bool pen_down = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || f.off_log_axis(s.x[i])) {
      pen_down = false;
      continue;
    }
    path += (pen_down ? " L" : " M") + num(f.px(s.x[i])) + ' ' + num(f.py(s.y[i]));
    pen_down = true;
  }
  o << "<path d=\"" << path << "\" fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"1.8\""
    << (s.mark == SvgMark::dashed_line ? " stroke-dasharray=\"5 3\"" : "") << "/>\n";
}

// A marker series: a circle or a cross at each finite point.
void write_svg_markers(std::ostringstream& o, const SvgFrame& f, const SvgSeries& s) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    const double cx = f.px(s.x[i]), cy = f.py(s.y[i]);
    if (s.mark == SvgMark::circle) {
      o << "<circle cx=\"" << num(cx) << "\" cy=\"" << num(cy) << "\" r=\"4.5\" fill=\"none\" "
        << "stroke=\"" << s.color << "\" stroke-width=\"1.8\"/>\n";
    } else {
      o << "<path d=\"M" << num(cx - 4.5) << ' ' << num(cy - 4.5) << " L" << num(cx + 4.5) << ' '
        << num(cy + 4.5) << " M" << num(cx - 4.5) << ' ' << num(cy + 4.5) << " L" << num(cx + 4.5)
        << ' ' << num(cy - 4.5) << "\" stroke=\"" << s.color << "\" stroke-width=\"2\"/>\n";
    }
  }
}

// Labels of the reference lines and segments, kept inside the area.
void write_svg_line_labels(std::ostringstream& o, const SvgFrame& f,
                           const std::vector<SvgReferenceLine>& lines,
                           const std::vector<SvgSegment>& segments) {
  int vertical_labels = 0;  // alternate rows, so that labels of close lines do not overlap
  for (const SvgReferenceLine& l : lines) {
    if (l.label.empty() || (l.vertical && f.off_log_axis(l.value))) continue;
    // A vertical line's label reads rightwards from it, or leftwards in the right third.
    const bool right_third = l.vertical && f.px(l.value) > 0.67 * f.pw;
    const double x = l.vertical ? f.clamp_x(f.px(l.value) + (right_third ? -3 : 3)) : f.pw - 4;
    const double y =
        l.vertical ? 12.0 + 13.0 * (vertical_labels++ % 2) : f.clamp_y(f.py(l.value) - 3);
    o << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" fill=\"" << l.color
      << "\" text-anchor=\"" << (l.vertical && !right_third ? "start" : "end") << "\">"
      << html_escape(l.label) << "</text>\n";
  }
  for (const SvgSegment& s : segments) {
    if (s.label.empty()) continue;
    o << "<text x=\"" << num(f.clamp_x(f.px(s.x1) + 2)) << "\" y=\"" << num(f.clamp_y(f.py(s.y1)))
      << "\" fill=\"" << s.color << "\">" << html_escape(s.label) << "</text>\n";
  }
}

// The legend under the x label, three entries per row: each labelled series' mark and label.
void write_svg_legend(std::ostringstream& o, const SvgFrame& f,
                      const std::vector<SvgSeries>& series) {
  int entry = 0;
  for (const SvgSeries& s : series) {
    if (s.label.empty()) continue;
    const double y = f.ph + 50.0 + 16.0 * (entry / 3);
    const double x = 180.0 * (entry % 3);
    ++entry;
    if (s.mark == SvgMark::circle) {
      o << "<circle cx=\"" << num(x + 9) << "\" cy=\"" << num(y - 3)
        << "\" r=\"4\" fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"1.8\"/>\n";
    } else if (s.mark == SvgMark::cross) {
      o << "<path d=\"M" << num(x + 5) << ' ' << num(y - 7) << " L" << num(x + 13) << ' '
        << num(y + 1) << " M" << num(x + 5) << ' ' << num(y + 1) << " L" << num(x + 13) << ' '
        << num(y - 7) << "\" stroke=\"" << s.color << "\" stroke-width=\"2\"/>\n";
    } else {
      o << "<line x1=\"" << num(x) << "\" y1=\"" << num(y - 3) << "\" x2=\"" << num(x + 18)
        << "\" y2=\"" << num(y - 3) << "\" stroke=\"" << s.color << "\" stroke-width=\"2\""
        << (s.mark == SvgMark::dashed_line ? " stroke-dasharray=\"5 3\"" : "") << "/>\n";
    }
    o << "<text x=\"" << num(x + 24) << "\" y=\"" << num(y + 1) << "\">" << html_escape(s.label)
      << "</text>\n";
  }
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

SvgPlot::SvgPlot(SvgPlotOptions options) : options_(std::move(options)) {}
void SvgPlot::add(SvgSeries series) { series_.push_back(std::move(series)); }
void SvgPlot::add(SvgReferenceLine line) { lines_.push_back(std::move(line)); }
void SvgPlot::add(SvgSegment segment) { segments_.push_back(std::move(segment)); }
void SvgPlot::add(SvgCell cell) { cells_.push_back(std::move(cell)); }

std::string SvgPlot::svg() const {
  int legend_entries = 0;
  for (const SvgSeries& s : series_) legend_entries += s.label.empty() ? 0 : 1;
  // The legend sits in rows of three under the x label, in room added to the height.
  const int legend_rows = (legend_entries + 2) / 3;
  const double W = options_.width_px, H = options_.height_px + 16.0 * legend_rows;
  const SvgFrame f = svg_frame(options_, series_, cells_, lines_, W - kLeft - kRight,
                               options_.height_px - kTop - kBottom);

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" role=\"img\" viewBox=\"0 0 " << W
    << ' ' << H << "\" width=\"" << W << "\" height=\"" << H << "\" aria-label=\""
    << html_escape(options_.title) << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<text x=\"" << num(W / 2)
    << "\" y=\"16\" text-anchor=\"middle\" font-size=\"13\" "
       "font-weight=\"bold\">"
    << html_escape(options_.title) << "</text>\n";
  o << "<g transform=\"translate(" << kLeft << ',' << kTop << ")\">\n";
  o << "<rect width=\"" << num(f.pw) << "\" height=\"" << num(f.ph)
    << "\" fill=\"#ffffff\" stroke=\"#444444\"/>\n";
  write_svg_axes(o, f, options_);
  // The data, clipped by the inner <svg>.
  o << "<svg width=\"" << num(f.pw) << "\" height=\"" << num(f.ph) << "\" overflow=\"hidden\">\n";
  write_svg_cells_and_lines(o, f, cells_, segments_, lines_);
  for (const SvgSeries& s : series_) {
    if (s.mark == SvgMark::line || s.mark == SvgMark::dashed_line) {
      write_svg_line(o, f, s);
    } else {
      write_svg_markers(o, f, s);
    }
  }
  write_svg_line_labels(o, f, lines_, segments_);
  o << "</svg>\n";
  write_svg_legend(o, f, series_);
  o << "</g>\n</svg>\n";
  return o.str();
}

}  // namespace morphfq

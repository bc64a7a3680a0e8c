#include "morphfq/io/problem.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <tuple>
#include <utility>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>
#include <Eigen/QR>

#include "core/number_text.hpp"
#include "morphfq/analysis/equivalent_system.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/fit/surface_basis.hpp"
#include "morphfq/io/embedded.hpp"
#include "morphfq/robust/uncertainty_spec.hpp"

namespace morphfq {
namespace {

namespace fs = std::filesystem;
using detail::format_number;
using detail::printable;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Largest problem file read, so a wrong path (a device, a huge log) fails fast.
constexpr std::uintmax_t kMaxProblemBytes = 4u * 1024u * 1024u;
/// Largest number of integration steps a simulation may ask for (duration / step).
constexpr double kMaxIntegrationSteps = 1.0e7;
constexpr double kMaxSpeed_m_s = 300.0;
constexpr double kMaxAltitude_m = 11000.0;  ///< top of the ISA troposphere

// ---------------------------------------------------------------------------------------
// Message helpers.

/// "<source>:<line>: " (1-based line), or "<source>: " when the position is unknown.
std::string location(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return source + ": ";
  return source + ":" + std::to_string(mark.line + 1) + ": ";
}

/// What a node holds, for "(got ...)": a plain scalar as written, a quoted one in quotes.
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Sequence: {
      // A short list of scalars as written, e.g. [80, 40]; anything else by its kind.
      constexpr std::size_t kMaxShownItems = 4;
      if (node.size() > kMaxShownItems) return "a list";
      std::string items;
      for (const YAML::Node& item : node) {
        if (!item.IsScalar()) return "a list";
        items += (items.empty() ? "" : ", ") + printable(item.Scalar());
      }
      return "[" + items + "]";
    }
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: break;
  }
  const std::string text = printable(node.Scalar());
  return node.Tag() == "!" ? "'" + text + "'" : text;
}

// ---------------------------------------------------------------------------------------
// Ranges of numbers.

/// An interval of the real line; an infinite end is unbounded.
struct Range {
  double lower = -kInf;
  double upper = kInf;
  bool lower_open = false;
  bool upper_open = false;

  bool contains(double value) const {
    const bool above = lower_open ? value > lower : value >= lower;
    const bool below = upper_open ? value < upper : value <= upper;
    return above && below;
  }

  std::string rule() const {
    if (lower == -kInf && upper == kInf) return "must be finite";
    if (upper == kInf)
      return std::string("must be ") + (lower_open ? "> " : ">= ") + format_number(lower);
    if (lower == -kInf)
      return std::string("must be ") + (upper_open ? "< " : "<= ") + format_number(upper);
    return std::string("must be in ") + (lower_open ? "(" : "[") + format_number(lower) + ", " +
           format_number(upper) + (upper_open ? ")" : "]");
  }
};

constexpr Range kAnyFinite{};
constexpr Range kPositive{0.0, kInf, true, false};
constexpr Range kNonNegative{0.0, kInf, false, false};
constexpr Range kUnit{0.0, 1.0, false, false};
constexpr Range kSpeedRange{0.0, kMaxSpeed_m_s, true, false};
constexpr Range kAltitudeRange{0.0, kMaxAltitude_m, false, false};

// ---------------------------------------------------------------------------------------
// Scalars.

/// YAML's spellings of NaN and infinity (plain "nan" and "inf" are parsed as numbers).
bool is_yaml_special_float(std::string_view text) {
  static constexpr std::array<std::string_view, 12> kSpecial = {".nan",  ".NaN",  ".NAN",  ".inf",
                                                                ".Inf",  ".INF",  "+.inf", "+.Inf",
                                                                "+.INF", "-.inf", "-.Inf", "-.INF"};
  for (const auto special : kSpecial) {
    if (text == special) return true;
  }
  return false;
}

/// A value in the file: its node, the key path that names it and where it is.
struct Field {
  YAML::Node node;
  std::string path;
  YAML::Mark mark;
  const std::string* source = nullptr;

  [[noreturn]] void fail(const std::string& rule) const {
    throw InputError(location(*source, mark) + path + ": " + rule + " (got " + describe(node) +
                     ")");
  }
  [[noreturn]] void fail_without_value(const std::string& rule) const {
    throw InputError(location(*source, mark) + path + ": " + rule);
  }

  /// The scalar text of a plain (unquoted) scalar, else a wrong-type error naming `what`.
  const std::string& plain_scalar(const std::string& what) const {
    if (!node.IsScalar()) fail("must be " + what);
    if (node.Tag() == "!") fail("must be " + what + ", not a quoted string");
    return node.Scalar();
  }
};

double read_number(const Field& field, const Range& range) {
  const std::string& text = field.plain_scalar("a number");
  if (is_yaml_special_float(text)) field.fail("must be a finite number");
  const auto value = detail::parse_number(text);
  if (!value) field.fail("must be a number");
  if (!std::isfinite(*value)) field.fail("must be a finite number");
  if (!range.contains(*value)) field.fail(range.rule());
  return *value;
}

long long read_integer(const Field& field, long long lower, long long upper) {
  const std::string& text = field.plain_scalar("an integer");
  std::string_view digits = text;
  if (digits.starts_with('+')) digits.remove_prefix(1);
  long long value = 0;
  const char* last = digits.data() + digits.size();
  const auto [end, error] = std::from_chars(digits.data(), last, value);
  if (digits.empty() || end != last || error != std::errc{} || digits.front() == '+') {
    field.fail("must be an integer");
  }
  if (value < lower || value > upper) {
    field.fail("must be an integer in [" + std::to_string(lower) + ", " + std::to_string(upper) +
               "]");
  }
  return value;
}

bool read_bool(const Field& field) {
  const std::string& text = field.plain_scalar("true or false");
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  field.fail("must be true or false");
}

std::string read_string(const Field& field) {
  if (!field.node.IsScalar()) field.fail("must be a string");
  return field.node.Scalar();
}

template <class Enum, std::size_t N>
Enum read_enum(const Field& field, const EnumNames<Enum, N>& names) {
  if (!field.node.IsScalar()) field.fail("must be one of " + names.valid_names());
  if (const auto value = names.find(field.node.Scalar())) return *value;
  field.fail("must be one of " + names.valid_names());
}

/// The items of a list, each as a Field named path[i].
std::vector<Field> read_list(const Field& field) {
  if (!field.node.IsSequence()) field.fail("must be a list");
  std::vector<Field> items;
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    const YAML::Node item = field.node[i];
    items.push_back({item, field.path + "[" + std::to_string(i) + "]",
                     item.Mark().is_null() ? field.mark : item.Mark(), field.source});
  }
  return items;
}

/// A list [lower, upper] of two numbers within `range`, lower <= upper.
std::pair<double, double> read_interval(const Field& field, const Range& range) {
  const auto items = field.node.IsSequence() ? read_list(field) : std::vector<Field>{};
  if (items.size() != 2) field.fail("must be a list [lower, upper] of two numbers");
  const double lower = read_number(items[0], range);
  const double upper = read_number(items[1], range);
  if (lower > upper) field.fail("lower end must not exceed the upper end");
  return {lower, upper};
}

// ---------------------------------------------------------------------------------------
// Mappings.

/// One mapping of the file (the top level or a section), its keys checked against a list.
class Section {
 public:
  /// `field` must hold a mapping with unique plain keys, each among `allowed`.
  Section(const Field& field, std::initializer_list<std::string_view> allowed)
      : Section(field, std::vector<std::string_view>(allowed)) {}
  Section(const Field& field, const std::vector<std::string_view>& allowed)
      : path_(field.path), mark_(field.mark), source_(field.source) {
    if (!field.node.IsMap()) field.fail("must be a mapping of keys");
    for (auto it = field.node.begin(); it != field.node.end(); ++it) {
      const YAML::Node key = it->first;
      const YAML::Mark key_mark = key.Mark().is_null() ? mark_ : key.Mark();
      if (!key.IsScalar()) {
        throw InputError(location(*source_, key_mark) + (path_.empty() ? "" : path_ + ": ") +
                         "keys must be plain names (got " + describe(key) + ")");
      }
      const std::string& name = key.Scalar();
      bool known = false;
      for (const auto candidate : allowed) known = known || name == candidate;
      if (!known) {
        std::string names;
        for (const auto candidate : allowed) {
          names += (names.empty() ? "" : ", ") + std::string(candidate);
        }
        throw InputError(location(*source_, key_mark) + "unknown key '" + key_path(name) +
                         "' (allowed keys: " + names + ")");
      }
      for (const Field& seen : entries_) {
        if (seen.path == key_path(name)) {
          throw InputError(location(*source_, key_mark) + "duplicate key '" + key_path(name) +
                           "' (first given on line " + std::to_string(seen.mark.line + 1) + ")");
        }
      }
      entries_.push_back({it->second, key_path(name), key_mark, source_});
    }
  }

  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  std::optional<Field> find(std::string_view key) const {
    const std::string path = key_path(key);
    for (const Field& entry : entries_) {
      if (entry.path == path) return entry;
    }
    return std::nullopt;
  }

  Field required(std::string_view key) const {
    if (auto entry = find(key)) return *entry;
    throw InputError(location(*source_, mark_) + key_path(key) + ": missing required key");
  }

  Field required_section(std::string_view key) const {
    if (auto entry = find(key)) return *entry;
    throw InputError(location(*source_, mark_) + key_path(key) + ": missing required section");
  }

  /// Keys the section allows in general but not with `reason` (e.g. another model).
  void forbid(std::initializer_list<std::string_view> keys, const std::string& reason) const {
    for (const auto key : keys) {
      if (const auto entry = find(key)) entry->fail_without_value("not allowed " + reason);
    }
  }

  /// Sets `out` = scale * value if the key is present; returns whether it was.
  bool number(std::string_view key, double& out, const Range& range, double scale = 1.0) const {
    const auto entry = find(key);
    if (entry) out = scale * read_number(*entry, range);
    return entry.has_value();
  }

  void required_number(std::string_view key, double& out, const Range& range,
                       double scale = 1.0) const {
    out = scale * read_number(required(key), range);
  }

  void boolean(std::string_view key, bool& out) const {
    if (const auto entry = find(key)) out = read_bool(*entry);
  }

  template <class Enum, std::size_t N>
  void enumeration(std::string_view key, Enum& out, const EnumNames<Enum, N>& names) const {
    if (const auto entry = find(key)) out = read_enum(*entry, names);
  }

  /// The sub-section under `key`, with its own allowed keys; nullopt if absent.
  std::optional<Section> section(std::string_view key,
                                 std::initializer_list<std::string_view> allowed) const {
    if (const auto entry = find(key)) return Section(*entry, allowed);
    return std::nullopt;
  }
  std::optional<Section> section(std::string_view key,
                                 const std::vector<std::string_view>& allowed) const {
    if (const auto entry = find(key)) return Section(*entry, allowed);
    return std::nullopt;
  }

 private:
  std::string path_;
  YAML::Mark mark_;
  const std::string* source_;
  std::vector<Field> entries_;
};

// ---------------------------------------------------------------------------------------
// Files.

/// The whole of a regular file, or an InputError naming it and what is wrong.
std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  const std::string prefix = path + ": cannot read the " + what + ": ";
  if (error || !fs::exists(status)) {
    throw InputError(prefix + (error ? error.message() : std::string("no such file")));
  }
  if (fs::is_directory(status)) throw InputError(prefix + "it is a directory, not a file");
  if (!fs::is_regular_file(status)) throw InputError(prefix + "not a regular file");
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) throw InputError(prefix + error.message());
  if (size > kMaxProblemBytes) {
    throw InputError(prefix + "larger than " + std::to_string(kMaxProblemBytes) + " bytes");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file.is_open()) throw InputError(prefix + "cannot open the file");
  std::ostringstream text;
  if (size > 0) text << file.rdbuf();
  if (file.bad() || text.fail()) throw InputError(prefix + "read failed");
  return text.str();
}

// ---------------------------------------------------------------------------------------
// Sections.

void read_aircraft(const Section& top, AircraftSpec& aircraft) {
  const Section s(top.required_section("aircraft"),
                  {"mass_kg", "wing_area_m2", "chord_m", "span_m", "inertia_yy_kg_m2"});
  s.required_number("mass_kg", aircraft.mass_kg, kPositive);
  s.required_number("wing_area_m2", aircraft.wing_area_m2, kPositive);
  s.required_number("chord_m", aircraft.chord_m, kPositive);
  s.required_number("span_m", aircraft.span_m, kPositive);
  s.required_number("inertia_yy_kg_m2", aircraft.inertia_yy_kg_m2, kPositive);
}

/// Reads aerodynamics.fit; returns the weights entry, to be checked against the table.
std::optional<Field> read_fit(const Section& aero, SurfaceFitOptions& fit) {
  const auto s = aero.section("fit", {"basis", "loss", "loss_scale", "weights"});
  if (!s) return std::nullopt;
  s->enumeration("basis", fit.basis, kSurfaceBasisNames);
  s->enumeration("loss", fit.loss, kRobustLossNames);
  s->number("loss_scale", fit.loss_scale, kPositive);
  const auto weights = s->find("weights");
  if (weights) {
    for (const Field& item : read_list(*weights)) {
      fit.weights.push_back(read_number(item, kPositive));
    }
  }
  return weights;
}

void read_fixed_coefficients(const Section& aero, FixedAeroCoefficients& c) {
  const Section s(aero.required("coefficients"),
                  {"CL0", "CL_alpha", "CD0", "CD_alpha", "CD_alpha2", "Cm0", "Cm_alpha"});
  s.required_number("CL0", c.CL0, kAnyFinite);
  s.required_number("CL_alpha", c.CL_alpha, kAnyFinite);
  s.required_number("CD0", c.CD0, kAnyFinite);
  s.required_number("CD_alpha", c.CD_alpha, kAnyFinite);
  s.required_number("CD_alpha2", c.CD_alpha2, kAnyFinite);
  s.required_number("Cm0", c.Cm0, kAnyFinite);
  s.required_number("Cm_alpha", c.Cm_alpha, kAnyFinite);
}

/// The table named by `aerodynamics.table`: a file relative to `base_dir`, or an embedded file.
/// Table errors are prefixed with the problem file's position of the key.
AeroTable load_table(const Field& entry, const std::string& table_file, const std::string& base_dir,
                     AngleUnit unit) {
  if (base_dir.empty() && !embedded_file(table_file)) {
    entry.fail("no embedded table of this name");
  }
  try {
    if (base_dir.empty()) {
      return parse_aero_table(*embedded_file(table_file), "<embedded>/" + table_file, unit);
    }
    const fs::path path = fs::path(table_file).is_absolute()
                              ? fs::path(table_file)
                              : (fs::path(base_dir) / table_file).lexically_normal();
    return load_aero_table(path.string(), unit);
  } catch (const InputError& error) {
    entry.fail_without_value(error.what());
  }
}

/// The fit must be determined by the table: at least as many states as terms, full rank.
void check_table_fits(const Field& entry, const AeroTable& table, const SurfaceFitOptions& fit) {
  const int terms = basis_term_count(fit.basis);
  const int states = static_cast<int>(table.rows.size());  // distinct: duplicates are rejected
  if (states < terms) {
    entry.fail_without_value("the table " + table.source + " has " + std::to_string(states) +
                             " distinct morphing states but fit basis " + to_string(fit.basis) +
                             " has " + std::to_string(terms) +
                             " terms (fewer distinct states than basis terms: use a smaller "
                             "aerodynamics.fit.basis or more states)");
  }
  Eigen::MatrixXd design(states, terms);
  for (int i = 0; i < states; ++i) {
    design.row(i) = basis_row(fit.basis, table.rows[static_cast<std::size_t>(i)].lambda,
                              table.rows[static_cast<std::size_t>(i)].rho)
                        .transpose();
  }
  const Eigen::Index rank = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(design).rank();
  if (rank < terms) {
    entry.fail_without_value("the morphing states of the table " + table.source +
                             " do not determine a " + to_string(fit.basis) +
                             " surface: design matrix rank " + std::to_string(rank) + " < " +
                             std::to_string(terms) + " terms (the states lie on a curve)");
  }
}

void read_aerodynamics(const Section& top, const std::string& base_dir, AerodynamicsSpec& aero) {
  const Section s(
      top.required_section("aerodynamics"),
      {"model", "table", "table_angle_unit", "fit", "coefficients", "alpha_limit_deg", "cl_max"});
  aero.model = read_enum(s.required("model"), kAeroModelKindNames);
  s.number("alpha_limit_deg", aero.alpha_limit_rad, Range{0.0, 30.0, true, false}, kRadPerDeg);
  s.number("cl_max", aero.cl_max, kPositive);
  if (aero.model == AeroModelKind::fixed) {
    s.forbid({"table", "table_angle_unit", "fit"}, "with model 'fixed'");
    read_fixed_coefficients(s, aero.fixed);
    return;
  }
  s.forbid({"coefficients"}, "with model 'table'");
  const Field table_entry = s.required("table");
  aero.table_file = read_string(table_entry);
  if (aero.table_file.empty()) table_entry.fail("must name a table file");
  AngleUnit unit = AngleUnit::deg;
  s.enumeration("table_angle_unit", unit, kAngleUnitNames);
  const auto weights = read_fit(s, aero.fit);
  aero.table = load_table(table_entry, aero.table_file, base_dir, unit);
  check_table_fits(table_entry, aero.table, aero.fit);
  if (weights && aero.fit.weights.size() != aero.table.rows.size()) {
    weights->fail_without_value(
        "needs one weight per table row: " + std::to_string(aero.table.rows.size()) +
        " rows (got " + std::to_string(aero.fit.weights.size()) + " weights)");
  }
}

void read_derivatives(const Section& top, RateDerivatives& d) {
  const auto s =
      top.section("derivatives", {"CLq", "CLalpha_dot", "Cmq", "Cmalpha_dot", "CLde", "Cmde"});
  if (!s) return;
  s->number("CLq", d.CLq, kAnyFinite);
  s->number("CLalpha_dot", d.CLalpha_dot, kAnyFinite);
  s->number("Cmq", d.Cmq, kAnyFinite);
  s->number("Cmalpha_dot", d.Cmalpha_dot, kAnyFinite);
  s->number("CLde", d.CLde, kAnyFinite);
  s->number("Cmde", d.Cmde, kAnyFinite);
}

void read_propulsion(const Section& top, PropulsionSpec& p) {
  const auto s = top.section("propulsion", {"model", "max_thrust_N", "max_power_W", "efficiency",
                                            "thrust_angle_deg", "thrust_offset_m"});
  if (!s) return;
  s->enumeration("model", p.kind, kPropulsionKindNames);
  if (p.kind == PropulsionKind::fixed_thrust) {
    s->forbid({"max_power_W", "efficiency"}, "with model 'fixed_thrust'");
    s->number("max_thrust_N", p.max_thrust_N, kPositive);
  } else {
    s->forbid({"max_thrust_N"}, "with model 'constant_power'");
    s->number("max_power_W", p.max_power_W, kPositive);
    s->number("efficiency", p.efficiency, Range{0.0, 1.0, true, false});
  }
  s->number("thrust_angle_deg", p.thrust_angle_rad, Range{-30.0, 30.0}, kRadPerDeg);
  s->number("thrust_offset_m", p.thrust_offset_m, kAnyFinite);
}

void read_flight_condition(const Section& top, FlightCondition& fc) {
  const Section s(top.required_section("flight_condition"),
                  {"speed_m_s", "altitude_m", "flight_path_deg", "lambda", "rho", "density_kg_m3"});
  s.required_number("speed_m_s", fc.speed_m_s, kSpeedRange);
  s.required_number("altitude_m", fc.altitude_m, kAltitudeRange);
  s.number("flight_path_deg", fc.flight_path_rad, Range{-30.0, 30.0}, kRadPerDeg);
  s.number("lambda", fc.lambda, kUnit);
  s.number("rho", fc.rho, kUnit);
  double density = 0.0;
  if (s.number("density_kg_m3", density, kPositive)) fc.density_kg_m3 = density;
}

void read_elevator(const Section& top, ElevatorLimits& e) {
  const auto s = top.section("elevator", {"limit_deg", "rate_limit_deg_s"});
  if (!s) return;
  s->number("limit_deg", e.position_limit_rad, Range{0.0, 60.0, true, false}, kRadPerDeg);
  s->number("rate_limit_deg_s", e.rate_limit_rad_s, kPositive, kRadPerDeg);
}

void read_requirements(const Section& top, RequirementsSpec& r) {
  const auto s = top.section(
      "requirements", {"category", "class", "command_response", "closed_loop_poles", "bandwidth",
                       "equivalent_system", "equivalent_system_band_rad_s",
                       "sampled_loop_tolerance", "throttle_reserve", "elevator_reserve_deg"});
  if (!s) return;
  s->enumeration("category", r.category, kFlightCategoryNames);
  s->enumeration("class", r.aircraft_class, kAircraftClassNames);
  s->boolean("bandwidth", r.bandwidth);
  s->boolean("equivalent_system", r.equivalent_system);
  double sampled_loop_tolerance = 0.0;
  if (s->number("sampled_loop_tolerance", sampled_loop_tolerance, Range{0.0, 1.0, true, true})) {
    r.sampled_loop_tolerance = sampled_loop_tolerance;
  }
  double throttle_reserve = 0.0;
  if (s->number("throttle_reserve", throttle_reserve, Range{0.0, 0.5, true, true})) {
    r.throttle_reserve = throttle_reserve;
  }
  double elevator_reserve = 0.0;
  if (s->number("elevator_reserve_deg", elevator_reserve, Range{0.0, 60.0, true, true},
                kRadPerDeg)) {
    r.elevator_reserve_rad = elevator_reserve;
  }
  if (const auto entry = s->find("equivalent_system_band_rad_s")) {
    std::tie(r.equivalent_system_band_lower_rad_s, r.equivalent_system_band_upper_rad_s) =
        read_interval(*entry, Range{0.0, 1e4, true, false});
    if (!(r.equivalent_system_band_lower_rad_s < r.equivalent_system_band_upper_rad_s)) {
      entry->fail("lower end must be below the upper end");
    }
  }
  if (const auto p = s->section("closed_loop_poles",
                                {"min_zeta", "theta_share_limit", "max_time_constant_s"})) {
    ClosedLoopPoleRequirement& c = r.closed_loop_poles;
    c.required = true;
    p->number("min_zeta", c.min_zeta, kUnit);
    p->number("theta_share_limit", c.theta_share_limit, Range{0.0, 1.0, false, true});
    p->number("max_time_constant_s", c.max_time_constant_s, kPositive);
  }
  const auto c = s->section("command_response", {"settling_time_s", "overshoot_pct", "rise_time_s",
                                                 "steady_state_error_pct", "settling_band_pct"});
  if (!c) return;
  CommandResponseRequirement& q = r.command_response;
  const auto optional_limit = [&](std::string_view key, std::optional<double>& limit) {
    double value = 0.0;
    if (c->number(key, value, kNonNegative)) limit = value;
  };
  optional_limit("settling_time_s", q.settling_time_s);
  optional_limit("overshoot_pct", q.overshoot_pct);
  optional_limit("rise_time_s", q.rise_time_s);
  optional_limit("steady_state_error_pct", q.steady_state_error_pct);
  c->number("settling_band_pct", q.settling_band_pct, Range{0.0, 50.0, true, true});
}

void read_controller(const Section& top, ControllerSpec& c) {
  const auto s = top.section(
      "controller", {"structure", "auto_throttle", "actuator_time_constant_s", "gains", "bounds"});
  if (!s) return;
  s->enumeration("structure", c.structure, kControllerStructureNames);
  s->boolean("auto_throttle", c.auto_throttle);
  s->number("actuator_time_constant_s", c.actuator_time_constant_s, Range{0.0, 1.0});
  std::vector<std::string_view> gain_keys;
  for (const GainInfo& g : kGainTable) gain_keys.push_back(g.name);
  const auto gains = s->section("gains", gain_keys);
  const auto bounds = s->section("bounds", gain_keys);
  for (const GainInfo& g : kGainTable) {
    const Range range{g.range_lower, g.range_upper};
    if (gains) gains->number(g.name, c.gains.*(g.gain), range);
    if (bounds) {
      if (const auto entry = bounds->find(g.name)) {
        const auto [lower, upper] = read_interval(*entry, range);
        c.*(g.bounds) = GainBounds{lower, upper};
      }
    }
  }
  for (const GainInfo& g : kGainTable) {
    const double gain = c.gains.*(g.gain);
    const GainBounds& b = c.*(g.bounds);
    if (gain >= b.lower && gain <= b.upper) continue;
    const std::string rule = "initial gain must lie inside controller.bounds." +
                             std::string(g.name) + " [" + format_number(b.lower) + ", " +
                             format_number(b.upper) + "]";
    const std::string path = s->key_path("gains") + "." + std::string(g.name);
    std::optional<Field> where = gains ? gains->find(g.name) : std::nullopt;
    if (!where && bounds) where = bounds->find(g.name);
    if (!where) where = s->find(gains ? "gains" : "bounds");
    throw InputError(location(*where->source, where->mark) + path + ": " + rule + " (got " +
                     format_number(gain) + ")");
  }
}

void read_robust_design(const Section& design, RobustDesignSpec& r);

void read_design(const Section& top, DesignSpec& d, RobustDesignSpec& robust) {
  const auto s =
      top.section("design", {"objective", "algorithm", "local", "max_evaluations", "time_limit_s",
                             "seed", "required_margin", "min_decay_rate_1_s",
                             "require_loop_margins", "min_gain_margin_db", "min_phase_margin_deg",
                             "fix_morphing", "fix_gains", "lambda_bounds", "rho_bounds", "robust"});
  if (!s) return;
  s->enumeration("objective", d.objective, kDesignObjectiveNames);
  for (const auto& [key, out] : {std::pair{"algorithm", &d.algorithm}, {"local", &d.local}}) {
    if (const auto entry = s->find(key)) {
      *out = read_string(*entry);
      if (out->empty()) entry->fail("must name an NLopt algorithm");
    }
  }
  if (const auto entry = s->find("max_evaluations")) {
    d.max_evaluations = static_cast<int>(read_integer(*entry, 1, std::numeric_limits<int>::max()));
  }
  s->number("time_limit_s", d.time_limit_s, kPositive);
  if (const auto entry = s->find("seed")) {
    d.seed = static_cast<unsigned>(read_integer(*entry, 0, std::numeric_limits<unsigned>::max()));
  }
  s->number("required_margin", d.required_margin, kAnyFinite);
  s->number("min_decay_rate_1_s", d.min_decay_rate_1_s, kNonNegative);
  s->boolean("require_loop_margins", d.require_loop_margins);
  s->number("min_gain_margin_db", d.min_gain_margin_db, kNonNegative);
  s->number("min_phase_margin_deg", d.min_phase_margin_deg, Range{0.0, 180.0, false, true});
  s->boolean("fix_morphing", d.fix_morphing);
  s->boolean("fix_gains", d.fix_gains);
  if (d.fix_morphing && d.fix_gains) {
    s->required("fix_gains")
        .fail_without_value(
            "cannot be true together with design.fix_morphing (nothing is left to design)");
  }
  if (const auto entry = s->find("lambda_bounds")) {
    std::tie(d.lambda_lower, d.lambda_upper) = read_interval(*entry, kUnit);
  }
  if (const auto entry = s->find("rho_bounds")) {
    std::tie(d.rho_lower, d.rho_upper) = read_interval(*entry, kUnit);
  }
  read_robust_design(*s, robust);
}

void read_simulation(const Section& top, SimulationSpec& sim) {
  const auto s =
      top.section("simulation", {"duration_s", "sample_time_s", "integration_step_s", "scenario",
                                 "alpha_disturbance_deg", "pitch_step_deg", "doublet_amplitude_deg",
                                 "doublet_half_period_s", "gust_speed_m_s", "gust_duration_s"});
  if (!s) return;
  s->number("duration_s", sim.duration_s, Range{0.0, 3600.0, true, false});
  s->number("sample_time_s", sim.sample_time_s, Range{0.0, 1.0, true, false});
  s->number("integration_step_s", sim.integration_step_s, kPositive);
  if (sim.integration_step_s > sim.sample_time_s) {
    const auto entry = s->find("integration_step_s");
    const Field& where = entry ? *entry : s->required("sample_time_s");
    throw InputError(location(*where.source, where.mark) + s->key_path("integration_step_s") +
                     ": must be <= simulation.sample_time_s (" + format_number(sim.sample_time_s) +
                     ") (got " + format_number(sim.integration_step_s) + ")");
  }
  if (sim.duration_s / sim.integration_step_s > kMaxIntegrationSteps) {
    const auto entry = s->find("integration_step_s");
    const Field& where = entry ? *entry : s->required("duration_s");
    throw InputError(
        location(*where.source, where.mark) + s->key_path("integration_step_s") +
        ": duration_s / integration_step_s must be <= " + format_number(kMaxIntegrationSteps) +
        " steps (got " + format_number(sim.duration_s / sim.integration_step_s) + ")");
  }
  s->enumeration("scenario", sim.scenario, kScenarioNames);
  const Range angle{-30.0, 30.0};
  s->number("alpha_disturbance_deg", sim.alpha_disturbance_rad, angle, kRadPerDeg);
  s->number("pitch_step_deg", sim.pitch_step_rad, angle, kRadPerDeg);
  s->number("doublet_amplitude_deg", sim.doublet_amplitude_rad, angle, kRadPerDeg);
  s->number("doublet_half_period_s", sim.doublet_half_period_s, kPositive);
  s->number("gust_speed_m_s", sim.gust_speed_m_s, Range{-50.0, 50.0});
  s->number("gust_duration_s", sim.gust_duration_s, kPositive);
}

void read_envelope(const Section& top, EnvelopeSpec& env) {
  const auto s =
      top.section("envelope", {"speed_range_m_s", "altitude_range_m", "grid", "smoothness_weight",
                               "morphing_rate_limit_1_s", "approach_speed_m_s", "approach_category",
                               "schedule", "margin_reserve"});
  if (!s) return;
  if (const auto entry = s->find("speed_range_m_s")) {
    std::tie(env.speed_min_m_s, env.speed_max_m_s) = read_interval(*entry, kSpeedRange);
  }
  if (const auto entry = s->find("altitude_range_m")) {
    std::tie(env.altitude_min_m, env.altitude_max_m) = read_interval(*entry, kAltitudeRange);
  }
  if (const auto entry = s->find("grid")) {
    const auto items = entry->node.IsSequence() ? read_list(*entry) : std::vector<Field>{};
    if (items.size() != 2) entry->fail("must be a list [speed_points, altitude_points]");
    env.speed_points = static_cast<int>(read_integer(items[0], 1, 101));
    env.altitude_points = static_cast<int>(read_integer(items[1], 1, 101));
  }
  s->number("smoothness_weight", env.smoothness_weight, kNonNegative);
  s->number("morphing_rate_limit_1_s", env.morphing_rate_limit_1_s, kPositive);
  double approach_speed = 0.0;
  if (s->number("approach_speed_m_s", approach_speed, kSpeedRange)) {
    env.approach_speed_m_s = approach_speed;
  }
  s->enumeration("approach_category", env.approach_category, kFlightCategoryNames);
  s->enumeration("schedule", env.schedule, kScheduleFormNames);
  s->number("margin_reserve", env.margin_reserve, kUnit);
}

// ---------------------------------------------------------------------------------------
// Uncertainty (robust/) and design.robust.

void read_uncertainty(const Section& top, const AerodynamicsSpec& aero, UncertaintySpec& u) {
  const auto s =
      top.section("uncertainty", {"fit_covariance", "fit_scale", "parameters", "samples", "seed"});
  if (!s) return;
  if (const auto entry = s->find("fit_covariance")) {
    u.fit_covariance = read_bool(*entry);
    const int states = static_cast<int>(aero.table.rows.size());
    if (*u.fit_covariance && aero.model == AeroModelKind::fixed) {
      entry->fail_without_value(
          "needs a fitted table (aerodynamics.model 'table'); the fixed "
          "coefficients have no covariance");
    }
    if (*u.fit_covariance && states <= basis_term_count(aero.fit.basis)) {
      entry->fail_without_value(
          "the fit has no degrees of freedom (" + std::to_string(states) +
          " morphing states, basis " + to_string(aero.fit.basis) + " with " +
          std::to_string(basis_term_count(aero.fit.basis)) +
          " terms), so it has no covariance: use a smaller aerodynamics.fit.basis or set "
          "fit_covariance: false");
    }
  }
  s->number("fit_scale", u.fit_scale, kNonNegative);
  if (const auto entry = s->find("samples")) {
    u.samples = static_cast<int>(read_integer(*entry, 1, 10000000));
  }
  if (const auto entry = s->find("seed")) {
    u.seed = static_cast<unsigned>(read_integer(*entry, 0, std::numeric_limits<unsigned>::max()));
  }
  const auto parameters = s->section(
      "parameters",
      {"CLq", "CLalpha_dot", "Cmq", "Cmalpha_dot", "CLde", "Cmde", "mass", "inertia_yy", "thrust"});
  if (!parameters) return;
  for (int i = 0; i < kUncertainQuantityCount; ++i) {
    const auto p = parameters->section(kUncertainQuantityNames[static_cast<std::size_t>(i)],
                                       {"bound", "distribution"});
    if (!p) continue;
    RelativeUncertainty& q = u.quantities[static_cast<std::size_t>(i)];
    p->required_number("bound", q.bound, Range{0.0, 1.0, false, true});
    p->enumeration("distribution", q.distribution, kDistributionNames);
  }
}

void read_robust_design(const Section& design, RobustDesignSpec& r) {
  const auto s = design.section("robust", {"scenarios", "count", "k"});
  if (!s) return;
  s->enumeration("scenarios", r.scenarios, kScenarioSetNames);
  if (const auto entry = s->find("count"))
    r.count = static_cast<int>(read_integer(*entry, 1, 100000));
  s->number("k", r.k, Range{0.0, 10.0, true, false});
}

/// Ignores every parse event: used only to find where documents start.
class DocumentStarts : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { last_start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  YAML::Mark last_start = YAML::Mark::null_mark();
};

/// Where a second YAML document starts, if the text has one. Asks the parser for exactly
/// two documents: YAML::LoadAll loops forever on a document that starts with ',' in
/// yaml-cpp 0.7 (jbeder/yaml-cpp#1040, fixed upstream by #1319).
std::optional<YAML::Mark> second_document_start(const std::string& yaml_text) {
  std::istringstream input(yaml_text);
  YAML::Parser parser(input);
  DocumentStarts starts;
  if (!parser.HandleNextDocument(starts)) return std::nullopt;
  if (!parser.HandleNextDocument(starts)) return std::nullopt;
  return starts.last_start;
}

/// Whether the text has anything but blanks, comments and document markers.
bool has_content(std::string_view text) {
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t newline = std::min(text.find('\n', start), text.size());
    std::string_view line = text.substr(start, newline - start);
    start = newline + 1;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) continue;
    line.remove_prefix(first);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r')) {
      line.remove_suffix(1);
    }
    if (line.front() == '#' || line == "---" || line == "...") continue;
    return true;
  }
  return false;
}

Problem parse_document(const YAML::Node& root, const std::string& source,
                       const std::string& base_dir) {
  const Field top_field{root, "", root.Mark().is_null() ? YAML::Mark() : root.Mark(), &source};
  if (!root.IsMap()) {
    throw InputError(location(source, top_field.mark) +
                     "the file must be a mapping of sections (aircraft, aerodynamics, "
                     "flight_condition, ...) (got " +
                     describe(root) + ")");
  }
  const Section top(
      top_field, {"name", "description", "expect", "expect_min_margin", "aircraft", "aerodynamics",
                  "derivatives", "propulsion", "flight_condition", "elevator", "requirements",
                  "controller", "design", "simulation", "envelope", "uncertainty"});
  Problem problem;
  problem.source = source;
  problem.name = fs::path(source).stem().string();
  if (const auto entry = top.find("name")) problem.name = read_string(*entry);
  if (const auto entry = top.find("description")) problem.description = read_string(*entry);
  if (const auto entry = top.find("expect")) problem.expect = read_enum(*entry, kExpectationNames);
  top.number("expect_min_margin", problem.expect_min_margin, kAnyFinite);
  read_aircraft(top, problem.aircraft);
  read_aerodynamics(top, base_dir, problem.aerodynamics);
  read_derivatives(top, problem.derivatives);
  read_propulsion(top, problem.propulsion);
  read_flight_condition(top, problem.flight_condition);
  read_elevator(top, problem.elevator);
  read_requirements(top, problem.requirements);
  read_controller(top, problem.controller);
  if (problem.requirements.equivalent_system) {
    const std::string why = equivalent_system_not_applicable(problem.controller);
    if (!why.empty())
      top.required("requirements").fail_without_value("equivalent_system: true: " + why);
  }
  read_design(top, problem.design, problem.robust_design);
  read_simulation(top, problem.simulation);
  read_envelope(top, problem.envelope);
  read_uncertainty(top, problem.aerodynamics, problem.uncertainty);
  return problem;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Loading.

Problem parse_problem(const std::string& yaml_text, const std::string& source,
                      const std::string& base_dir) {
  YAML::Node root;
  std::optional<YAML::Mark> second_document;
  try {
    root = YAML::Load(yaml_text);
    second_document = second_document_start(yaml_text);
  } catch (const YAML::DeepRecursion& error) {
    // yaml-cpp 0.7 gives this error the message "bad file"; say what it means.
    throw InputError(location(source, error.mark) + "invalid YAML: nested more than " +
                     std::to_string(error.depth() - 1) + " levels deep");
  } catch (const YAML::Exception& error) {
    throw InputError(location(source, error.mark) + "invalid YAML: " + printable(error.msg));
  }
  if (second_document) {
    throw InputError(location(source, *second_document) +
                     "more than one YAML document (a problem file holds exactly one)");
  }
  if (root.IsNull() && !has_content(yaml_text)) {
    throw InputError(source +
                     ": the file is empty (expected a mapping with the sections "
                     "aircraft, aerodynamics and flight_condition)");
  }
  try {
    return parse_document(root, source, base_dir);
  } catch (const YAML::Exception& error) {
    throw InputError(location(source, error.mark) + "invalid YAML: " + printable(error.msg));
  }
}

Problem load_problem(const std::string& path) {
  const std::string text = read_text_file(path, "problem file");
  std::string base_dir = fs::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";  // an empty base_dir would mean the embedded files
  return parse_problem(text, path, base_dir);
}

Problem default_problem() {
  const auto text = embedded_file(kDefaultProblemName);
  if (!text) throw std::logic_error("default_problem: the default problem is not embedded");
  return parse_problem(std::string(*text), "<embedded>/" + std::string(kDefaultProblemName), "");
}

Problem load_problem_or_default(const std::optional<std::string>& path) {
  if (path && !path->empty()) return load_problem(*path);
  return default_problem();
}

}  // namespace morphfq

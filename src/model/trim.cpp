#include "morphfq/model/trim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <ceres/jet.h>
#include <Eigen/Dense>

#include "morphfq/core/units.hpp"
#include "morphfq/model/longitudinal_equations.hpp"

namespace morphfq {

namespace {

using Jet3 = ceres::Jet<double, 3>;

std::string format(const char* pattern, double a, double b, double c = 0.0, double d = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, pattern, a, b, c, d);
  return buffer;
}

// The three steady equations F0..F2 in the unknowns z = (alpha, elevator, throttle), on the
// operating point's flight path (theta = alpha + gamma, sin and cos of gamma given).
template <typename T>
std::array<T, 3> steady_residual(const PlantParameters& plant, const OperatingPoint& point,
                                 double sin_gamma, double cos_gamma, const T& alpha,
                                 const T& elevator, const T& throttle) {
  const T zero(0.0);
  const std::array<T, 4> xdot{zero, zero, zero, zero};
  const std::array<T, 4> x{T(point.speed_m_s), alpha, zero, alpha + point.flight_path_rad};
  const std::array<T, 2> u{elevator, throttle};
  const std::array<T, 4> r = longitudinal_residual_on_path(plant, point.density_kg_m3, xdot, x, u,
                                                           zero, T(sin_gamma), T(cos_gamma));
  return {r[0], r[1], r[2]};
}

// The unknowns of the steady equations.
struct TrimUnknowns {
  double alpha_rad = 0.0, elevator_rad = 0.0, throttle = 0.0;
};

// Newton's start: the CL and Cm equations solved linearly without elevator-lift coupling for
// CL = cl_needed, the throttle from the polar's drag plus the weight's component on the path.
TrimUnknowns linear_trim_start(const PlantParameters& plant, const OperatingPoint& point,
                               double cl_needed, double qs, double weight) {
  const auto& a = plant.aero;
  const auto& d = plant.derivatives;
  const double det = a.CL_alpha * d.Cmde - d.CLde * a.Cm_alpha;
  TrimUnknowns z;
  if (std::abs(det) > 1e-12) {
    z.alpha_rad = ((cl_needed - a.CL0) * d.Cmde + d.CLde * a.Cm0) / det;
    z.elevator_rad = (-a.Cm0 * a.CL_alpha - a.Cm_alpha * (cl_needed - a.CL0)) / det;
  }
  const double thrust_unit =
      plant.propulsion.kind == PropulsionKind::fixed_thrust
          ? plant.propulsion.max_thrust_N
          : plant.propulsion.efficiency * plant.propulsion.max_power_W / point.speed_m_s;
  const double alpha = z.alpha_rad;
  const double drag_guess = qs * (a.CD0 + a.CD_alpha * alpha + a.CD_alpha2 * alpha * alpha);
  z.throttle = (drag_guess + weight * std::sin(point.flight_path_rad)) / thrust_unit;
  return z;
}

// Where Newton's iteration ended.
struct NewtonTrim {
  TrimUnknowns z;
  bool converged = false;
  double residual_norm = 0.0;  ///< max |F_i|, N (infinite when F was not finite)
  int iterations = 0;
};

// Newton on F(z) = 0 with the Jacobian by forward-mode AD, from `start`; converged when
// max |F_i| <= tolerance * weight (or at the round-off floor), steps damped to at most 0.2 rad
// of alpha and 0.3 rad of elevator.
NewtonTrim newton_trim(const PlantParameters& plant, const OperatingPoint& point,
                       const TrimUnknowns& start, const TrimOptions& options, double weight) {
  NewtonTrim n;
  n.z = start;
  double& alpha = n.z.alpha_rad;
  double& elevator = n.z.elevator_rad;
  double& throttle = n.z.throttle;
  const double sin_gamma = std::sin(point.flight_path_rad),
               cos_gamma = std::cos(point.flight_path_rad);
  // Records the residual's size; true when Newton must stop here: the residual is not finite
  // (residual_norm = infinity) or within the tolerance (converged).
  const auto settled = [&](double f0, double f1, double f2) {
    if (!std::isfinite(f0) || !std::isfinite(f1) || !std::isfinite(f2)) {
      n.residual_norm = std::numeric_limits<double>::infinity();
      return true;
    }
    n.residual_norm = std::max({std::abs(f0), std::abs(f1), std::abs(f2)});
    n.converged = n.residual_norm <= options.tolerance * weight;
    return n.converged;
  };
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    n.iterations = iteration + 1;
    if (iteration > 0) {
      // After a step, the residual alone (plain doubles) decides whether to stop; its
      // Jacobian is formed only when another step is needed.
      const std::array<double, 3> r =
          steady_residual(plant, point, sin_gamma, cos_gamma, alpha, elevator, throttle);
      if (settled(r[0], r[1], r[2])) break;
    }
    const Jet3 ja(alpha, 0), je(elevator, 1), jt(throttle, 2);
    const std::array<Jet3, 3> r = steady_residual(plant, point, sin_gamma, cos_gamma, ja, je, jt);
    Eigen::Matrix3d J;
    Eigen::Vector3d F;
    for (int i = 0; i < 3; ++i) {
      F[i] = r[i].a;
      J.row(i) = r[i].v.transpose();
    }
    if (iteration == 0 && settled(F[0], F[1], F[2])) break;  // later ones were checked above
    // The closed-form 3 x 3 inverse (a singular J gives a non-finite step, caught below).
    const Eigen::Vector3d step = -(J.inverse() * F);
    if (!step.allFinite()) break;
    // At the round-off floor the step vanishes before the residual reaches the tolerance.
    if (step.cwiseAbs().maxCoeff() < 1e-14 && n.residual_norm <= 1e-9 * weight) {
      n.converged = true;
      break;
    }
    // Damp steps that would leave the physically sensible region.
    double scale = 1.0;
    if (std::abs(step[0]) > 0.2) scale = std::min(scale, 0.2 / std::abs(step[0]));
    if (std::abs(step[1]) > 0.3) scale = std::min(scale, 0.3 / std::abs(step[1]));
    alpha += scale * step[0];
    elevator += scale * step[1];
    throttle += scale * step[2];
  }
  return n;
}

// The converged trim against the limits: CL, alpha (validity), elevator and throttle, the
// first one passed named in the result.
void check_trim_limits(const TrimLimits& limits, TrimResult& result) {
  const Trim& t = result.trim;
  if (t.CL > limits.cl_max) {
    result.failure = TrimFailure::cl_limit;
    result.message =
        format("trim infeasible: needs CL = %.3f, beyond cl_max = %.3f", t.CL, limits.cl_max);
  } else if (std::abs(t.alpha_rad) > limits.alpha_limit_rad) {
    result.failure = TrimFailure::alpha_limit;
    result.message =
        format("trim infeasible: needs alpha = %.2f deg, beyond the validity limit of +-%.2f deg",
               rad_to_deg(t.alpha_rad), rad_to_deg(limits.alpha_limit_rad));
  } else if (std::abs(t.elevator_rad) > limits.elevator_limit_rad) {
    result.failure = TrimFailure::elevator_limit;
    result.message =
        format("trim infeasible: needs elevator = %.2f deg, beyond its limit of +-%.2f deg",
               rad_to_deg(t.elevator_rad), rad_to_deg(limits.elevator_limit_rad));
  } else if (t.throttle < limits.throttle_min || t.throttle > limits.throttle_max) {
    result.failure = TrimFailure::throttle_limit;
    result.message =
        format("trim infeasible: needs throttle = %.3f (thrust %.1f N), outside [%.1f, %.1f]",
               t.throttle, t.thrust_N, limits.throttle_min, limits.throttle_max);
  }
}

}  // namespace

TrimResult trim_aircraft(const PlantParameters& plant, const OperatingPoint& point,
                         const TrimOptions& options) {
  TrimResult result;
  const double weight = plant.aircraft.mass_kg * kGravity_m_s2;
  const double V = point.speed_m_s;
  const double dynamic_pressure = 0.5 * point.density_kg_m3 * V * V;
  const double qs = dynamic_pressure * plant.aircraft.wing_area_m2;

  // Lift needed with thrust neglected: a first check and the Newton start.
  const double cl_needed = weight * std::cos(point.flight_path_rad) / qs;
  if (cl_needed > plant.limits.cl_max) {
    result.failure = TrimFailure::cl_limit;
    result.message = format(
        "trim infeasible: level/climbing flight at %.4g m/s needs CL = %.3f, beyond "
        "cl_max = %.3f (dynamic pressure %.1f Pa)",
        V, cl_needed, plant.limits.cl_max, dynamic_pressure);
    result.trim.CL = cl_needed;
    return result;
  }
  const NewtonTrim n = newton_trim(
      plant, point, linear_trim_start(plant, point, cl_needed, qs, weight), options, weight);
  result.iterations = n.iterations;
  Trim& t = result.trim;
  t.alpha_rad = n.z.alpha_rad;
  t.theta_rad = n.z.alpha_rad + point.flight_path_rad;
  t.elevator_rad = n.z.elevator_rad;
  t.throttle = n.z.throttle;
  t.residual_norm = n.residual_norm;
  const AeroForces<double> f = aero_forces(plant, point.density_kg_m3, V, t.alpha_rad, 0.0, 0.0,
                                           t.elevator_rad, t.throttle, 0.0);
  t.thrust_N = f.thrust_N;
  t.CL = f.CL;
  t.CD = f.CD;
  t.lift_N = f.lift_N;
  t.drag_N = f.drag_N;

  if (!n.converged) {
    result.failure = TrimFailure::no_solution;
    result.message = format(
        "trim infeasible: no steady solution at %.4g m/s, %.0f m (Newton stopped after %.0f "
        "iterations with residual %.3g N)",
        V, point.altitude_m, result.iterations, n.residual_norm);
    return result;
  }
  check_trim_limits(plant.limits, result);
  return result;
}

}  // namespace morphfq

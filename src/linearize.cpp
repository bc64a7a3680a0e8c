#include "morphfq/linearize.hpp"

#include <cmath>

#include <ceres/jet.h>
#include <Eigen/Dense>

#include "morphfq/longitudinal_equations.hpp"
#include "morphfq/units.hpp"

namespace morphfq {

namespace {
using Jet10 = ceres::Jet<double, 10>;  // derivative slots: xdot 0-3, x 4-7, u 8-9
}

AircraftLinearModel linearize_aircraft(const PlantParameters& plant, const OperatingPoint& point,
                                       const Trim& trim) {
  const std::array<Jet10, 4> xdot{Jet10(0.0, 0), Jet10(0.0, 1), Jet10(0.0, 2), Jet10(0.0, 3)};
  const std::array<Jet10, 4> x{Jet10(point.speed_m_s, 4), Jet10(trim.alpha_rad, 5),
                               Jet10(0.0, 6), Jet10(trim.theta_rad, 7)};
  const std::array<Jet10, 2> u{Jet10(trim.elevator_rad, 8), Jet10(trim.throttle, 9)};
  const std::array<Jet10, 4> r =
      longitudinal_residual(plant, point.density_kg_m3, xdot, x, u, Jet10(0.0));

  Eigen::Matrix4d E, Fx;
  Eigen::Matrix<double, 4, 2> Fu;
  for (int i = 0; i < 4; ++i) {
    E.row(i) = r[i].v.segment<4>(0).transpose();
    Fx.row(i) = r[i].v.segment<4>(4).transpose();
    Fu.row(i) = r[i].v.segment<2>(8).transpose();
  }
  // E is the (well-conditioned, nearly diagonal) mass matrix of the state derivatives: the
  // closed-form 4 x 4 inverse is exact enough and far cheaper than a general LU solve.
  const Eigen::Matrix4d E_inverse = E.inverse();
  AircraftLinearModel model;
  model.A.noalias() = -E_inverse * Fx;
  model.B.noalias() = -E_inverse * Fu;

  // Outputs [V, alpha, q, theta, gamma, nz].
  model.C.topLeftCorner<4, 4>().setIdentity();
  model.C(4, kTheta) = 1.0;
  model.C(4, kAlpha) = -1.0;
  // dnz = (V0/g)(dq - dalphadot) - sin(gamma0) dgamma
  const double k = point.speed_m_s / kGravity_m_s2;
  model.C.row(5) = k * (model.C.row(kQ) - model.A.row(kAlpha)) -
                   std::sin(point.flight_path_rad) * model.C.row(4);
  model.D.row(5) = -k * model.B.row(kAlpha);
  return model;
}

StateSpace linearize(const PlantParameters& plant, const OperatingPoint& point,
                     const Trim& trim) {
  return linearize_aircraft(plant, point, trim).state_space();
}

StabilityDerivatives stability_derivatives(const AircraftLinearModel& model,
                                           const PlantParameters& plant,
                                           const OperatingPoint& point) {
  const auto& A = model.A;
  const auto& B = model.B;
  StabilityDerivatives s{};
  s.X_V = A(kV, kV);
  s.X_alpha = A(kV, kAlpha);
  s.X_theta = A(kV, kTheta);
  s.X_de = B(kV, kElevator);
  s.X_dt = B(kV, kThrottle);
  s.Z_V = A(kAlpha, kV);
  s.Z_alpha = A(kAlpha, kAlpha);
  s.Z_q = A(kAlpha, kQ);
  s.Z_de = B(kAlpha, kElevator);
  s.M_V = A(kQ, kV);
  s.M_alpha = A(kQ, kAlpha);
  s.M_q = A(kQ, kQ);
  s.M_de = B(kQ, kElevator);
  s.M_dt = B(kQ, kThrottle);
  const double V = point.speed_m_s;
  const double qsc = 0.5 * point.density_kg_m3 * V * V * plant.aircraft.wing_area_m2 *
                     plant.aircraft.chord_m;
  s.M_alpha_dot = plant.derivatives.Cmalpha_dot * qsc * (plant.aircraft.chord_m / (2.0 * V)) /
                  plant.aircraft.inertia_yy_kg_m2;
  return s;
}

}  // namespace morphfq

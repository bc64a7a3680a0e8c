#include "morphfq/robust/uncertainty.hpp"
#include "morphfq/io/problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "morphfq/core/error.hpp"

namespace morphfq {

namespace {

// A normal quantity's standard deviation is bound / kNormalBoundInSigma (bound = 3 sigma).
constexpr double kNormalBoundInSigma = 3.0;
// Mass, inertia and thrust stay at least this fraction of nominal.
constexpr double kMinPhysicalFactor = 0.01;
// Largest basis: biquadratic, 9 terms (the scratch vector of apply() lives on the stack).
constexpr int kMaxTerms = 9;

// The quantity's field in a model (double& or const double&).
template <class Model>
auto& quantity_slot(Model& m, UncertainQuantity q) {
  switch (q) {
    case UncertainQuantity::CLq: return m.derivatives.CLq;
    case UncertainQuantity::CLalpha_dot: return m.derivatives.CLalpha_dot;
    case UncertainQuantity::Cmq: return m.derivatives.Cmq;
    case UncertainQuantity::Cmalpha_dot: return m.derivatives.Cmalpha_dot;
    case UncertainQuantity::CLde: return m.derivatives.CLde;
    case UncertainQuantity::Cmde: return m.derivatives.Cmde;
    case UncertainQuantity::mass: return m.aircraft.mass_kg;
    case UncertainQuantity::inertia_yy: return m.aircraft.inertia_yy_kg_m2;
    case UncertainQuantity::thrust:
      return m.propulsion.kind == PropulsionKind::fixed_thrust ? m.propulsion.max_thrust_N
                                                               : m.propulsion.max_power_W;
  }
  throw std::logic_error("quantity_slot: invalid UncertainQuantity");
}

bool is_physical(UncertainQuantity q) {
  return q == UncertainQuantity::mass || q == UncertainQuantity::inertia_yy ||
         q == UncertainQuantity::thrust;
}

// L with L L^T = covariance, from the symmetric eigendecomposition (valid also when the
// covariance is only semi-definite, e.g. a fit with zero residuals).
Eigen::MatrixXd covariance_factor(const Eigen::MatrixXd& covariance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance);
  const Eigen::VectorXd roots = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eigen.eigenvectors() * roots.asDiagonal();
}

}  // namespace

UncertaintyModel::UncertaintyModel(const AircraftModel& nominal, const UncertaintySpec& spec)
    : nominal_(nominal) {
  if (!(spec.fit_scale >= 0.0) || !std::isfinite(spec.fit_scale)) {
    throw InputError("uncertainty.fit_scale: must be a finite number >= 0; got " +
                     std::to_string(spec.fit_scale));
  }
  const auto& fit = nominal.aero.fit();
  bool has_covariance = fit.has_value();
  if (fit) {
    for (const SurfaceFit& s : fit->coefficients) {
      has_covariance = has_covariance && s.covariance.size() > 0 && s.covariance.allFinite();
    }
  }
  if (spec.fit_covariance.value_or(false) && !has_covariance) {
    throw InputError(
        "uncertainty.fit_covariance: true needs a fitted table with degrees of freedom (more "
        "morphing states than basis terms); this model has no fit covariance");
  }
  const bool use_fit = spec.fit_covariance.value_or(has_covariance) && spec.fit_scale > 0.0;
  if (use_fit) {
    for (int k = 0; k < kCoefficientCount; ++k) {
      const SurfaceFit& s = fit->coefficients[static_cast<std::size_t>(k)];
      FitBlock block;
      block.surface = k;
      block.offset = dimension();
      block.values = s.values;
      block.factor = spec.fit_scale * covariance_factor(s.covariance);
      for (const std::string& term : s.terms) {
        parameters_.push_back(
            {std::string(kCoefficientNames[static_cast<std::size_t>(k)]) + ":" + term,
             Distribution::normal, 1.0});
      }
      fit_blocks_.push_back(std::move(block));
    }
  }
  for (int i = 0; i < kUncertainQuantityCount; ++i) {
    const RelativeUncertainty& q = spec.quantities[static_cast<std::size_t>(i)];
    const std::string name(kUncertainQuantityNames[static_cast<std::size_t>(i)]);
    if (!(q.bound >= 0.0 && q.bound < 1.0)) {
      throw InputError("uncertainty.parameters." + name + ".bound: must lie in [0, 1); got " +
                       std::to_string(q.bound));
    }
    if (q.bound == 0.0) continue;
    const bool uniform = q.distribution == Distribution::uniform;
    scalars_.push_back({static_cast<UncertainQuantity>(i), dimension(),
                        uniform ? q.bound : q.bound / kNormalBoundInSigma});
    parameters_.push_back({name, q.distribution, uniform ? std::sqrt(3.0) : 1.0});
  }
}

UncertaintyModel UncertaintyModel::from_problem(const Problem& problem,
                                                const AircraftModel& nominal) {
  return UncertaintyModel(nominal, problem.uncertainty);
}

int UncertaintyModel::fit_offset(int surface) const {
  for (const FitBlock& b : fit_blocks_) {
    if (b.surface == surface) return b.offset;
  }
  return 0;
}

int UncertaintyModel::fit_terms(int surface) const {
  for (const FitBlock& b : fit_blocks_) {
    if (b.surface == surface) return static_cast<int>(b.values.size());
  }
  return 0;
}

Eigen::MatrixXd UncertaintyModel::fit_covariance(int surface) const {
  for (const FitBlock& b : fit_blocks_) {
    if (b.surface == surface) return b.factor * b.factor.transpose();
  }
  return {};
}

void UncertaintyModel::apply(const double* x, AircraftModel& out) const {
  for (const FitBlock& b : fit_blocks_) {
    // c = values + L z, column by column (at most 9 x 9: a plain loop, not Eigen's general
    // matrix-vector kernel, whose set-up costs more than the product at this size).
    const Eigen::Index p = b.values.size();
    const double* z = x + b.offset;
    // (A Map, which the Ref parameter binds without the temporary copy a fixed-capacity
    // vector would need.)
    double c[kMaxTerms];
    for (Eigen::Index i = 0; i < p; ++i) c[i] = b.values[i];
    for (Eigen::Index j = 0; j < p; ++j) {
      const double* column = b.factor.data() + j * p;
      for (Eigen::Index i = 0; i < p; ++i) c[i] += column[i] * z[j];
    }
    out.aero.set_surface_coefficients(b.surface, Eigen::Map<const Eigen::VectorXd>(c, p));
  }
  for (const Scalar& s : scalars_) {
    double factor = 1.0 + s.scale * x[s.offset];
    if (is_physical(s.quantity)) factor = std::max(factor, kMinPhysicalFactor);
    quantity_slot(out, s.quantity) = quantity_slot(nominal_, s.quantity) * factor;
  }
}

AircraftModel UncertaintyModel::at(const Eigen::VectorXd& x) const {
  AircraftModel model = nominal_;
  apply(x.data(), model);
  return model;
}

}  // namespace morphfq

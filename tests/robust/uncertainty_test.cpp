// The uncertainty model: the fitted coefficients' samples follow the fit's covariance, the
// fixed data their relative bounds, and bad specs are rejected naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "morphfq/core/error.hpp"
#include "morphfq/fit/surface_basis.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/robust/sampling.hpp"
#include "morphfq/robust/uncertainty.hpp"

namespace morphfq {
namespace {

constexpr int kCL0 = 0, kCD0 = 2, kCm0 = 5;  // kCoefficientNames order; no angle scaling

// s^2 (X^T X)^-1 of the default table's poly22 fit of coefficient c, by QR in the test.
Eigen::MatrixXd least_squares_covariance(const AeroTable& table, int c) {
  const int n = static_cast<int>(table.rows.size());
  Eigen::MatrixXd x(n, 6);
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) {
    const auto& row = table.rows[static_cast<std::size_t>(i)];
    x.row(i) = basis_row(SurfaceBasis::poly22, row.lambda, row.rho).transpose();
    z[i] = row.values[static_cast<std::size_t>(c)];
  }
  const Eigen::VectorXd beta = x.colPivHouseholderQr().solve(z);
  const double s2 = (z - x * beta).squaredNorm() / (n - 6);
  return s2 * (x.transpose() * x).inverse();
}

// The coefficients of surface c of a model: the surface at six unisolvent points, solved.
Eigen::VectorXd surface_coefficients(const AircraftModel& model, int c) {
  const double points[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0, 0.5}, {0.5, 0.5}};
  Eigen::MatrixXd phi(6, 6);
  Eigen::VectorXd v(6);
  for (int i = 0; i < 6; ++i) {
    phi.row(i) = basis_row(SurfaceBasis::poly22, points[i][0], points[i][1]).transpose();
    const AeroCoefficients a = model.aero.at(points[i][0], points[i][1]);
    v[i] = c == kCL0 ? a.CL0 : (c == kCD0 ? a.CD0 : a.Cm0);
  }
  return phi.partialPivLu().solve(v);
}

TEST(SurfaceFit, ExposesTheFullCovarianceOfTheCoefficients) {
  const Problem problem = default_problem();
  const AircraftModel model = AircraftModel::from_problem(problem);
  for (const int c : {kCL0, kCD0, kCm0}) {
    const Eigen::MatrixXd expected = least_squares_covariance(problem.aerodynamics.table, c);
    const Eigen::MatrixXd& got =
        model.aero.fit()->coefficients[static_cast<std::size_t>(c)].covariance;
    EXPECT_LT((got - expected).norm(), 1e-9 * expected.norm()) << kCoefficientNames[c];
  }
}

TEST(UncertaintyModel, SampledCoefficientsReproduceTheFitCovarianceWithinSamplingError) {
  Problem problem = default_problem();
  problem.uncertainty.fit_scale = 2.0;  // k: covariance times 4
  const AircraftModel nominal = AircraftModel::from_problem(problem);
  const UncertaintyModel u(nominal, problem.uncertainty);
  constexpr int kSamples = 20000;
  for (const int c : {kCL0, kCm0}) {
    const Eigen::MatrixXd target =
        4.0 * nominal.aero.fit()->coefficients[static_cast<std::size_t>(c)].covariance;
    EXPECT_LT((u.fit_covariance(c) - target).norm(), 1e-12 * target.norm());
    Eigen::MatrixXd samples(kSamples, 6);
    AircraftModel model = nominal;
    for (int i = 0; i < kSamples; ++i) {
      const Eigen::VectorXd x = draw_sample(u, 7, static_cast<std::uint64_t>(i));
      u.apply(x.data(), model);
      samples.row(i) = surface_coefficients(model, c).transpose();
    }
    const Eigen::RowVectorXd mean = samples.colwise().mean();
    const Eigen::MatrixXd centred = samples.rowwise() - mean;
    const Eigen::MatrixXd covariance = centred.transpose() * centred / (kSamples - 1.0);
    const Eigen::VectorXd fitted =
        nominal.aero.fit()->coefficients[static_cast<std::size_t>(c)].values;
    for (int a = 0; a < 6; ++a) {
      const double sd_a = std::sqrt(target(a, a));
      // The mean within 4 standard errors of the fitted value.
      EXPECT_NEAR(mean[a], fitted[a], 4.0 * sd_a / std::sqrt(kSamples))
          << kCoefficientNames[c] << a;
      for (int b = 0; b < 6; ++b) {
        // Standard error of a sample covariance: sqrt((S_aa S_bb + S_ab^2) / N).
        const double se =
            std::sqrt((target(a, a) * target(b, b) + target(a, b) * target(a, b)) / kSamples);
        EXPECT_NEAR(covariance(a, b), target(a, b), 4.0 * se) << kCoefficientNames[c] << a << b;
      }
    }
  }
}

// apply() moves the fitted coefficients by c(z) = c_fit + L z with L L^T = k^2 cov: the columns
// c(e_j) - c(0) reproduce the least-squares covariance computed here (QR), exactly, and a
// general z moves them by the sum of its coordinates times those columns.
TEST(UncertaintyModel, ApplyMovesTheCoefficientsByAFactorOfTheScaledCovariance) {
  Problem problem = default_problem();
  problem.uncertainty.fit_scale = 2.0;
  const AircraftModel nominal = AircraftModel::from_problem(problem);
  const UncertaintyModel u(nominal, problem.uncertainty);
  std::vector<double> x(static_cast<std::size_t>(u.dimension()), 0.0);
  AircraftModel model = nominal;
  for (const int c : {kCL0, kCD0, kCm0}) {
    const int offset = u.fit_offset(c);
    ASSERT_EQ(u.fit_terms(c), 6);
    u.apply(x.data(), model);
    const Eigen::VectorXd at_zero = surface_coefficients(model, c);
    Eigen::MatrixXd columns(6, 6);
    for (int j = 0; j < 6; ++j) {
      x[static_cast<std::size_t>(offset + j)] = 1.0;
      u.apply(x.data(), model);
      x[static_cast<std::size_t>(offset + j)] = 0.0;
      columns.col(j) = surface_coefficients(model, c) - at_zero;
    }
    const Eigen::MatrixXd expected = 4.0 * least_squares_covariance(problem.aerodynamics.table, c);
    EXPECT_LT((columns * columns.transpose() - expected).norm(), 1e-8 * expected.norm())
        << kCoefficientNames[c];
    const double z[6] = {0.3, -1.2, 2.0, 0.7, -0.4, 1.1};
    for (int j = 0; j < 6; ++j) x[static_cast<std::size_t>(offset + j)] = z[j];
    u.apply(x.data(), model);
    for (int j = 0; j < 6; ++j) x[static_cast<std::size_t>(offset + j)] = 0.0;
    const Eigen::VectorXd moved = surface_coefficients(model, c) - at_zero;
    const Eigen::VectorXd expected_move = columns * Eigen::Map<const Eigen::VectorXd>(z, 6);
    EXPECT_LT((moved - expected_move).norm(), 1e-10 * expected_move.norm()) << kCoefficientNames[c];
  }
}

TEST(UncertaintyModel, UniformBoundKeepsTheQuantityInsideAndHasVarianceBoundSquaredOverThree) {
  Problem problem = default_problem();
  problem.uncertainty.fit_covariance = false;
  problem.uncertainty.quantities = {};
  problem.uncertainty.quantities[static_cast<int>(UncertainQuantity::Cmq)] = {
      0.2, Distribution::uniform};
  problem.uncertainty.quantities[static_cast<int>(UncertainQuantity::mass)] = {
      0.06, Distribution::normal};
  const AircraftModel nominal = AircraftModel::from_problem(problem);
  const UncertaintyModel u(nominal, problem.uncertainty);
  ASSERT_EQ(u.dimension(), 2);
  EXPECT_EQ(u.parameters()[0].name, "Cmq");
  EXPECT_EQ(u.parameters()[1].name, "mass");
  constexpr int kSamples = 40000;
  double sum2_cmq = 0.0, sum2_mass = 0.0, lowest = 0.0, highest = 0.0;
  AircraftModel model = nominal;
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::VectorXd x = draw_sample(u, 3, static_cast<std::uint64_t>(i));
    u.apply(x.data(), model);
    const double d = model.derivatives.Cmq / nominal.derivatives.Cmq - 1.0;
    lowest = std::min(lowest, d);
    highest = std::max(highest, d);
    sum2_cmq += d * d;
    const double m = model.aircraft.mass_kg / nominal.aircraft.mass_kg - 1.0;
    sum2_mass += m * m;
  }
  EXPECT_GE(lowest, -0.2);
  EXPECT_LE(highest, 0.2);
  EXPECT_LT(lowest, -0.199);
  EXPECT_GT(highest, 0.199);
  // Uniform on [-b, b]: variance b^2 / 3; normal with sigma = b / 3: variance b^2 / 9.
  EXPECT_NEAR(sum2_cmq / kSamples, 0.04 / 3.0, 0.04 / 3.0 * 0.03);
  EXPECT_NEAR(sum2_mass / kSamples, 0.0036 / 9.0, 0.0036 / 9.0 * 0.04);
}

TEST(UncertaintyModel, SameSeedAndIndexSameSample) {
  const Problem problem = default_problem();
  const UncertaintyModel u(AircraftModel::from_problem(problem), problem.uncertainty);
  ASSERT_GT(u.dimension(), 0);
  EXPECT_EQ(draw_sample(u, 11, 5), draw_sample(u, 11, 5));
  EXPECT_NE(draw_sample(u, 11, 5), draw_sample(u, 11, 6));
  EXPECT_NE(draw_sample(u, 11, 5), draw_sample(u, 12, 5));
}

TEST(ProblemFile, ReadsTheUncertaintySectionAndDesignRobust) {
  const Problem problem = parse_problem(R"(
aircraft: {mass_kg: 1247.0, wing_area_m2: 17.09, chord_m: 1.74, span_m: 10.18, inertia_yy_kg_m2: 4067.5}
aerodynamics: {model: table, table: data/morphing_aero_table.csv}
flight_condition: {speed_m_s: 60.0, altitude_m: 2000.0}
design:
  robust: {scenarios: samples, count: 12, k: 1.5}
uncertainty:
  fit_scale: 0.5
  samples: 250
  seed: 9
  parameters:
    Cmde: {bound: 0.25}
    inertia_yy: {bound: 0.12, distribution: normal}
)",
                                        "inline.yaml", "");
  const UncertaintySpec& u = problem.uncertainty;
  EXPECT_FALSE(u.fit_covariance.has_value());  // default: on when the fit has freedom
  EXPECT_EQ(u.fit_scale, 0.5);
  EXPECT_EQ(u.samples, 250);
  EXPECT_EQ(u.seed, 9u);
  EXPECT_EQ(u.quantities[static_cast<int>(UncertainQuantity::Cmde)].bound, 0.25);
  EXPECT_EQ(u.quantities[static_cast<int>(UncertainQuantity::Cmde)].distribution,
            Distribution::uniform);
  EXPECT_EQ(u.quantities[static_cast<int>(UncertainQuantity::inertia_yy)].distribution,
            Distribution::normal);
  EXPECT_EQ(u.quantities[static_cast<int>(UncertainQuantity::mass)].bound, 0.0);
  EXPECT_EQ(problem.robust_design.scenarios, ScenarioSet::samples);
  EXPECT_EQ(problem.robust_design.count, 12);
  EXPECT_EQ(problem.robust_design.k, 1.5);
  // 9 states, 6 terms: the covariance is on, 42 coordinates, then Cmde and inertia_yy.
  const UncertaintyModel model(AircraftModel::from_problem(problem), u);
  EXPECT_EQ(model.dimension(), 44);
  EXPECT_EQ(model.parameters()[42].name, "Cmde");
  EXPECT_EQ(model.parameters()[0].name, "CL0:1");
}

TEST(UncertaintyModel, RejectsBadSpecsNamingTheKey) {
  Problem problem = default_problem();
  const AircraftModel model = AircraftModel::from_problem(problem);
  UncertaintySpec spec;
  spec.quantities[static_cast<int>(UncertainQuantity::inertia_yy)].bound = -0.1;
  try {
    (void)UncertaintyModel(model, spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("uncertainty.parameters.inertia_yy.bound"),
              std::string::npos)
        << e.what();
  }
  spec = UncertaintySpec{};
  spec.fit_scale = NAN;
  EXPECT_THROW(UncertaintyModel(model, spec), InputError);
  spec = UncertaintySpec{};
  spec.fit_covariance = true;
  const AircraftModel fixed{model.aircraft, AeroModel::from_fixed(model.aero.at(0.0, 0.0)),
                            model.derivatives, model.propulsion, model.limits};
  try {
    (void)UncertaintyModel(fixed, spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("uncertainty.fit_covariance"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace morphfq

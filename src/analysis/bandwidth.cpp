#include "morphfq/analysis/bandwidth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "morphfq/core/eigen_decomposition.hpp"
#include "morphfq/core/units.hpp"

namespace morphfq {

BandwidthBoundaries bandwidth_boundaries(FlightCategory category) {
  // The Level boundaries of the pitch-attitude bandwidth criterion, MIL-STD-1797A 4.2.1.2
  // (figure "bandwidth requirements"; guidance preserved in MIL-HDBK-1797), as commonly
  // quoted for Category A (e.g. the open OpenFlightAnalysis and Python tools) and as
  // recorded in /work/shared/CRITERIA.md:
  //   category A: Level 1 omega_BW >= 6.5 rad/s, tau_p <= 0.12 s; Level 2 >= 4.5, <= 0.20;
  //   category C: Level 1 >= 2.5, <= 0.12; Level 2 >= 1.5, <= 0.20.
  // Where the sources differ: 1797A gives figures for categories A and C only; the quoted
  // tools apply the category C boundaries to category B, and some editions draw the
  // category C Level 2 delay boundary at 0.17 s instead of 0.20 s. NASA's OpenFlightAnalysis
  // (BandwidthCrit.m, citing 1797A appendix A 4.2.1.2 section D and Hoh & Hodgkinson,
  // AGARD-CP-333) digitises curved, not rectangular, category A boundaries: Level 1 from
  // omega_BW 6.5 rad/s at tau_p 0 to about 8.8 rad/s at 0.06 s, Level 2 from 1.0 rad/s at
  // tau_p 0.085 s to 3.4 rad/s at 0.15 s, itself marked "to check". A search of the stored
  // public pages (December 2026) found the standard's text but not a legible copy of the
  // figure: none of these values has been checked against the figure of the standard
  // itself, so confirmed = false for all.
  constexpr std::string_view kSource =
      "MIL-STD-1797A 4.2.1.2 / MIL-HDBK-1797 pitch-attitude bandwidth figure (values as "
      "commonly quoted, unconfirmed against the standard)";
  if (category == FlightCategory::A) return {6.5, 0.12, 4.5, 0.20, false, kSource};
  return {2.5, 0.12, 1.5, 0.20, false, kSource};  // B taken as C, see above
}

namespace {

// (-pi, pi]
double wrap_pi(double angle) {
  angle = std::remainder(angle, 2.0 * kPi);
  return angle <= -kPi ? angle + 2.0 * kPi : angle;
}

// The response on a log grid with its unwrapped phase (rad) and gain (dB).
struct Sweep {
  std::vector<double> omega, phase, gain_db;
  const ComplexResponse* response = nullptr;
  // The unwrapped phase at w in [omega[j], omega[j+1]]: continued from grid point j.
  double phase_at(double w, std::size_t j) const {
    return phase[j] + wrap_pi(std::arg((*response)(w)) - std::arg((*response)(omega[j])));
  }
  double gain_at(double w) const { return 20.0 * std::log10(std::abs((*response)(w))); }
};

// The first frequency where the unwrapped phase falls through `target` (rad); NaN if none.
double phase_crossing(const Sweep& s, double target) {
  for (std::size_t j = 0; j + 1 < s.omega.size(); ++j) {
    if (!(s.phase[j] > target && s.phase[j + 1] <= target)) continue;
    double lo = s.omega[j], hi = s.omega[j + 1];
    for (int k = 0; k < 60; ++k) {  // bisection in log frequency
      const double mid = std::sqrt(lo * hi);
      (s.phase_at(mid, j) > target ? lo : hi) = mid;
    }
    return std::sqrt(lo * hi);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

Sweep sweep(const ComplexResponse& response, const BandwidthOptions& options) {
  if (!(options.min_frequency_rad_s > 0.0 &&
        options.max_frequency_rad_s > options.min_frequency_rad_s) ||
      !std::isfinite(options.max_frequency_rad_s) || options.points_per_decade < 10) {
    throw std::invalid_argument(
        "pitch_bandwidth: need 0 < min_frequency_rad_s < max_frequency_rad_s (finite) and "
        "points_per_decade >= 10");
  }
  Sweep s;
  s.response = &response;
  const double decades = std::log10(options.max_frequency_rad_s / options.min_frequency_rad_s);
  const int points = int(std::ceil(decades * options.points_per_decade)) + 1;
  std::complex<double> previous = 0.0;
  for (int i = 0; i < points; ++i) {
    const double w = options.min_frequency_rad_s * std::pow(10.0, decades * i / (points - 1));
    const std::complex<double> g = response(w);
    s.omega.push_back(w);
    s.gain_db.push_back(20.0 * std::log10(std::abs(g)));
    s.phase.push_back(i == 0 ? std::arg(g)
                             : s.phase.back() + wrap_pi(std::arg(g) - std::arg(previous)));
    previous = g;
  }
  return s;
}

}  // namespace

BandwidthResult pitch_bandwidth(const ComplexResponse& response, const BandwidthOptions& options) {
  const Sweep s = sweep(response, options);
  BandwidthResult r;
  r.omega_bw_phase_rad_s = phase_crossing(s, deg_to_rad(-135.0));
  r.found = std::isfinite(r.omega_bw_phase_rad_s);
  r.omega_180_rad_s = phase_crossing(s, deg_to_rad(-180.0));
  r.omega_bw_rad_s = r.omega_bw_phase_rad_s;
  if (std::isfinite(r.omega_180_rad_s)) {
    const double w180 = r.omega_180_rad_s;
    r.gain_180_db = s.gain_at(w180);
    // Phase at 2 omega_180, continued from the grid point below it.
    const double w2 = 2.0 * w180;
    if (w2 <= s.omega.back()) {
      const std::size_t j =
          std::size_t(std::upper_bound(s.omega.begin(), s.omega.end(), w2) - s.omega.begin()) - 1;
      const double phase_deg = rad_to_deg(s.phase_at(w2, j));
      r.tau_p_s = -(phase_deg + 180.0) / (rad_to_deg(1.0) * w2);
    }
    // omega_BW,gain: the highest frequency below omega_180 where the gain is 6 dB above the
    // gain at omega_180 (the gain falling through that level on the way up in frequency).
    const double target = r.gain_180_db + 6.0;
    std::size_t j =
        std::size_t(std::upper_bound(s.omega.begin(), s.omega.end(), w180) - s.omega.begin());
    double hi = w180;
    while (j > 0) {
      --j;
      if (s.gain_db[j] >= target) {
        double lo = s.omega[j];
        for (int k = 0; k < 60; ++k) {
          const double mid = std::sqrt(lo * hi);
          (s.gain_at(mid) >= target ? lo : hi) = mid;
        }
        r.omega_bw_gain_rad_s = std::sqrt(lo * hi);
        break;
      }
      hi = s.omega[j];
    }
    if (std::isfinite(r.omega_bw_gain_rad_s)) {
      r.omega_bw_rad_s = std::isfinite(r.omega_bw_rad_s)
                             ? std::min(r.omega_bw_rad_s, r.omega_bw_gain_rad_s)
                             : r.omega_bw_gain_rad_s;
      r.found = true;
    }
  }
  return r;
}

void assess_bandwidth(BandwidthResult& r, FlightCategory category) {
  const BandwidthBoundaries b = bandwidth_boundaries(category);
  if (!r.found || !std::isfinite(r.omega_bw_rad_s)) {
    r.level = 4;
    r.margin = -10.0;
    return;
  }
  const double tau = std::isfinite(r.tau_p_s) ? r.tau_p_s : 0.0;  // undefined: no delay seen
  if (r.omega_bw_rad_s >= b.level1_min_bandwidth_rad_s && tau <= b.level1_max_phase_delay_s) {
    r.level = 1;
  } else if (r.omega_bw_rad_s >= b.level2_min_bandwidth_rad_s &&
             tau <= b.level2_max_phase_delay_s) {
    r.level = 2;
  } else {
    r.level = 3;
  }
  r.margin = (r.omega_bw_rad_s - b.level1_min_bandwidth_rad_s) / b.level1_min_bandwidth_rad_s;
  if (std::isfinite(r.tau_p_s)) {
    r.margin =
        std::min(r.margin, (b.level1_max_phase_delay_s - r.tau_p_s) / b.level1_max_phase_delay_s);
  }
  r.margin = std::clamp(r.margin, -10.0, 10.0);
}

ComplexResponse theta_response(const CommandPath& path) {
  const EigenDecomposition eigen = eigen_decomposition(path.A);
  const Eigen::VectorXcd& poles = eigen.values;
  const Eigen::MatrixXcd& right = eigen.right;
  const Eigen::MatrixXcd& left = eigen.left;
  const Eigen::VectorXcd residues = (path.c_theta.cast<std::complex<double>>() * right)
                                        .transpose()
                                        .cwiseProduct(left * path.b.cast<std::complex<double>>());
  return [poles, residues](double w) {
    std::complex<double> g = 0.0;
    for (Eigen::Index i = 0; i < poles.size(); ++i) {
      g += residues[i] / (std::complex<double>(0.0, w) - poles[i]);
    }
    return g;
  };
}

FrequencySweep frequency_sweep(const ComplexResponse& response, const BandwidthOptions& options) {
  const Sweep s = sweep(response, options);
  FrequencySweep out;
  out.omega_rad_s = s.omega;
  out.gain_db = s.gain_db;
  for (const double phase : s.phase) out.phase_deg.push_back(rad_to_deg(phase));
  return out;
}

BandwidthResult pitch_bandwidth(const CommandPath& path, FlightCategory category,
                                const BandwidthOptions& options) {
  BandwidthResult r = pitch_bandwidth(theta_response(path), options);
  assess_bandwidth(r, category);
  return r;
}

}  // namespace morphfq

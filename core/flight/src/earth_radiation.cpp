#include "umbra/flight/earth_radiation.hpp"

#include "umbra/flight/power.hpp"
#include "umbra/model/constants.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"

#include <erfa.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

namespace umbra {

double solar_flux_w_m2(double sun_distance_m) {
  if (!(sun_distance_m > 0.0) || !std::isfinite(sun_distance_m)) return 0.0;
  const double au = kAstronomicalUnit_m / sun_distance_m;
  return kSolarFluxAt1Au_W_m2 * au * au;
}

Mat3 earth_fixed_from_gcrf(const Epoch& t) {
  const JulianDate tt = t.tt();
  const JulianDate ut = t.utc();  // UT1 = UTC, within 0.9 s
  double rbp[3][3];
  eraPmat06(tt.jd1, tt.jd2, rbp);
  const double gmst = eraGmst06(ut.jd1, ut.jd2, tt.jd1, tt.jd2);
  Mat3 bias_precession;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) bias_precession(i, j) = rbp[i][j];
  // R3(gmst), ERFA's eraRz convention: a rotation of the axes by +gmst about z.
  const double c = std::cos(gmst), s = std::sin(gmst);
  Mat3 spin;
  spin << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return spin * bias_precession;
}

// ---------------------------------------------------------------------------------------------
// The cap quadrature.

EarthCapQuadrature::EarthCapQuadrature(int directions) {
  if (directions < 1 || directions > Limits::kMaxEarthDirections) {
    throw std::invalid_argument("Earth directions must be in 1.." + std::to_string(Limits::kMaxEarthDirections) +
                                ", not " + std::to_string(directions));
  }
  const int d = directions;
  // Ring k spans u / u_max in [b(k / K), b((k + 1) / K)], b(s) = 1 - (1 - s^2)^2 (u = 1 - cos psi,
  // psi the angle from nadir). Near nadir b ~ 2 s^2: rings of equal area on the disk of directions,
  // where the plate cosines are smooth. Near the rim 1 - b ~ 4 (1 - s)^2: there the Earth-centre
  // angle of the point met has a square-root singularity in u (gamma0 - gamma ~ sqrt(u_max - u),
  // the limb foreshortened to nothing), and steps of s are steps of gamma, in which the radiance is
  // smooth, so the midpoint rule keeps its second order to the limb. K = round(0.85 sqrt(D)): more
  // rings than the sqrt(D / pi) of square cells, because the rim's rings are thin; measured best
  // for the albedo and the horizontal plate together (docs/models.md).
  const auto ring_edge = [](double s) { return 1.0 - (1.0 - s * s) * (1.0 - s * s); };
  int k_rings = std::max(1, static_cast<int>(std::lround(0.85 * std::sqrt(static_cast<double>(d)))));
  // Each ring gets D times its share of the cone's solid angle, so every cell has about the same
  // solid angle (stratified sampling), floored and the rest to the largest remainders (ties to the
  // inner ring): the total is D exactly. The innermost ring has the smallest share (~2 / K^2); K is
  // lowered where it would get no cell (never for the rule above, checked for every D).
  std::vector<double> share;
  const auto shares_for = [&](int k_count) {
    share.assign(static_cast<size_t>(k_count), 0.0);
    for (int k = 0; k < k_count; ++k) {
      share[static_cast<size_t>(k)] = ring_edge((k + 1.0) / k_count) - ring_edge(static_cast<double>(k) / k_count);
    }
  };
  shares_for(k_rings);
  while (k_rings > 1 && d * *std::min_element(share.begin(), share.end()) < 1.0) shares_for(--k_rings);
  std::vector<int> count(static_cast<size_t>(k_rings));
  std::vector<std::pair<double, int>> remainder;
  int assigned = 0;
  for (int k = 0; k < k_rings; ++k) {
    const double ideal = d * share[static_cast<size_t>(k)];
    count[static_cast<size_t>(k)] = static_cast<int>(std::floor(ideal));
    assigned += count[static_cast<size_t>(k)];
    remainder.emplace_back(-(ideal - std::floor(ideal)), k);
  }
  std::sort(remainder.begin(), remainder.end());
  for (size_t i = 0; assigned < d; ++i, ++assigned)
    ++count[static_cast<size_t>(remainder[i % remainder.size()].second)];
  UMBRA_CHECK_OP(assigned, ==, d);
  UMBRA_CHECK_OP(*std::min_element(count.begin(), count.end()), >=, 1);

  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  rings_ = k_rings;
  cells_.reserve(static_cast<size_t>(d));
  for (int k = 0; k < k_rings; ++k) {
    const int n = count[static_cast<size_t>(k)];
    const double lo = ring_edge(static_cast<double>(k) / k_rings);
    const double hi = k + 1 == k_rings ? 1.0 : ring_edge((k + 1.0) / k_rings);
    // The ring's middle in solid angle (dOmega = 2 pi du): a plate's cos(psi), linear in u, is then
    // integrated exactly over the ring, which makes the nadir plate's IR exact.
    const double u_mid = 0.5 * (lo + hi);
    const double fraction = (hi - lo) / n;
    const double offset = std::fmod(golden_angle * k, 2.0 * std::numbers::pi);
    for (int j = 0; j < n; ++j) {
      const double phi = offset + 2.0 * std::numbers::pi * (j + 0.5) / n;
      cells_.push_back({u_mid, std::cos(phi), std::sin(phi), fraction, k});
    }
  }
}

CapFrame EarthCapQuadrature::frame(const Vec3& r_sc_gcrf_m, const Vec3& reference_gcrf) const {
  CapFrame f;
  const double r = r_sc_gcrf_m.norm();
  if (!std::isfinite(r) || !(r > kEarthRadiationRadius_m)) return f;
  f.visible = true;
  f.position_m = r_sc_gcrf_m;
  f.distance_m = r;
  f.nadir = -r_sc_gcrf_m / r;
  // 1 - cos(rho) = x / (1 + sqrt(1 - x)), x = sin^2(rho) = (R / r)^2: no cancellation at GEO.
  const double x = (kEarthRadiationRadius_m / r) * (kEarthRadiationRadius_m / r);
  f.cap_u = x / (1.0 + std::sqrt(1.0 - x));
  f.cone_solid_angle_sr = 2.0 * std::numbers::pi * f.cap_u;
  Vec3 e1 = reference_gcrf - reference_gcrf.dot(f.nadir) * f.nadir;
  const double ref_norm = reference_gcrf.norm();
  if (!(e1.norm() > 1e-9 * ref_norm) || !std::isfinite(e1.norm())) {
    // The reference along nadir (the Sun at the zenith or the nadir): the field is symmetric about
    // nadir then, so any azimuth origin does; this fixed one is off every axis.
    static const Vec3 kFallback = Vec3(0.3141592653589793, 0.5772156649015329, 0.7536).normalized();
    e1 = kFallback - kFallback.dot(f.nadir) * f.nadir;
    if (e1.norm() < 1e-6) e1 = Vec3(-0.7536, 0.3141592653589793, 0.5772156649015329).cross(f.nadir);
  }
  f.e1 = e1.normalized();
  f.e2 = f.nadir.cross(f.e1);
  return f;
}

namespace {

/// What the cells of one ring share in a given cone.
struct RingGeometry {
  double cos_psi = 1, sin_psi = 0;  ///< the angle from nadir
  double distance_m = 0;            ///< from the spacecraft to the point met
};

RingGeometry ring_geometry(const CapFrame& f, double u_fraction) {
  // psi from nadir: 1 - cos(psi) = u; sin(psi) = sqrt(u (2 - u)). The near intersection with the
  // sphere is at p + t d with t = r cos(psi) - sqrt(R^2 - r^2 sin^2 psi); the root's argument is
  // >= 0 inside the cone (0 on its rim, the limb).
  const double u = u_fraction * f.cap_u;
  const double sin2 = u * (2.0 - u);
  const double r = f.distance_m;
  const double disc = std::max(0.0, kEarthRadiationRadius_m * kEarthRadiationRadius_m - r * r * sin2);
  return {1.0 - u, std::sqrt(sin2), r * (1.0 - u) - std::sqrt(disc)};
}

CapSample cell_sample(const CapFrame& f, const CapCell& c, const RingGeometry& g) {
  CapSample s;
  s.direction = g.cos_psi * f.nadir + g.sin_psi * (c.cos_phi * f.e1 + c.sin_phi * f.e2);
  s.solid_angle_sr = c.area_fraction * f.cone_solid_angle_sr;
  // The point is on the sphere: its distance from the centre is R to rounding.
  s.point_unit = (f.position_m + g.distance_m * s.direction) / kEarthRadiationRadius_m;
  return s;
}

}  // namespace

CapSample EarthCapQuadrature::sample(const CapFrame& f, int k) const {
  const CapCell& c = cells_[static_cast<size_t>(k)];
  return cell_sample(f, c, ring_geometry(f, c.u_fraction));
}

void EarthCapQuadrature::samples(const CapFrame& f, int first, std::span<CapSample> out) const {
  int ring = -1;
  RingGeometry g;
  for (size_t i = 0; i < out.size(); ++i) {
    const CapCell& c = cells_[static_cast<size_t>(first) + i];
    if (c.ring != ring) ring = c.ring, g = ring_geometry(f, c.u_fraction);
    out[i] = cell_sample(f, c, g);
  }
}

// ---------------------------------------------------------------------------------------------
// The source.

EarthRadiationInput EarthRadiationInput::at(const Epoch& t, const Vec3& r_sc_gcrf_m, const Vec3& r_sun_gcrf_m) {
  EarthRadiationInput in;
  in.t = t;
  in.r_sc_gcrf_m = r_sc_gcrf_m;
  in.r_sun_gcrf_m = r_sun_gcrf_m;
  in.solar_flux_w_m2 = umbra::solar_flux_w_m2(r_sun_gcrf_m.norm());
  in.itrf_from_gcrf = earth_fixed_from_gcrf(t);
  return in;
}

EarthRadiation::EarthRadiation(std::shared_ptr<const AlbedoModel> albedo, std::shared_ptr<const EmissionModel> emission,
                               int directions)
    : albedo_(std::move(albedo)), emission_(std::move(emission)), quadrature_(directions) {}

DirectionalSource EarthRadiation::source_gcrf(const EarthRadiationInput& in) const {
  DirectionalSource out;
  source_gcrf(in, out);
  return out;
}

void EarthRadiation::source_gcrf(const EarthRadiationInput& in, DirectionalSource& out) const {
  const CapFrame frame = quadrature_.frame(in.r_sc_gcrf_m, in.r_sun_gcrf_m);
  if (!frame.visible) {
    out.directions.clear();
    return;
  }
  const double sun_norm = in.r_sun_gcrf_m.norm();
  const Vec3 sun_unit = sun_norm > 0.0 && std::isfinite(sun_norm) ? Vec3(in.r_sun_gcrf_m / sun_norm) : Vec3::Zero();
  const double flux = std::isfinite(in.solar_flux_w_m2) ? std::max(0.0, in.solar_flux_w_m2) : 0.0;
  const int n = quadrature_.size();
  out.directions.resize(static_cast<size_t>(n));
  // In blocks, so the models see a batch (their per-date terms once) and nothing is allocated.
  constexpr int kBlock = 64;
  std::array<CapSample, kBlock> samples;
  std::array<EarthPoint, kBlock> points;
  std::array<double, kBlock> albedo{};
  std::array<double, kBlock> exitance{};
  for (int first = 0; first < n; first += kBlock) {
    const int count = std::min(kBlock, n - first);
    quadrature_.samples(frame, first, std::span<CapSample>(samples.data(), static_cast<size_t>(count)));
    for (int i = 0; i < count; ++i) {
      points[static_cast<size_t>(i)].unit_itrf = in.itrf_from_gcrf * samples[static_cast<size_t>(i)].point_unit;
    }
    const std::span<const EarthPoint> batch(points.data(), static_cast<size_t>(count));
    if (albedo_) albedo_->albedo(in.t, batch, std::span<double>(albedo.data(), static_cast<size_t>(count)));
    if (emission_)
      emission_->exitance(in.t, flux, batch, std::span<double>(exitance.data(), static_cast<size_t>(count)));
    for (int i = 0; i < count; ++i) {
      const CapSample& s = samples[static_cast<size_t>(i)];
      SourceDirection& d = out.directions[static_cast<size_t>(first + i)];
      d.direction = s.direction;
      const double cos_sun = s.point_unit.dot(sun_unit);
      // Radiances: albedo a S cos(theta_sun) / pi on the day side, infrared M / pi; times dOmega.
      const double per_sr = s.solid_angle_sr / std::numbers::pi;
      d.weight.solar_w_m2 = albedo_ && cos_sun > 0.0 ? albedo[static_cast<size_t>(i)] * flux * cos_sun * per_sr : 0.0;
      d.weight.infrared_w_m2 = emission_ ? exitance[static_cast<size_t>(i)] * per_sr : 0.0;
    }
  }
}

std::ostream& operator<<(std::ostream& os, const CapFrame& f) {
  return os << "CapFrame{visible=" << f.visible << ", r=" << f.distance_m << " m, 1-cos(rho)=" << f.cap_u
            << ", Omega=" << f.cone_solid_angle_sr << " sr}";
}

std::ostream& operator<<(std::ostream& os, const CapSample& s) {
  return os << "CapSample{d=(" << s.direction.transpose() << "), dOmega=" << s.solid_angle_sr << " sr, q=("
            << s.point_unit.transpose() << ")}";
}

}  // namespace umbra

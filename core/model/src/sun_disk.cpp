#include "umbra/model/sun_disk.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace umbra {

namespace {

constexpr int kMaxSunDiskSamples = 1024;

// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijection of 64-bit words whose output
// bits all depend on all input bits, so neighbouring strata and seeds get unrelated jitter.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A uniform number in [0, 1) from the top 53 bits.
double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

void check_samples(int samples) {
  if (samples < 1 || samples > kMaxSunDiskSamples) {
    throw std::invalid_argument("sun disk samples must be in 1.." + std::to_string(kMaxSunDiskSamples) + ", not " +
                                std::to_string(samples));
  }
}

}  // namespace

double sun_angular_radius(double distance_m) { return std::asin(std::min(1.0, kSunRadius_m / distance_m)); }

std::vector<Vec2> sun_disk_pattern(const SunDiskOptions& options) {
  check_samples(options.samples);
  const double d = static_cast<double>(options.samples);
  // The golden angle pi (3 - sqrt 5): consecutive points turn by it, so every run of consecutive
  // points (in particular the outermost ones) spreads evenly round the disk (three-gap theorem).
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const std::uint64_t seed_key = mix(options.seed);
  const double turn = 2.0 * std::numbers::pi * unit_interval(mix(seed_key));
  std::vector<Vec2> points;
  points.reserve(static_cast<size_t>(options.samples));
  for (int k = 0; k < options.samples; ++k) {
    // Stratum k: the annulus between radii sqrt(k / D) and sqrt((k + 1) / D), area 1/D of the disk.
    const double jitter = unit_interval(mix(seed_key ^ mix(static_cast<std::uint64_t>(k))));
    const double r = std::sqrt((k + jitter) / d);
    const double phi = turn + golden_angle * k;
    points.emplace_back(r * std::cos(phi), r * std::sin(phi));
  }
  return points;
}

void sun_disk_directions(const std::vector<Vec2>& pattern, const Vec3& centre, double alpha_rad,
                         std::vector<Vec3>& out) {
  const Vec3 c = centre.normalized();
  // Any basis of the plane normal to the centre would do; this one is a fixed function of the
  // centre (equal steps see equal directions) and a continuous one: it is built from one fixed
  // body direction, off every axis, so as the Sun moves over an orbit the pattern turns smoothly
  // with it. (Picking the axis of the smallest component instead re-bases the pattern whenever
  // that choice flips, which made time series jump by up to the pattern's error.) Only a Sun
  // within 1e-6 rad of that one direction falls back to a second one.
  static const Vec3 kReference = Vec3(0.3141592653589793, 0.5772156649015329, 0.7536).normalized();
  Vec3 e1 = c.cross(kReference);
  if (e1.squaredNorm() < 1e-12) e1 = c.cross(Vec3(-0.7536, 0.3141592653589793, 0.5772156649015329));
  e1.normalize();
  const Vec3 e2 = c.cross(e1);
  // 1 - cos(alpha) as 2 sin^2(alpha / 2): no cancellation for the real Sun's 4.6 mrad.
  const double half_sin = std::sin(0.5 * alpha_rad);
  const double cap_height = 2.0 * half_sin * half_sin;
  out.resize(pattern.size());
  for (size_t k = 0; k < pattern.size(); ++k) {
    const Vec2& p = pattern[k];
    const double r2 = p.squaredNorm();
    const double one_minus_cos = r2 * cap_height;
    const double cos_theta = 1.0 - one_minus_cos;
    const double sin_theta = std::sqrt(std::max(0.0, one_minus_cos * (2.0 - one_minus_cos)));
    const double r = std::sqrt(r2);
    const Vec3 across = r > 0.0 ? Vec3((p.x() / r) * e1 + (p.y() / r) * e2) : Vec3(e1);
    out[k] = (cos_theta * c + sin_theta * across).normalized();
  }
}

SunDiskSolver::SunDiskSolver(std::unique_ptr<ShadowSolver> inner, const Spacecraft& spacecraft,
                             const SunDiskOptions& options)
    : ShadowSolver(spacecraft), inner_(std::move(inner)), options_(options), pattern_(sun_disk_pattern(options)) {
  if (!inner_) throw std::invalid_argument("SunDiskSolver needs a solver to wrap");
  panel_normals_.reserve(spacecraft.panels.size());
  for (const Panel& p : spacecraft.panels) panel_normals_.push_back(p.normal());
  directions_.reserve(pattern_.size());
}

void SunDiskSolver::solve_lit_panels(const SolveStep& step, Illumination& out) {
  const BodyFrameState& state = step.state;
  // Full Earth eclipse: every direction is dark, and ShadowSolver::solve has set every panel so.
  if (!(state.sunlit_fraction > 0.0)) {
    directions_.clear();
    return;
  }
  // The inner solver solves for the full Sun: ShadowSolver::solve applies the Earth's penumbra to
  // the average, once. Copy-assigning the poses reuses capacity.
  direction_state_.sunlit_fraction = 1.0;
  direction_state_.panel_poses = state.panel_poses;
  direction_state_.sun_angular_radius_rad = 0.0;
  // A point Sun: nothing to average.
  if (!(state.sun_angular_radius_rad > 0.0)) {
    directions_.clear();
    direction_state_.sun_body = state.sun_body;
    inner_->solve(direction_state_, step.options, out);
    return;
  }
  sun_disk_directions(pattern_, state.sun_body, state.sun_angular_radius_rad, directions_);
  // ShadowSolver::solve has put each receiver's own centroid here: where an unlit receiver's stays.
  face_centroids_.resize(out.faces.size());
  for (size_t r = 0; r < out.faces.size(); ++r) face_centroids_[r] = out.faces[r].lit_centroid_m;
  for (size_t d = 0; d < directions_.size(); ++d) {
    direction_state_.sun_body = directions_[d];
    if (d == 0) {
      inner_->solve(direction_state_, step.options, out);
      continue;
    }
    if (d == 1) {
      // The lit centroids average weighted by lit area: carry first moments until the end.
      for (FaceIllumination& f : out.faces) f.lit_centroid_m *= f.lit_area_m2;
    }
    inner_->solve(direction_state_, step.options, scratch_);
    for (size_t p = 0; p < out.panels.size(); ++p) {
      PanelIllumination& sum = out.panels[p];
      const PanelIllumination& one = scratch_.panels[p];
      sum.shadow_area_m2 += one.shadow_area_m2;
      for (size_t c = 0; c < sum.cell_lit_fraction.size(); ++c) sum.cell_lit_fraction[c] += one.cell_lit_fraction[c];
    }
    for (size_t r = 0; r < out.faces.size(); ++r) {
      FaceIllumination& sum = out.faces[r];
      const FaceIllumination& one = scratch_.faces[r];
      sum.lit_centroid_m += one.lit_area_m2 * one.lit_centroid_m;
      sum.lit_area_m2 += one.lit_area_m2;
    }
  }

  // Every panel, not only those the disk's centre reaches: an edge-on panel sees part of the disk.
  const double weight = 1.0 / static_cast<double>(directions_.size());
  for (size_t p = 0; p < out.panels.size(); ++p) {
    PanelIllumination& result = out.panels[p];
    for (double& c : result.cell_lit_fraction) c *= weight;
    // Lit area and lit fraction are affine in the shadow area, so these are their averages too.
    finish_panel_result(result.shadow_area_m2 * weight, result);
    Vec3 normal = panel_normals_[p];
    if (!state.panel_poses.empty()) normal = state.panel_poses[p].linear() * normal;
    result.incidence_rad = angle_between(normal, state.sun_body);
  }
  for (FaceIllumination& f : out.faces) {
    if (directions_.size() > 1) {
      if (f.lit_area_m2 > 0.0) {  // the sum of the directions' lit areas
        f.lit_centroid_m /= f.lit_area_m2;
      } else {
        f.lit_centroid_m = face_centroids_[static_cast<size_t>(&f - out.faces.data())];
      }
    }
    f.lit_area_m2 *= weight;
    f.lit_fraction = f.area_m2 > 0 ? std::clamp(f.lit_area_m2 / f.area_m2, 0.0, 1.0) : 0.0;
    f.incidence_rad = angle_between(f.normal_body, state.sun_body);
  }
}

}  // namespace umbra

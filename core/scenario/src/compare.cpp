#include "umbra/scenario/compare.hpp"

#include "umbra/model/srp.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace umbra {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A cell fraction this close to 0 or 1 counts as a cell the boundary does not cross: the exact
// per-cell areas are accumulated in double over the boundary, so interior cells carry rounding of
// about 1e-15, far below this.
constexpr double kInteriorTolerance = 1e-9;

// A tolerance, not a bound: added to every derived bound, as a fraction of the panel's lit
// fraction range, of the receiver's area (its size for the centroid, the fully lit force and
// torque for the SRP). It absorbs rounding that the bounds do not model: the projection's shadow
// and lit polygons go through Clipper's integer grid (2^-40 of the plane's size, an area error
// below perimeter * 2^-41 * size, ~1e-12 of the area) and both solvers sum areas and moments in
// double. A panel or face with no boundary inside has a zero bound and would otherwise fail on the
// last bit. 1e-9 is three decades above that and far below any bound a shadow crossing a receiver
// produces at a usable density (tests/cross_validation_test.cpp's kLitSlack is the same figure).
constexpr double kRoundingRel = 1e-9;
// The centroid's tolerance, as a fraction of the receiver's size: not derived either. On the dish
// example's fully lit curved face groups (no boundary, so a zero bound) the rays' lit centroid
// differs from the exact one by up to 1.3e-8 of the group's size; 1e-7 is a decade above that.
constexpr double kCentroidRel = 1e-7;

struct FaceGeometry {
  std::vector<Triangle3> triangles;
  Vec3 normal = Vec3::UnitZ();
  double diameter = 0;     // of the receiver's bounding box: no two of its points are farther apart
  double longest_sub = 0;  // longest sub-triangle edge at the ray tracer's subdivision
};

FaceGeometry face_geometry(const Receiver& receiver, const std::vector<Panel>& posed, double density) {
  FaceGeometry g;
  receiver_geometry(receiver, posed, g.normal, g.triangles);
  Eigen::AlignedBox3d box;
  for (const Triangle3& t : g.triangles) {
    const double area = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
    const int n = triangle_subdivisions(area, density);
    const double edge = std::max({(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()});
    g.longest_sub = std::max(g.longest_sub, edge / n);
    for (const Vec3& p : t) box.extend(p);
  }
  if (!box.isEmpty()) g.diameter = box.diagonal().norm();
  return g;
}

// The lit centroid's error. Let L be the exact lit set of the receiver (area A, centroid c) and S
// the union of the sub-triangles whose sample the rays find lit. A sub-triangle's sample is its
// centroid and stands for its area, so the ray tracer's lit area and moment are exactly |S| and
// the integral of x over S: its centroid c' is S's centroid. S and L differ only inside
// sub-triangles that the exact boundary meets (a sub-triangle the boundary misses is wholly lit or
// wholly dark, its centroid with it), so |S ^ L| <= delta, the area bound, and every point of
// S ^ L lies in a sub-triangle that contains a boundary point: within h (the longest sub-triangle
// edge, which bounds its diameter) of a boundary segment, whose points are no farther from c than
// its farther endpoint (distance is convex): within R + h of c. About c, L's moment is zero, so
//   |S| (c' - c) = integral over S\L of (x - c) - integral over L\S of (x - c),
//   |c' - c| <= |S ^ L| (R + h) / |S| <= delta (R + h) / (A - delta)   when A > delta,
// since |S| >= |L| - |S ^ L|. Otherwise (and whenever it is smaller) both centroids lie in the
// receiver's convex hull (a solver that finds nothing lit reports the receiver's own centroid), so
// the receiver's diameter bounds their distance. The Earth's penumbra scales A, delta and |S| by
// the same fraction and leaves centroids where they are, so the ratio holds for the scaled values.
// Like the area bound it assumes each ray's verdict is the one of the line through its sample
// point (Embree's float rounding moves a verdict only within ~1e-6 of the spacecraft's size of the
// boundary, inside the sub-triangles counted; see tests/cross_validation_test.cpp).
double centroid_bound(double exact_lit, double delta, const Vec3& exact_centroid,
                      const std::vector<std::array<Vec3, 2>>& boundary, const FaceGeometry& g) {
  if (!(delta > 0.0)) return 0.0;
  double reach = 0.0;  // R
  for (const auto& seg : boundary)
    reach = std::max({reach, (seg[0] - exact_centroid).norm(), (seg[1] - exact_centroid).norm()});
  if (exact_lit > delta) return std::min(g.diameter, delta * (reach + g.longest_sub) / (exact_lit - delta));
  return g.diameter;
}

// The Earth's light on every panel side (EarthComparison): each direction of the source shaded
// alone by a projection solver of its own, whose exact boundary along that direction gives the
// rays' sub-triangle bound at the Earth grid's subdivision; the bounds add with the weights.
void compare_earth(const Spacecraft& spacecraft, const BodyFrameState& state, const CompareOptions& compare,
                   const std::vector<Receiver>& receivers, const std::vector<Panel>& posed,
                   const Illumination& by_ray, const Illumination& exact, Comparison& c) {
  struct Side {
    int receiver = -1;
    FaceGeometry geometry;
    std::vector<int> subdivisions;  // per triangle, the Earth grid's n
    double area = 0;
    BandIrradiance bound, unshadowed;
  };
  std::vector<Side> sides(2 * posed.size());
  for (size_t r = 0; r < receivers.size(); ++r) {
    const Receiver& receiver = receivers[r];
    if (receiver.kind == ReceiverKind::body_face) continue;
    Side& side = sides[2 * static_cast<size_t>(receiver.index) + (receiver.kind == ReceiverKind::panel_back ? 1 : 0)];
    side.receiver = static_cast<int>(r);
    side.geometry = face_geometry(receiver, posed, compare.earth_samples_per_m2);
    side.area = receiver.area_m2;
    for (const Triangle3& t : side.geometry.triangles) {
      const double area = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
      side.subdivisions.push_back(earth_subdivisions(area, compare.earth_samples_per_m2));
    }
  }
  ContourProjectionSolver along(spacecraft);
  BodyFrameState one = state;
  one.earth = {};
  one.sunlit_fraction = 1.0;
  const SolveOptions faces_only{false, true};
  Illumination scratch;
  for (const SourceDirection& d : state.earth.directions) {
    const double norm = d.direction.norm();
    if (!(d.weight.total_w_m2() > 0.0) || !(norm > 0.0) || !std::isfinite(norm)) continue;
    one.sun_body = d.direction / norm;
    along.solve(one, faces_only, scratch);
    const auto& boundaries = along.last_face_boundary();
    for (Side& side : sides) {
      const double cos_in = side.geometry.normal.dot(one.sun_body);
      if (side.receiver < 0 || !(cos_in > 0.0) || !(side.area > 0.0)) continue;
      side.unshadowed += cos_in * d.weight;
      const auto& boundary = boundaries[static_cast<size_t>(side.receiver)];
      if (boundary.empty()) continue;  // wholly lit or wholly shaded along d: every sample agrees
      double delta = 0.0;
      for (size_t t = 0; t < side.geometry.triangles.size(); ++t)
        delta += triangle_sample_area_bound(side.geometry.triangles[t], side.subdivisions[t], boundary);
      side.bound += (cos_in * std::min(1.0, delta / side.area)) * d.weight;
    }
  }
  for (size_t k = 0; k < posed.size(); ++k) {
    for (int back = 0; back < 2; ++back) {
      const Side& side = sides[2 * k + static_cast<size_t>(back)];
      EarthComparison e;
      e.name = by_ray.panels[k].name + (back ? ":back" : ":front");
      e.raytrace = back ? by_ray.panels[k].earth_back : by_ray.panels[k].earth_front;
      e.projection = back ? exact.panels[k].earth_back : exact.panels[k].earth_front;
      e.difference = e.raytrace + (-1.0) * e.projection;
      e.bound = side.bound;
      e.unshadowed = side.unshadowed;
      e.tolerance = kRoundingRel * side.unshadowed;
      c.earth.push_back(e);
    }
  }
}

}  // namespace

bool Comparison::within() const {
  for (const EarthComparison& e : earth) {
    if (!e.within()) return false;
  }
  for (const PanelComparison& p : panels) {
    if (!p.within()) return false;
  }
  for (const FaceComparison& f : faces) {
    if (!f.within()) return false;
  }
  return !srp || srp->within();
}

Comparison compare_solvers(const Spacecraft& spacecraft, const BodyFrameState& state, const CompareOptions& compare) {
  Comparison c;
  SolveOptions options;
  options.cells = true;
  options.faces = true;

  auto t0 = std::chrono::steady_clock::now();
  RaytraceOptions ray_options;
  ray_options.samples_per_cell = compare.samples_per_cell;
  ray_options.face_samples_per_m2 = compare.face_samples_per_m2;
  ray_options.earth_samples_per_m2 = compare.earth_samples_per_m2;
  EmbreeShadowSolver ray(spacecraft, ray_options);
  c.raytrace_setup_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  const Illumination by_ray = ray.solve(state, options);
  c.raytrace_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  ContourProjectionSolver projection(spacecraft);
  c.projection_setup_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  const Illumination exact = projection.solve(state, options);
  c.projection_ms = ms_since(t0);

  std::vector<Panel> posed;
  for (size_t p = 0; p < spacecraft.panels.size(); ++p) {
    const PanelIllumination& a = by_ray.panels[p];
    const PanelIllumination& b = exact.panels[p];
    PanelComparison pc;
    pc.name = a.name;
    pc.lit_raytrace = a.lit_fraction;
    pc.lit_projection = b.lit_fraction;
    pc.difference = a.lit_fraction - b.lit_fraction;
    // A panel the shadow covers exactly has a zero bound, and the projection's lit fraction may
    // still carry ~1e-13 of rounding from the union (found by the random bodies of the
    // cross-validation suite).
    pc.tolerance = kRoundingRel;
    const Panel panel =
        state.panel_poses.empty() ? spacecraft.panels[p] : spacecraft.panels[p].transformed(state.panel_poses[p]);
    posed.push_back(panel);
    pc.bound = raster_lit_fraction_bound(panel, compare.samples_per_cell,
                                         projection.last_shadow()[p].boundary_segments(panel));
    for (size_t k = 0; k < a.cell_lit_fraction.size(); ++k) {
      const double ex = b.cell_lit_fraction[k];
      pc.max_cell_difference = std::max(pc.max_cell_difference, std::abs(a.cell_lit_fraction[k] - ex));
      const bool interior = ex < kInteriorTolerance || ex > 1.0 - kInteriorTolerance;
      if (interior && std::abs(a.cell_lit_fraction[k] - std::round(ex)) > 0.0) ++pc.interior_mismatches;
    }
    c.panels.push_back(pc);
  }

  // The penumbra scales both solvers' lit areas (ShadowSolver::solve), so it scales the bound.
  const double sunlit = std::clamp(by_ray.sunlit_fraction, 0.0, 1.0);
  const std::vector<Receiver>& receivers = ray.receivers();
  const auto& boundaries = projection.last_face_boundary();
  std::vector<FaceGeometry> geometry;
  geometry.reserve(receivers.size());
  for (size_t r = 0; r < receivers.size(); ++r) {
    const FaceIllumination& a = by_ray.faces[r];
    const FaceIllumination& b = exact.faces[r];
    geometry.push_back(face_geometry(receivers[r], posed, compare.face_samples_per_m2));
    const FaceGeometry& g = geometry.back();
    static const std::vector<std::array<Vec3, 2>> kNone;
    const auto& boundary = r < boundaries.size() ? boundaries[r] : kNone;
    FaceComparison fc;
    fc.name = a.name;
    fc.area_m2 = a.area_m2;
    fc.raytrace_lit_m2 = a.lit_area_m2;
    fc.projection_lit_m2 = b.lit_area_m2;
    fc.difference_m2 = a.lit_area_m2 - b.lit_area_m2;
    double bound = 0.0;
    if (!boundary.empty()) {
      for (const Triangle3& t : g.triangles) {
        const double area = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
        bound += triangle_sample_area_bound(t, triangle_subdivisions(area, compare.face_samples_per_m2), boundary);
      }
    }
    fc.bound_m2 = sunlit * bound;
    fc.tolerance_m2 = kRoundingRel * fc.area_m2;
    fc.centroid_distance_m = (a.lit_centroid_m - b.lit_centroid_m).norm();
    // With the rounding allowance in the area: a receiver whose lit area is within it of zero by
    // either solver (a sliver at grazing light) has no centroid to compare, so its bound is its size.
    fc.centroid_bound_m =
        centroid_bound(b.lit_area_m2, fc.bound_m2 + fc.tolerance_m2, b.lit_centroid_m, boundary, g);
    fc.tolerance_m = kCentroidRel * g.diameter;
    c.faces.push_back(fc);
  }

  if (!state.earth.empty()) compare_earth(spacecraft, state, compare, receivers, posed, by_ray, exact, c);

  if (!spacecraft.srp) return c;
  if (!std::all_of(receivers.begin(), receivers.end(), [](const Receiver& r) { return r.optical.has_value(); }))
    return c;
  const Vec3 com = spacecraft.srp->center_of_mass_m;
  SpacecraftSrp srp_ray;
  SpacecraftSrp srp_exact;
  spacecraft_srp(receivers, by_ray, state.sun_body, compare.pressure_pa, com, srp_ray);
  spacecraft_srp(receivers, exact, state.sun_body, compare.pressure_pa, com, srp_exact);
  SrpComparison s;
  s.pressure_pa = compare.pressure_pa;
  s.raytrace_force_N = srp_ray.total.force_N;
  s.projection_force_N = srp_exact.total.force_N;
  s.raytrace_torque_Nm = srp_ray.total.torque_Nm;
  s.projection_torque_Nm = srp_exact.total.torque_Nm;
  s.force_difference_N = (s.raytrace_force_N - s.projection_force_N).norm();
  s.torque_difference_Nm = (s.raytrace_torque_Nm - s.projection_torque_Nm).norm();
  // Per receiver, F = A g with g = -P cos [(1 - rs) s + (2 rs cos + 2 rd / 3) n] the same for both
  // solvers (same normal, same Sun), so |F' - F| = |g| |A' - A| <= |g| delta. The torque about the
  // centre of mass o is (c - o) x F; with the rays' c', F':
  //   T' - T = (c - o) x (F' - F) + (c' - c) x F',
  //   |T' - T| <= |c - o| |g| delta + e (|F| + |g| delta),
  // e the centroid bound above. The totals are sums over receivers, so their bounds add. Both are
  // rigorous given the area and centroid bounds (and with them inherit their one assumption).
  const double norm = state.sun_body.norm();
  const Vec3 sun = norm > 0.0 && std::isfinite(norm) ? Vec3(state.sun_body / norm) : Vec3::Zero();
  double full_force = 0.0;   // every receiver facing the Sun fully lit: the scale of the rounding
  double lever = 0.0;        // the farthest receiver point from the centre of mass
  for (size_t r = 0; r < receivers.size(); ++r) {
    const FaceIllumination& b = exact.faces[r];
    const FaceComparison& fc = c.faces[r];
    for (const Triangle3& t : geometry[r].triangles)
      for (const Vec3& p : t) lever = std::max(lever, (p - com).norm());
    const double cos = b.normal_body.dot(sun);
    if (!(cos > 0.0)) continue;
    const OpticalProperties& o = *receivers[r].optical;
    const double g =
        compare.pressure_pa * cos * ((1.0 - o.specular) * sun + (2.0 * o.specular * cos + 2.0 * o.diffuse / 3.0) * b.normal_body).norm();
    const double force_bound = g * fc.bound_m2;
    const double exact_force = srp_exact.receivers[r] ? srp_exact.receivers[r]->force_N.norm() : 0.0;
    s.force_bound_N += force_bound;
    s.torque_bound_Nm +=
        (b.lit_centroid_m - com).norm() * force_bound + fc.centroid_bound_m * (exact_force + force_bound);
    full_force += g * fc.area_m2;
  }
  s.force_tolerance_N = kRoundingRel * full_force;
  s.torque_tolerance_Nm = kRoundingRel * full_force * lever;
  c.srp = s;
  return c;
}

}  // namespace umbra

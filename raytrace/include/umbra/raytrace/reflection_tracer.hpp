#pragma once
// Multiple reflections for solar radiation pressure: the light one surface of the spacecraft
// reflects, followed onto the others (bounces 2..N). The first bounce is whatever solver lit the
// receivers (exact with the projection, sampled with the rays): its lit areas and centroids, and its
// flat-plate force (srp.hpp), are taken as they are. The tracer starts where that light leaves:
// each receiver's lit points, sampled as the ray solver samples receivers, each standing for its
// share of the solver's lit area. From each, the specular part leaves along the mirror direction
// and the diffuse part along stratified Lambertian directions, through an Embree scene of the
// spacecraft; where a ray lands it pushes the surface it hits (incident_light_force), is partly
// absorbed, and what is reflected goes on (specular or diffuse, chosen in proportion) until the
// N-th bounce, after which it leaves. What misses the spacecraft leaves with its momentum.
//
// Embree stays behind this module's wall: this header includes none of it (pimpl).

#include "umbra/model/illumination.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/spacecraft.hpp"
#include "umbra/model/srp.hpp"

#include <iosfwd>
#include <memory>

namespace umbra {

struct ReflectionOptions {
  /// N >= 2: the interactions of light followed, the first (direct) one included; the light the
  /// N-th reflects is taken to leave. At most Limits::kMaxSrpBounces.
  int bounces = 2;
  /// Where reflected light leaves from: each receiver triangle cut into n x n sub-triangles with
  /// n^2 >= area * density (triangle_subdivisions(), receiver.hpp), one point at each centroid, as
  /// the ray solver's receiver samples. Scenarios use their solver.face_samples_per_m2.
  double samples_per_m2 = kDefaultFaceSamplesPerM2;
  /// m: the diffuse light leaving a point is m x m rays, one per cell of a stratified (jittered)
  /// grid of the Lambertian hemisphere. 1 ... 16.
  int diffuse_strata = 2;
};

std::ostream& operator<<(std::ostream& os, const ReflectionOptions& options);

/// Bound to one spacecraft: builds its Embree scenes once. Deterministic: every ray's directions
/// come from a hash of its path and bounce, rays are traced in fixed chunks and their results added
/// in ray order, so a trace is bit-identical for any number of threads. Not thread-safe (it poses
/// the panels and reuses scratch); use one per thread, as for a solver.
class ReflectionTracer {
 public:
  /// Throws InternalError for options out of range or if Embree fails.
  ReflectionTracer(const Spacecraft& spacecraft, const ReflectionOptions& options);
  ~ReflectionTracer();
  ReflectionTracer(const ReflectionTracer&) = delete;
  ReflectionTracer& operator=(const ReflectionTracer&) = delete;
  ReflectionTracer(ReflectionTracer&&) noexcept;
  ReflectionTracer& operator=(ReflectionTracer&&) noexcept;

  const ReflectionOptions& options() const;
  /// make_receivers() of the spacecraft: the order of `illumination.faces` and of the result.
  const std::vector<Receiver>& receivers() const;

  /// One step: `state` as solved (the Sun, the panel poses), `illumination` its result with
  /// SolveOptions::faces, `flux_w_m2` the solar flux at the spacecraft, torques about
  /// `center_of_mass`. Energy is conserved to rounding: out.absorbed_w + out.escaped_w ==
  /// out.reflected_w == the sum over receivers of (rs + rd) flux cos A_lit.
  void trace(const BodyFrameState& state, const Illumination& illumination, double flux_w_m2,
             const Vec3& center_of_mass, ReflectedSrp& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace umbra

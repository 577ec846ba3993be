#include "umbra/raytrace/reflection_tracer.hpp"

#include "internal/bounce_trace.hpp"
#include "internal/embree_handles.hpp"
#include "internal/face_trace.hpp"
#include "internal/lambertian.hpp"
#include "internal/ray_start.hpp"
#include "internal/spacecraft_geometry.hpp"
#include "internal/tile_kernel.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ostream>

namespace umbra {

using raytrace_internal::BounceHit;
using raytrace_internal::BounceRay;
using raytrace_internal::BounceScenes;
using raytrace_internal::EmbreeDevice;
using raytrace_internal::FaceBatch;
using raytrace_internal::FaceChunk;
using raytrace_internal::FaceTriangle;
using raytrace_internal::kBounceChunkRays;
using raytrace_internal::lambertian_direction;
using raytrace_internal::Packet;
using raytrace_internal::SpacecraftScenes;
using raytrace_internal::start_offset;
using raytrace_internal::tangent_basis;
using raytrace_internal::TraceSetup;
using raytrace_internal::uniform01;

namespace {

// Below this many rays, TBB's task overhead outweighs the work: trace on the caller.
constexpr std::size_t kSequentialRays = 4096;
// Source samples traced for the Sun per batch, and reflected rays followed per batch (whole
// bounces: a batch's rays go through every bounce before the next batch starts), so the scratch
// stays at tens of MB however large the spacecraft or the sample density.
constexpr std::size_t kMaxSourceBatchSamples = std::size_t{1} << 20;
constexpr std::size_t kMaxBounceBatchRays = std::size_t{1} << 18;
constexpr int kMaxDiffuseStrata = 16;

// The random numbers' draws: which of the two reflections a hit continues with, and the two
// coordinates of a Lambertian direction. Bounce 1 is the light leaving the source points.
constexpr std::uint32_t kDrawChoice = 0;
constexpr std::uint32_t kDrawU1 = 1;
constexpr std::uint32_t kDrawU2 = 2;

/// Where a ray landed, as the force model needs it.
struct Surface {
  int receiver = -1;                         ///< -1: no receiver (elsewhere)
  Vec3 normal = Vec3::UnitZ();               ///< the side it arrived on, unit, against the ray
  std::optional<OpticalProperties> optical;  ///< none: the light is absorbed
};

/// A triangle of the step's source receivers, with where its samples are in the step's order.
struct SourceTriangle {
  int receiver = 0;
  Triangle3 tri;
  double area_m2 = 0.0;
  int n = 1;
  Vec3 lift = Vec3::Zero();
  std::size_t first = 0;  ///< its first sample's index in the step
};

}  // namespace

struct ReflectionTracer::Impl {
  std::shared_ptr<EmbreeDevice> device;  // first member: destroyed last, after the scenes
  ReflectionOptions options;
  SpacecraftScenes scenes;
  std::vector<Receiver> receivers;
  // Body triangles back to receivers: per part, each mesh face's front receiver (-1: none), its
  // face normals, sidedness and optical properties; and each panel's front and back receiver.
  struct Part {
    std::vector<int> face_receiver;
    std::vector<Vec3> face_normal;
    bool two_sided = false;
    std::optional<OpticalProperties> optical;
  };
  std::vector<Part> parts;
  std::vector<unsigned> part_first;  // body_part_first_face: part p's faces start at part_first[p]
  std::vector<std::array<int, 2>> panel_receiver;
  // Per-step scratch, reused.
  std::vector<Triangle3> geometry;
  std::vector<SourceTriangle> sources;
  std::vector<std::size_t> source_first;  // receiver r's sources are [source_first[r], source_first[r + 1])
  std::vector<char> sample_lit;     // per source sample of the step
  std::vector<double> sampled_lit;  // per receiver: the lit samples' area [m^2]
  std::vector<Vec3> points;       // a source batch's samples
  std::vector<Vec3> leaving;      // one source triangle's samples, when its light is sent off
  std::vector<FaceTriangle> batch_triangles;
  std::vector<FaceChunk> chunks;
  std::vector<BounceRay> rays;
  std::vector<BounceRay> next;
  std::vector<BounceHit> hits;

  void trace_sources(const Vec3& sun);
  void trace_source_batch(const TraceSetup& setup, std::size_t batch_first);
  void emit(const Vec3& point, const Vec3& normal, const Vec3& sun, double cos, double energy_w,
            const OpticalProperties& optical, std::uint64_t& path, ReflectedSrp& out);
  void follow(const Vec3& com, ReflectedSrp& out);
  Surface surface_of(const BounceHit& hit, const Vec3& dir) const;
  BounceScenes bounce_scenes() const {
    BounceScenes s;
    s.body = scenes.body_scene.get();
    s.panels = scenes.panel_scene.get();
    s.through_body = static_cast<bool>(scenes.body);
    s.through_panels = !scenes.panels.current.empty();
    s.centre = scenes.centre;
    return s;
  }
};

ReflectionTracer::ReflectionTracer(const Spacecraft& spacecraft, const ReflectionOptions& options)
    : impl_(std::make_unique<Impl>()) {
  UMBRA_CHECK_OP(options.bounces, >=, 2);
  UMBRA_CHECK_OP(options.bounces, <=, Limits::kMaxSrpBounces);
  UMBRA_CHECK(options.samples_per_m2 > 0.0 && std::isfinite(options.samples_per_m2));
  UMBRA_CHECK_OP(options.diffuse_strata, >=, 1);
  UMBRA_CHECK_OP(options.diffuse_strata, <=, kMaxDiffuseStrata);
  Impl& m = *impl_;
  m.options = options;
  m.device = EmbreeDevice::shared();
  m.scenes = raytrace_internal::make_spacecraft_scenes(*m.device, spacecraft, "reflection tracer");
  m.receivers = make_receivers(spacecraft);
  m.part_first = raytrace_internal::body_part_first_face(spacecraft);
  m.parts.resize(spacecraft.parts.size());
  for (size_t p = 0; p < spacecraft.parts.size(); ++p) {
    const BodyPart& part = spacecraft.parts[p];
    m.parts[p].face_receiver.assign(part.mesh.faces().size(), -1);
    m.parts[p].face_normal = part.mesh.face_normals();
    m.parts[p].two_sided = part.two_sided;
    m.parts[p].optical = part.optical;
  }
  m.panel_receiver.assign(spacecraft.panels.size(), {-1, -1});
  for (size_t r = 0; r < m.receivers.size(); ++r) {
    const Receiver& rec = m.receivers[r];
    const auto index = static_cast<size_t>(rec.index);
    switch (rec.kind) {
      case ReceiverKind::body_face:
        // A two-sided part's :back (after its front: make_receivers) shares its front's faces;
        // a face maps to its front, and surface_of() turns to the back by the ray's side.
        if (rec.opposite >= 0 && static_cast<size_t>(rec.opposite) < r) break;
        for (int f : rec.faces) m.parts[index].face_receiver[static_cast<size_t>(f)] = static_cast<int>(r);
        break;
      case ReceiverKind::panel_front: m.panel_receiver[index][0] = static_cast<int>(r); break;
      case ReceiverKind::panel_back: m.panel_receiver[index][1] = static_cast<int>(r); break;
    }
  }
}

ReflectionTracer::~ReflectionTracer() = default;
ReflectionTracer::ReflectionTracer(ReflectionTracer&&) noexcept = default;
ReflectionTracer& ReflectionTracer::operator=(ReflectionTracer&&) noexcept = default;

const ReflectionOptions& ReflectionTracer::options() const { return impl_->options; }
const std::vector<Receiver>& ReflectionTracer::receivers() const { return impl_->receivers; }

Surface ReflectionTracer::Impl::surface_of(const BounceHit& hit, const Vec3& dir) const {
  Surface s;
  if (hit.panel >= 0) {
    const auto p = static_cast<size_t>(hit.panel);
    const Vec3 n = scenes.panels.current[p].normal();
    const bool front = dir.dot(n) < 0.0;
    s.receiver = panel_receiver[p][front ? 0 : 1];
    s.normal = front ? n : Vec3(-n);
    if (s.receiver >= 0) s.optical = receivers[static_cast<size_t>(s.receiver)].optical;
    return s;
  }
  // The part whose faces hold primitive `prim`: the last p with part_first[p] <= prim.
  const auto it = std::upper_bound(part_first.begin(), part_first.end() - 1, hit.prim);
  const auto p = static_cast<size_t>(it - part_first.begin()) - 1;
  const Part& part = parts[p];
  const auto f = static_cast<size_t>(hit.prim - part_first[p]);
  const Vec3& n = part.face_normal[f];
  const bool front = dir.dot(n) < 0.0;
  const int receiver = part.face_receiver[f];
  if (front) {
    s.receiver = receiver;
    s.normal = n;
    s.optical = part.optical;
  } else if (part.two_sided) {
    s.receiver = receiver >= 0 ? receivers[static_cast<size_t>(receiver)].opposite : -1;
    s.normal = -n;
    s.optical = part.optical;
  } else {
    // The back of a one-sided surface (an open mesh seen from behind, or a part's inside): no
    // receiver and no optical properties there, so the light is absorbed.
    s.normal = -n;
  }
  return s;
}

void ReflectionTracer::Impl::trace_source_batch(const TraceSetup& setup, std::size_t batch_first) {
  if (chunks.empty()) return;
  FaceBatch batch;
  batch.points = &points;
  batch.triangles = &batch_triangles;
  batch.centre = scenes.centre;
  batch.through_body = static_cast<bool>(scenes.body);
  batch.through_panels = !scenes.panels.current.empty();
  batch.sample_lit = sample_lit.data() + batch_first;
  auto trace = [&](size_t begin, size_t end) {
    Packet packet(setup.dir);
    for (size_t c = begin; c < end; ++c) raytrace_internal::trace_face_chunk(setup, batch, chunks[c], packet);
  };
  if (points.size() < kSequentialRays) {
    trace(0, chunks.size());
  } else {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks.size(), 4),
                      [&](const tbb::blocked_range<size_t>& range) { trace(range.begin(), range.end()); });
  }
  // As the solver sums them: chunk order, then triangle order.
  for (const FaceChunk& chunk : chunks) batch_triangles[static_cast<size_t>(chunk.triangle)].lit += chunk.lit;
  for (const FaceTriangle& t : batch_triangles) {
    const double n2 = static_cast<double>(t.n) * t.n;
    sampled_lit[static_cast<size_t>(t.receiver)] += t.area_m2 * static_cast<double>(t.lit) / n2;
  }
  points.clear();
  batch_triangles.clear();
  chunks.clear();
}

// Which source samples the Sun reaches: the ray solver's receiver rays, from the same points with
// the same lift (so with the rays the lit samples are the solver's own).
void ReflectionTracer::Impl::trace_sources(const Vec3& sun) {
  TraceSetup setup;
  setup.body = scenes.body_scene.get();
  setup.panels = scenes.panel_scene.get();
  setup.dir = {static_cast<float>(sun.x()), static_cast<float>(sun.y()), static_cast<float>(sun.z())};
  std::size_t total = 0;
  for (const SourceTriangle& s : sources) total = std::max(total, s.first + static_cast<size_t>(s.n) * s.n);
  sample_lit.assign(total, 0);
  points.clear();
  batch_triangles.clear();
  chunks.clear();
  std::size_t batch_first = 0;
  for (const SourceTriangle& s : sources) {
    const size_t count = static_cast<size_t>(s.n) * static_cast<size_t>(s.n);
    if (!points.empty() && points.size() + count > kMaxSourceBatchSamples) {
      trace_source_batch(setup, batch_first);
      batch_first = s.first;
    }
    FaceTriangle t;
    t.receiver = s.receiver;
    t.area_m2 = s.area_m2;
    t.n = s.n;
    t.lift = s.lift;
    t.first = points.size();
    triangle_samples(s.tri, s.n, points);
    raytrace_internal::add_face_chunks(static_cast<int>(batch_triangles.size()), t.first, count, chunks);
    batch_triangles.push_back(t);
  }
  trace_source_batch(setup, batch_first);
}

// The light a lit point reflects, `energy_w` [W] of sunlight arriving on it: the specular part as
// one mirror ray, the diffuse part as m x m stratified Lambertian rays of equal power.
void ReflectionTracer::Impl::emit(const Vec3& point, const Vec3& normal, const Vec3& sun, double cos,
                                  double energy_w, const OpticalProperties& optical, std::uint64_t& path,
                                  ReflectedSrp& out) {
  const double lift = scenes.origin_offset_m;
  const double extent = scenes.extent_m;
  if (optical.specular > 0.0) {
    BounceRay ray;
    ray.dir = (2.0 * cos * normal - sun).normalized();
    ray.origin = point + start_offset(normal, ray.dir, lift, extent);
    ray.power_w = optical.specular * energy_w;
    ray.path = path++;
    out.reflected_w += ray.power_w;
    rays.push_back(ray);
  }
  if (optical.diffuse > 0.0) {
    const int m = options.diffuse_strata;
    const double power = optical.diffuse * energy_w / (static_cast<double>(m) * m);
    Vec3 t1, t2;
    tangent_basis(normal, t1, t2);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        BounceRay ray;
        ray.path = path++;
        const double u1 = (a + uniform01(ray.path, 1, kDrawU1)) / m;
        const double u2 = (b + uniform01(ray.path, 1, kDrawU2)) / m;
        ray.dir = lambertian_direction(normal, t1, t2, u1, u2);
        ray.origin = point + start_offset(normal, ray.dir, lift, extent);
        ray.power_w = power;
        out.reflected_w += power;
        rays.push_back(ray);
      }
    }
  }
}

// Bounces 2..N of the rays in hand: traced in parallel, then, in ray order, each hit's force,
// torque and absorption added and its reflection sent on.
void ReflectionTracer::Impl::follow(const Vec3& com, ReflectedSrp& out) {
  const BounceScenes bs = bounce_scenes();
  const double lift = scenes.origin_offset_m;
  const double extent = scenes.extent_m;
  for (int bounce = 2; bounce <= options.bounces && !rays.empty(); ++bounce) {
    hits.resize(rays.size());
    const size_t chunk_count = (rays.size() + kBounceChunkRays - 1) / kBounceChunkRays;
    auto trace = [&](size_t begin, size_t end) {
      for (size_t c = begin; c < end; ++c) {
        raytrace_internal::trace_bounce_chunk(bs, rays, c * kBounceChunkRays,
                                              std::min(rays.size(), (c + 1) * kBounceChunkRays), hits);
      }
    };
    if (rays.size() < kSequentialRays) {
      trace(0, chunk_count);
    } else {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, chunk_count, 4),
                        [&](const tbb::blocked_range<size_t>& range) { trace(range.begin(), range.end()); });
    }
    out.rays += static_cast<long long>(rays.size());
    next.clear();
    const bool last = bounce == options.bounces;
    for (size_t i = 0; i < rays.size(); ++i) {
      const BounceRay& ray = rays[i];
      const BounceHit& hit = hits[i];
      if (hit.t < 0.0f) {
        out.escaped_w += ray.power_w;
        continue;
      }
      const Surface s = surface_of(hit, ray.dir);
      const OpticalProperties optical = s.optical.value_or(OpticalProperties{});
      const Vec3 at = ray.origin + static_cast<double>(hit.t) * ray.dir;
      SrpForce f;
      f.force_N = incident_light_force(ray.power_w, ray.dir, s.normal, optical);
      f.torque_Nm = (at - com).cross(f.force_N);
      const double reflected = (optical.specular + optical.diffuse) * ray.power_w;
      const double absorbed = ray.power_w - reflected;
      out.absorbed_w += absorbed;
      if (s.receiver >= 0) {
        ReflectedSrp::Received& r = out.receivers[static_cast<size_t>(s.receiver)];
        r.force.force_N += f.force_N;
        r.force.torque_Nm += f.torque_Nm;
        r.absorbed_w += absorbed;
        r.absorbed_moment_wm += absorbed * at;
      } else {
        out.elsewhere.force_N += f.force_N;
        out.elsewhere.torque_Nm += f.torque_Nm;
      }
      if (!(reflected > 0.0)) continue;
      if (last) {
        out.escaped_w += reflected;  // the N-th reflection leaves; its recoil is in f
        continue;
      }
      // One ray goes on with all the reflected power, specular or diffuse with probability in
      // proportion to rs and rd: the energy is carried exactly, and the force, which the
      // surface's expected recoil already gives (f), does not depend on the choice.
      const double cos = -ray.dir.dot(s.normal);
      BounceRay on;
      on.path = ray.path;
      on.power_w = reflected;
      const auto b = static_cast<std::uint32_t>(bounce);
      if (uniform01(ray.path, b, kDrawChoice) * (optical.specular + optical.diffuse) < optical.specular) {
        on.dir = (ray.dir + 2.0 * cos * s.normal).normalized();
      } else {
        Vec3 t1, t2;
        tangent_basis(s.normal, t1, t2);
        on.dir = lambertian_direction(s.normal, t1, t2, uniform01(ray.path, b, kDrawU1), uniform01(ray.path, b, kDrawU2));
      }
      on.origin = at + start_offset(s.normal, on.dir, lift, extent);
      next.push_back(on);
    }
    std::swap(rays, next);
  }
  rays.clear();
}

void ReflectionTracer::trace(const BodyFrameState& state, const Illumination& illumination, double flux_w_m2,
                             const Vec3& center_of_mass, ReflectedSrp& out) {
  Impl& m = *impl_;
  UMBRA_CHECK_OP(illumination.faces.size(), ==, m.receivers.size());
  out = ReflectedSrp{};
  out.receivers.assign(m.receivers.size(), ReflectedSrp::Received{});
  if (m.scenes.panels.apply(state.panel_poses, m.scenes.centre)) {
    rtcCommitScene(m.scenes.panel_scene.get());
    m.device->check("rtcCommitScene (reflection tracer panel poses)");
  }
  const double norm = state.sun_body.norm();
  if (!(norm > 0.0) || !std::isfinite(norm) || !(flux_w_m2 > 0.0)) return;
  const Vec3 sun = state.sun_body / norm;

  // The sources: every receiver that reflects some of the light it receives, with its triangles
  // at the step's pose (sources[first[r], first[r + 1]) are receiver r's).
  const auto reflects = [&](size_t r) {
    const Receiver& rec = m.receivers[r];
    const FaceIllumination& face = illumination.faces[r];
    return rec.optical && rec.optical->specular + rec.optical->diffuse > 0.0 && face.lit_area_m2 > 0.0 &&
           face.normal_body.dot(sun) > 0.0;
  };
  m.sources.clear();
  m.source_first.assign(m.receivers.size() + 1, 0);
  m.sampled_lit.assign(m.receivers.size(), 0.0);
  std::size_t samples = 0;
  for (size_t r = 0; r < m.receivers.size(); ++r) {
    m.source_first[r] = m.sources.size();
    if (!reflects(r)) continue;
    Vec3 normal;
    receiver_geometry(m.receivers[r], m.scenes.panels.current, normal, m.geometry);
    const Vec3 lift = start_offset(normal, sun, m.scenes.origin_offset_m, m.scenes.extent_m);
    for (const Triangle3& tri : m.geometry) {
      const double area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).norm();
      if (!(area > 0.0)) continue;
      SourceTriangle s;
      s.receiver = static_cast<int>(r);
      s.tri = tri;
      s.area_m2 = area;
      s.n = triangle_subdivisions(area, m.options.samples_per_m2);
      s.lift = lift;
      s.first = samples;
      samples += static_cast<size_t>(s.n) * static_cast<size_t>(s.n);
      m.sources.push_back(s);
    }
  }
  m.source_first[m.receivers.size()] = m.sources.size();
  m.trace_sources(sun);
  out.source_rays = static_cast<long long>(m.sample_lit.size());

  // The reflected light, leaving each lit sample with its share of the solver's lit area (which
  // carries the exact polygon, the Earth's penumbra and the solar disk); a receiver the solver
  // finds lit where no sample is leaves from its lit centroid.
  std::uint64_t path = 0;
  for (size_t r = 0; r < m.receivers.size(); ++r) {
    if (!reflects(r)) continue;
    const FaceIllumination& face = illumination.faces[r];
    const OpticalProperties& optical = *m.receivers[r].optical;
    const double cos = face.normal_body.dot(sun);
    const double sampled = m.sampled_lit[r];
    if (!(sampled > 0.0)) {
      m.emit(face.lit_centroid_m, face.normal_body, sun, cos, flux_w_m2 * cos * face.lit_area_m2, optical, path, out);
    } else {
      const double scale = face.lit_area_m2 / sampled;
      for (size_t k = m.source_first[r]; k < m.source_first[r + 1]; ++k) {
        const SourceTriangle& s = m.sources[k];
        m.leaving.clear();
        triangle_samples(s.tri, s.n, m.leaving);
        const double weight = s.area_m2 / (static_cast<double>(s.n) * s.n) * scale;
        for (size_t j = 0; j < m.leaving.size(); ++j) {
          if (m.sample_lit[s.first + j]) {
            m.emit(m.leaving[j], face.normal_body, sun, cos, flux_w_m2 * cos * weight, optical, path, out);
          }
        }
        if (m.rays.size() >= kMaxBounceBatchRays) m.follow(center_of_mass, out);
      }
    }
    if (m.rays.size() >= kMaxBounceBatchRays) m.follow(center_of_mass, out);
  }
  m.follow(center_of_mass, out);
}

std::ostream& operator<<(std::ostream& os, const ReflectionOptions& options) {
  return os << "ReflectionOptions{bounces=" << options.bounces << ", samples_per_m2=" << options.samples_per_m2
            << ", diffuse_strata=" << options.diffuse_strata << "}";
}

}  // namespace umbra

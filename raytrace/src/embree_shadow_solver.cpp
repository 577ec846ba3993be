#include "umbra/raytrace/embree_shadow_solver.hpp"

#include "internal/adaptive_trace.hpp"
#include "internal/embree_handles.hpp"
#include "internal/face_trace.hpp"
#include "internal/ray_start.hpp"
#include "internal/spacecraft_geometry.hpp"
#include "internal/tile_kernel.hpp"
#include "umbra/model/error.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <ostream>

namespace umbra {

using raytrace_internal::AdaptiveScratch;
using raytrace_internal::CellRange;
using raytrace_internal::EmbreeDevice;
using raytrace_internal::FaceBatch;
using raytrace_internal::FaceChunk;
using raytrace_internal::FaceTriangle;
using raytrace_internal::GeometryHandle;
using raytrace_internal::kFaceChunkSamples;
using raytrace_internal::kOriginOffsetRel;
using raytrace_internal::kPacketSize;
using raytrace_internal::kTileSide;
using raytrace_internal::lane_i;
using raytrace_internal::lane_j;
using raytrace_internal::make_body_geometry;
using raytrace_internal::make_panel_geometry;
using raytrace_internal::Packet;
using raytrace_internal::PanelJob;
using raytrace_internal::PosedPanels;
using raytrace_internal::SceneHandle;
using raytrace_internal::start_offset;
using raytrace_internal::trace_adaptive;
using raytrace_internal::trace_tiles;
using raytrace_internal::TraceSetup;

namespace {

// Largest k the kernel accepts: a tile's 16 k^2 sample counts must fit an int with room to spare.
// The scenario reader enforces the user-facing limit (Limits::kMaxSamplesPerCell, 16, in
// umbra/model/limits.hpp); this one only guards the kernel's arithmetic, for callers that build
// RaytraceOptions themselves.
constexpr int kMaxSamplesPerCell = 256;
// Adaptive lattice pitch limits [cells]; the pitch is a multiple of the tile side so that a block
// is made of whole tiles and is traced by the very kernel of the full mode.
constexpr int kMinAdaptiveSpacing = kTileSide;
constexpr int kMaxAdaptiveSpacing = 1024;

// Relative safety margin of the culling of rays that cannot reach an occluder (cull_range()).
constexpr double kCullMarginRel = 1e-5;
// The occluders that may shade some receiver points (target_shaders): the scenes their rays need.
constexpr int kBodyShades = 1;
constexpr int kPanelsShade = 2;

// Below this many rays in a step, TBB's task overhead outweighs the work: trace on the caller.
constexpr long long kSequentialRays = 4096;
// Fewest rays handed to one TBB task, so that scheduling stays a small fraction of the time.
constexpr long long kMinRaysPerTask = 1024;
// Receiver samples are traced in batches of at most this many (whole triangles; a larger triangle
// is a batch of its own), so their scratch stays at ~24 MB however large the spacecraft.
constexpr std::size_t kMaxFaceBatchSamples = std::size_t{1} << 20;

/// Where, on `target`, a point x lands when it is moved along the Sun down to the panel's plane:
/// the (s, t) of the ray, through a cell centre, that passes through x. The map is affine, so
/// the landing of a convex set is the hull of its vertices' landings.
Vec2 landing(const Panel& target, const Vec3& x, const Vec3& sun, double n_sun) {
  const double h = target.normal().dot(x - target.origin_m);
  return target.coordinates(x - (h / n_sun) * sun);
}

/// The cells of `target` whose rays can reach anything inside the bounding box of `points`'s
/// landings, grown by `margin` [m]; with `clip`, only the part of the convex polygon `points`
/// above the rays' starting height counts (rays only climb). Conservative: a cell outside is never
/// blocked by what the points span, a cell inside may or may not be.
CellRange cull_range(const Panel& target, const Vec3* points, int count, bool clip, const Vec3& sun, double lift,
                     double margin) {
  const Vec3 n = target.normal();
  const double n_sun = n.dot(sun);
  std::array<Vec3, 16> kept;
  int kept_count = 0;
  if (clip) {
    // Sutherland-Hodgman against height >= lift - margin: a convex n-gon keeps at most n + 1 vertices.
    auto height = [&](const Vec3& x) { return n.dot(x - target.origin_m) - lift + margin; };
    for (int c = 0; c < count; ++c) {
      const Vec3& a = points[c];
      const Vec3& b = points[(c + 1) % count];
      const double ha = height(a);
      const double hb = height(b);
      if (ha >= 0) kept[kept_count++] = a;
      if ((ha >= 0) != (hb >= 0)) kept[kept_count++] = a + (ha / (ha - hb)) * (b - a);
    }
  } else {
    for (int c = 0; c < count; ++c) kept[kept_count++] = points[c];
  }
  CellRange range;  // empty
  if (kept_count == 0) return range;
  Eigen::AlignedBox2d box;
  for (int c = 0; c < kept_count; ++c) box.extend(landing(target, kept[c], sun, n_sun));
  const double hu = target.cell_length_m();
  const double hv = target.cell_width_m();
  // Cell i covers s in [i hu, (i + 1) hu]; clamped in double first, so that a huge or non-finite
  // landing (a grazing Sun) selects the whole panel instead of overflowing an int.
  auto first = [](double lo, double pitch, int cells) {
    const double c = std::floor(lo / pitch);
    return std::isnan(c) ? 0 : static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cells)));
  };
  auto last = [](double hi, double pitch, int cells) {
    const double c = std::floor(hi / pitch);
    return std::isnan(c) ? cells - 1 : static_cast<int>(std::clamp(c, -1.0, static_cast<double>(cells - 1)));
  };
  range.i_lo = first(box.min().x() - margin, hu, target.cells_u);
  range.i_hi = last(box.max().x() + margin, hu, target.cells_u);
  range.j_lo = first(box.min().y() - margin, hv, target.cells_v);
  range.j_hi = last(box.max().y() + margin, hv, target.cells_v);
  return range;
}

/// The smallest range holding both.
CellRange merge(const CellRange& a, const CellRange& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.i_lo, b.i_lo), std::max(a.i_hi, b.i_hi), std::min(a.j_lo, b.j_lo), std::max(a.j_hi, b.j_hi)};
}

}  // namespace

struct EmbreeShadowSolver::Impl {
  std::shared_ptr<EmbreeDevice> device;  // first member: destroyed last, after the scenes
  RaytraceOptions options;
  Vec3 centre = Vec3::Zero();          // spacecraft bounding-box centre, body frame [m]
  double origin_offset_m = 0;          // see kOriginOffsetRel
  double extent_m = 0;                 // largest extent of the spacecraft's box [m]
  std::array<Vec3, 8> body_corners{};  // the body's bounding box, body frame [m]
  SceneHandle body_scene;
  SceneHandle panel_scene;
  bool has_body = false;
  GeometryHandle body;
  PosedPanels panels;  // current: the poses of the last solve()
  long long last_rays = 0;
  // Per-step scratch, reused so that a step allocates nothing once sizes have settled.
  std::vector<PanelJob> jobs;
  AdaptiveScratch adaptive;
  // The occluders of one receiver seen along one direction, for receiver_can_be_shaded's test.
  struct OccluderImages {
    Vec3 normal = Vec3::UnitZ();
    Vec3 sun = Vec3::UnitZ();
    double n_sun = 1;
    Vec3 u = Vec3::UnitX(), v = Vec3::UnitY();
    std::vector<Eigen::AlignedBox2d> box;  // per occluder: the box of its corners' images
    std::vector<double> top;               // per occluder: its highest corner along normal
    std::size_t parts = 0;                 // the first `parts` occluders are body parts, then panels
    // image(x) = (x . wu, x . wv): the map is linear, so a box's images fill the box of centre
    // image(c) and half-widths |wu| . h, |wv| . h (box_can_shade).
    Vec3 wu = Vec3::UnitX(), wv = Vec3::UnitY();
    // x moved along sun onto the plane through the origin with this normal, in (u, v).
    Vec2 image(const Vec3& x) const {
      const Vec3 p = x - (x.dot(normal) / n_sun) * sun;
      return Vec2(p.dot(u), p.dot(v));
    }
  };
  // Receivers: the current batch's samples, triangles and chunks, and per receiver its running
  // totals (shadowed area, sampled lit area and its moment) over the step's batches.
  long long last_face_rays = 0;
  std::vector<Triangle3> face_geometry;
  std::vector<Vec3> face_points;
  std::vector<FaceTriangle> face_triangles;
  std::vector<FaceChunk> face_chunks;
  std::vector<double> face_shadow_m2;
  std::vector<double> face_lit_m2;
  std::vector<Vec3> face_moment;
  std::vector<char> face_culled;  // per receiver: no occluder can reach it, no ray traced
  OccluderImages face_images;     // the receiver being culled's occluders along the Sun
  // Per body part: its bounding box's corners and whether it is convex (a convex part cannot
  // shade its own faces), for receiver_can_be_shaded().
  std::vector<std::array<Vec3, 8>> part_corners;
  std::vector<char> part_convex;

  void apply_poses(const std::vector<Eigen::Isometry3d>& poses);
  void solve_faces(const SolveStep& step, const TraceSetup& setup, Illumination& out);
  void add_face_triangle(int receiver, const Triangle3& tri, const Vec3& lift, const TraceSetup& setup);
  bool receiver_can_be_shaded(const Receiver& receiver, const Vec3& normal, const std::vector<Triangle3>& triangles,
                              const std::vector<Panel>& posed, const Vec3& sun, OccluderImages& images) const;
  void occluder_images(const Receiver& receiver, const Vec3& normal, const std::vector<Panel>& posed,
                       const Vec3& sun, OccluderImages& out) const;
  template <class ForEachPoint>
  bool images_can_shade(const OccluderImages& images, const ForEachPoint& for_each_point) const;
  int box_shaders(const OccluderImages& images, const Eigen::AlignedBox3d& box) const;
  int target_shaders(const OccluderImages& images, Eigen::AlignedBox2d target, double lowest) const;
  void trace_face_batch(const TraceSetup& setup);
  // The samples and triangles traced through this spacecraft's scenes (body and panels as posed).
  FaceBatch face_batch(const std::vector<Vec3>& points, const std::vector<FaceTriangle>& triangles) const {
    FaceBatch batch;
    batch.points = &points;
    batch.triangles = &triangles;
    batch.centre = centre;
    batch.through_body = has_body;
    batch.through_panels = !panels.current.empty();
    return batch;
  }

  // The Earth's light: every receiver's geometry and normal at the step's pose, its triangles'
  // samples on the Earth's grid (earth_samples_per_m2) with their chunks, and per direction and
  // triangle the unblocked samples.
  long long last_earth_rays = 0;
  std::vector<std::vector<Triangle3>> earth_geometry;
  std::vector<Vec3> earth_normal;
  std::vector<Vec3> earth_points;
  std::vector<FaceTriangle> earth_triangles;
  std::vector<FaceChunk> earth_chunks;
  std::vector<std::size_t> earth_first_triangle;  // per receiver, and one past the last
  std::vector<std::size_t> earth_first_chunk;     // per triangle, and one past the last
  std::vector<Eigen::AlignedBox3d> earth_chunk_box;  // per chunk: the box of its samples
  std::vector<long long> earth_lit;               // direction-major: [i * triangles + t]
  std::vector<long long> earth_rays;              // per direction
  std::vector<BandIrradiance> earth_sum;          // per receiver
  void solve_earth(const SolveStep& step, const std::vector<Receiver>& receivers, const TraceSetup& sun_setup,
                   Illumination& out);
  void trace_earth_direction(const SolveStep& step, const std::vector<Receiver>& receivers,
                             const TraceSetup& sun_setup, std::size_t i);
};

// One direction of the Earth's source: each receiver in front of which it lies is traced (or
// found out of every occluder's reach, then lit whole) on its Earth samples. Writes only row i of
// earth_lit and earth_rays, and depends only on its arguments: any thread may take any direction.
void EmbreeShadowSolver::Impl::trace_earth_direction(const SolveStep& step, const std::vector<Receiver>& receivers,
                                                     const TraceSetup& sun_setup, std::size_t i) {
  const SourceDirection& source = step.state.earth.directions[i];
  const std::size_t triangle_count = earth_triangles.size();
  long long* lit = earth_lit.data() + i * triangle_count;
  const double norm = source.direction.norm();
  if (!(source.weight.total_w_m2() > 0.0) || !(norm > 0.0) || !std::isfinite(norm)) return;
  const Vec3 d = source.direction / norm;
  TraceSetup setup = sun_setup;
  setup.dir = {static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z())};
  Packet packet(setup.dir);
  std::vector<FaceTriangle> one(1);  // the triangle being traced, with this direction's lift
  FaceBatch batch = face_batch(earth_points, one);
  batch.sum_points = false;  // the lit counts alone make the Earth's light
  OccluderImages images;
  for (std::size_t r = 0; r < receivers.size(); ++r) {
    if (!(earth_normal[r].dot(d) > 0.0)) continue;  // below the receiving side's plane: nothing
    const std::size_t t0 = earth_first_triangle[r];
    const std::size_t t1 = earth_first_triangle[r + 1];
    if (options.cull &&
        !receiver_can_be_shaded(receivers[r], earth_normal[r], earth_geometry[r], step.panels, d, images)) {
      for (std::size_t t = t0; t < t1; ++t) lit[t] = static_cast<long long>(earth_triangles[t].n) * earth_triangles[t].n;
      continue;
    }
    const Vec3 lift = start_offset(earth_normal[r], d, origin_offset_m, extent_m);
    for (std::size_t t = t0; t < t1; ++t) {
      one[0] = earth_triangles[t];
      one[0].lift = lift;
      long long unblocked = 0;
      for (std::size_t c = earth_first_chunk[t]; c < earth_first_chunk[t + 1]; ++c) {
        FaceChunk chunk = earth_chunks[c];
        const Eigen::AlignedBox3d& box = earth_chunk_box[c];
        // A packet of samples out of every occluder's reach is lit without Embree, as its rays
        // would find it (the receivers' cull, on the box of the packet's samples).
        // Its rays go only through the scenes that can block them: through no other they are
        // unblocked, as they would be found there.
        const int shaders = options.cull ? box_shaders(images, box) : kBodyShades | kPanelsShade;
        if (shaders == 0) {
          unblocked += static_cast<long long>(chunk.end - chunk.begin);
          continue;
        }
        batch.through_body = has_body && (shaders & kBodyShades) != 0;
        batch.through_panels = !panels.current.empty() && (shaders & kPanelsShade) != 0;
        chunk.triangle = 0;
        raytrace_internal::trace_face_chunk(setup, batch, chunk, packet);
        unblocked += chunk.lit;
        earth_rays[i] += static_cast<long long>(chunk.end - chunk.begin);
      }
      lit[t] = unblocked;
    }
  }
}

void EmbreeShadowSolver::Impl::solve_earth(const SolveStep& step, const std::vector<Receiver>& receivers,
                                           const TraceSetup& sun_setup, Illumination& out) {
  last_earth_rays = 0;
  const DirectionalSource& source = step.state.earth;
  if (source.empty()) return;  // prepare_*_result() left every earth_* at zero
  const std::size_t count = receivers.size();
  earth_geometry.resize(count);
  earth_normal.resize(count);
  earth_points.clear();
  earth_triangles.clear();
  earth_chunks.clear();
  earth_first_triangle.assign(count + 1, 0);
  earth_first_chunk.clear();
  for (std::size_t r = 0; r < count; ++r) {
    receiver_geometry(receivers[r], step.panels, earth_normal[r], earth_geometry[r]);
    earth_first_triangle[r] = earth_triangles.size();
    for (const Triangle3& tri : earth_geometry[r]) {
      const double area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).norm();
      if (!(area > 0.0)) continue;
      FaceTriangle t;
      t.receiver = static_cast<int>(r);
      t.area_m2 = area;
      t.n = earth_subdivisions(area, options.earth_samples_per_m2);
      t.first = earth_points.size();
      triangle_samples(tri, t.n, earth_points);
      earth_first_chunk.push_back(earth_chunks.size());
      raytrace_internal::add_face_chunks(static_cast<int>(earth_triangles.size()), t.first,
                                         static_cast<std::size_t>(t.n) * static_cast<std::size_t>(t.n), earth_chunks,
                                         static_cast<std::size_t>(kPacketSize));
      earth_triangles.push_back(t);
    }
  }
  earth_first_triangle[count] = earth_triangles.size();
  earth_first_chunk.push_back(earth_chunks.size());
  earth_chunk_box.resize(earth_chunks.size());
  for (std::size_t c = 0; c < earth_chunks.size(); ++c) {
    Eigen::AlignedBox3d& box = earth_chunk_box[c];
    box.setEmpty();
    for (std::size_t k = earth_chunks[c].begin; k < earth_chunks[c].end; ++k) box.extend(earth_points[k]);
  }
  const std::size_t directions = source.directions.size();
  earth_lit.assign(directions * earth_triangles.size(), 0);
  earth_rays.assign(directions, 0);
  const auto per_direction = static_cast<long long>(std::max<std::size_t>(1, earth_points.size()));
  if (per_direction * static_cast<long long>(directions) < kSequentialRays) {
    for (std::size_t i = 0; i < directions; ++i) trace_earth_direction(step, receivers, sun_setup, i);
  } else {
    const auto grain = static_cast<std::size_t>(std::max(1LL, kMinRaysPerTask / per_direction));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, directions, grain), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i < range.end(); ++i) trace_earth_direction(step, receivers, sun_setup, i);
    });
  }
  // Summed in direction order, then triangle order: the same additions for any thread count.
  earth_sum.assign(count, BandIrradiance{});
  for (std::size_t i = 0; i < directions; ++i) {
    const SourceDirection& sd = source.directions[i];
    last_earth_rays += earth_rays[i];
    const double norm = sd.direction.norm();
    if (!(sd.weight.total_w_m2() > 0.0) || !(norm > 0.0) || !std::isfinite(norm)) continue;
    const Vec3 d = sd.direction / norm;
    const long long* lit = earth_lit.data() + i * earth_triangles.size();
    for (std::size_t r = 0; r < count; ++r) {
      const double cos_in = earth_normal[r].dot(d);
      if (!(cos_in > 0.0) || !(receivers[r].area_m2 > 0.0)) continue;
      double lit_m2 = 0.0;
      for (std::size_t t = earth_first_triangle[r]; t < earth_first_triangle[r + 1]; ++t) {
        const FaceTriangle& tri = earth_triangles[t];
        lit_m2 += tri.area_m2 * static_cast<double>(lit[t]) / (static_cast<double>(tri.n) * tri.n);
      }
      earth_sum[r] += (cos_in * std::min(lit_m2 / receivers[r].area_m2, 1.0)) * sd.weight;
    }
  }
  for (std::size_t r = 0; r < count; ++r) {
    const Receiver& receiver = receivers[r];
    if (receiver.kind == ReceiverKind::panel_front) out.panels[static_cast<std::size_t>(receiver.index)].earth_front = earth_sum[r];
    if (receiver.kind == ReceiverKind::panel_back) out.panels[static_cast<std::size_t>(receiver.index)].earth_back = earth_sum[r];
    if (step.options.faces) out.faces[r].earth = earth_sum[r];
  }
}

void EmbreeShadowSolver::Impl::apply_poses(const std::vector<Eigen::Isometry3d>& poses) {
  if (panels.apply(poses, centre)) {
    // Only the panel scene (two triangles per panel) is rebuilt; the body's scene is untouched.
    rtcCommitScene(panel_scene.get());
    device->check("rtcCommitScene (panel poses)");
  }
}

void EmbreeShadowSolver::Impl::solve_faces(const SolveStep& step, const TraceSetup& setup, Illumination& out) {
  const size_t count = step.receivers.size();
  face_shadow_m2.assign(count, 0.0);
  face_lit_m2.assign(count, 0.0);
  face_moment.assign(count, Vec3::Zero());
  face_culled.assign(count, 0);
  last_face_rays = 0;
  face_points.clear();
  face_triangles.clear();
  face_chunks.clear();
  for (size_t r = 0; r < count; ++r) {
    if (!step.face_lit[r]) continue;  // ShadowSolver::solve has set it dark
    Vec3 normal;
    receiver_geometry(step.receivers[r], step.panels, normal, face_geometry);
    // The receiving side's own plane (and its coplanar neighbours) is left behind by the same
    // climb off the surface as a cell's: the Sun is in front of it.
    // Nothing can reach its rays: lit over its whole area at its own centroid (already there), as
    // the rays would find it; none are traced.
    if (options.cull &&
        !receiver_can_be_shaded(step.receivers[r], normal, face_geometry, step.panels, step.sun, face_images)) {
      face_lit_m2[r] = step.receivers[r].area_m2;
      face_culled[r] = 1;
      continue;
    }
    const Vec3 lift = start_offset(normal, step.sun, origin_offset_m, extent_m);
    for (const Triangle3& tri : face_geometry) add_face_triangle(static_cast<int>(r), tri, lift, setup);
  }
  trace_face_batch(setup);
  for (size_t r = 0; r < count; ++r) {
    if (!step.face_lit[r]) continue;
    FaceIllumination& face = out.faces[r];
    // Nothing lit: lit area 0 at the receiver's centroid, as prepared. Otherwise the shadow is
    // taken off the receiver's area, so a receiver nothing shades is lit over exactly its area.
    if (!(face_lit_m2[r] > 0.0)) continue;
    face.lit_area_m2 = step.receivers[r].area_m2 - face_shadow_m2[r];
    if (!face_culled[r]) face.lit_centroid_m = face_moment[r] / face_lit_m2[r];
  }
}

// A ray from receiver point x toward the Sun s meets occluder point y only if y = x + t s with
// t > 0. Moving every point along s onto one plane with the receiver's normal n (an affine map)
// sends y and x to the same place, and y lies higher along n than x. So an occluder whose box has
// no corner above the receiver's lowest point, or whose corners' images miss the box of the
// receiver's images (grown by more than the rays' lift off the surface), shades none of it.
// `images` is left holding the occluders' images, for tests of parts of the receiver (images_can_shade).
bool EmbreeShadowSolver::Impl::receiver_can_be_shaded(const Receiver& receiver, const Vec3& normal,
                                                      const std::vector<Triangle3>& triangles,
                                                      const std::vector<Panel>& posed, const Vec3& sun,
                                                      OccluderImages& images) const {
  occluder_images(receiver, normal, posed, sun, images);
  return images_can_shade(images, [&](const auto& visit) {
    for (const Triangle3& t : triangles) {
      for (const Vec3& x : t) visit(x);
    }
  });
}

// The receiver's side of that test: the occluders' images along `sun` on the plane through the
// origin with normal `normal`, and how high each reaches along it. They depend on the receiver and
// the direction only, so a receiver's packets (images_can_shade) share them.
void EmbreeShadowSolver::Impl::occluder_images(const Receiver& receiver, const Vec3& normal,
                                               const std::vector<Panel>& posed, const Vec3& sun,
                                               OccluderImages& out) const {
  out.normal = normal;
  out.sun = sun;
  out.n_sun = normal.dot(sun);
  const Vec3 a = std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  out.u = normal.cross(a).normalized();
  out.v = normal.cross(out.u);
  out.wu = out.u - (sun.dot(out.u) / out.n_sun) * normal;
  out.wv = out.v - (sun.dot(out.v) / out.n_sun) * normal;
  out.box.clear();
  out.top.clear();
  const auto add = [&](const Vec3* corners, int count) {
    Eigen::AlignedBox2d box;
    double top = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < count; ++c) {
      top = std::max(top, corners[c].dot(normal));
      box.extend(out.image(corners[c]));
    }
    out.box.push_back(box);
    out.top.push_back(top);
  };
  const int own_part = receiver.kind == ReceiverKind::body_face ? receiver.index : -1;
  const int own_panel = receiver.kind == ReceiverKind::body_face ? -1 : receiver.index;
  for (size_t p = 0; p < part_corners.size(); ++p) {
    if (static_cast<int>(p) == own_part && part_convex[p]) continue;
    add(part_corners[p].data(), 8);
  }
  out.parts = out.box.size();
  for (size_t k = 0; k < posed.size(); ++k) {
    if (static_cast<int>(k) == own_panel) continue;
    const std::array<Vec3, 4> corners = posed[k].corners();
    add(corners.data(), 4);
  }
}

// Whether an occluder of `images` can shade the receiver points `for_each_point` visits: one with
// a corner above their lowest point (its top) whose images' box meets theirs, grown by the margin.
template <class ForEachPoint>
bool EmbreeShadowSolver::Impl::images_can_shade(const OccluderImages& images,
                                                const ForEachPoint& for_each_point) const {
  Eigen::AlignedBox2d target;
  double lowest = std::numeric_limits<double>::infinity();
  for_each_point([&](const Vec3& x) {
    target.extend(images.image(x));
    lowest = std::min(lowest, x.dot(images.normal));
  });
  return target_shaders(images, target, lowest) != 0;
}

// The same for the points of `box` (a packet's samples), from its centre and half-widths: the
// images' box in closed form, equal to the corners' up to rounding, which the margin covers.
// Returns target_shaders' mask.
int EmbreeShadowSolver::Impl::box_shaders(const OccluderImages& images, const Eigen::AlignedBox3d& box) const {
  const Vec3 c = box.center();
  const Vec3 h = 0.5 * box.sizes();
  const double ru = images.wu.cwiseAbs().dot(h), rv = images.wv.cwiseAbs().dot(h);
  const Vec2 mid(c.dot(images.wu), c.dot(images.wv));
  const Eigen::AlignedBox2d target(mid - Vec2(ru, rv), mid + Vec2(ru, rv));
  return target_shaders(images, target, c.dot(images.normal) - images.normal.cwiseAbs().dot(h));
}

// Which occluders reaching above `lowest` have images meeting `target` grown by the margin:
// kBodyShades if a body part does, kPanelsShade if a panel does (0: none can shade the points).
int EmbreeShadowSolver::Impl::target_shaders(const OccluderImages& images, Eigen::AlignedBox2d target,
                                             double lowest) const {
  const double margin = kCullMarginRel * extent_m / images.n_sun + 100.0 * origin_offset_m / images.n_sun;
  target.min().array() -= margin;
  target.max().array() += margin;
  int shaders = 0;
  for (size_t k = 0; k < images.box.size(); ++k) {
    if (images.top[k] > lowest - kCullMarginRel * extent_m && images.box[k].intersects(target))
      shaders |= k < images.parts ? kBodyShades : kPanelsShade;
  }
  return shaders;
}

void EmbreeShadowSolver::Impl::add_face_triangle(int receiver, const Triangle3& tri, const Vec3& lift,
                                                 const TraceSetup& setup) {
  const double area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).norm();
  if (!(area > 0.0)) return;
  const int n = triangle_subdivisions(area, options.face_samples_per_m2);
  const size_t samples = static_cast<size_t>(n) * static_cast<size_t>(n);
  if (!face_points.empty() && face_points.size() + samples > kMaxFaceBatchSamples) trace_face_batch(setup);
  FaceTriangle t;
  t.receiver = receiver;
  t.area_m2 = area;
  t.n = n;
  t.lift = lift;
  t.first = face_points.size();
  triangle_samples(tri, n, face_points);
  raytrace_internal::add_face_chunks(static_cast<int>(face_triangles.size()), t.first, samples, face_chunks);
  face_triangles.push_back(t);
}

void EmbreeShadowSolver::Impl::trace_face_batch(const TraceSetup& setup) {
  if (face_chunks.empty()) return;
  const FaceBatch batch = face_batch(face_points, face_triangles);
  auto trace = [&](size_t begin, size_t end) {
    Packet packet(setup.dir);
    for (size_t c = begin; c < end; ++c) raytrace_internal::trace_face_chunk(setup, batch, face_chunks[c], packet);
  };
  const long long rays = static_cast<long long>(face_points.size());
  if (rays < kSequentialRays) {
    trace(0, face_chunks.size());
  } else {
    const size_t grain = std::max<size_t>(1, static_cast<size_t>(kMinRaysPerTask) / kFaceChunkSamples);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, face_chunks.size(), grain),
                      [&](const tbb::blocked_range<size_t>& range) { trace(range.begin(), range.end()); });
  }
  // Summed in chunk order, then triangle order: the same additions for any thread count. Counts
  // are integers per triangle, so a triangle's lit area is exactly area * lit / n^2.
  for (const FaceChunk& chunk : face_chunks) {
    FaceTriangle& t = face_triangles[static_cast<size_t>(chunk.triangle)];
    t.lit += chunk.lit;
    t.lit_sum += chunk.lit_sum;
  }
  for (const FaceTriangle& t : face_triangles) {
    const auto r = static_cast<size_t>(t.receiver);
    const double n2 = static_cast<double>(t.n) * t.n;
    const double weight = t.area_m2 / n2;  // each sample's area
    face_shadow_m2[r] += t.area_m2 * (n2 - static_cast<double>(t.lit)) / n2;
    face_lit_m2[r] += t.area_m2 * static_cast<double>(t.lit) / n2;
    face_moment[r] += weight * t.lit_sum;
  }
  last_face_rays += rays;
  face_points.clear();
  face_triangles.clear();
  face_chunks.clear();
}

EmbreeShadowSolver::EmbreeShadowSolver(const Spacecraft& spacecraft, const RaytraceOptions& options)
    : ShadowSolver(spacecraft), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  UMBRA_CHECK_OP(options.samples_per_cell, >=, 1);
  UMBRA_CHECK_OP(options.samples_per_cell, <=, kMaxSamplesPerCell);
  if (options.adaptive) {
    UMBRA_CHECK_OP(options.adaptive_spacing, >=, kMinAdaptiveSpacing);
    UMBRA_CHECK_OP(options.adaptive_spacing, <=, kMaxAdaptiveSpacing);
    UMBRA_CHECK_OP(options.adaptive_spacing % kTileSide, ==, 0);
  }
  UMBRA_CHECK(options.face_samples_per_m2 > 0.0 && std::isfinite(options.face_samples_per_m2));
  UMBRA_CHECK(options.earth_samples_per_m2 > 0.0 && std::isfinite(options.earth_samples_per_m2));
  for (const Panel& panel : spacecraft.panels) {
    UMBRA_CHECK_OP(panel.cells_u, >=, 1);
    UMBRA_CHECK_OP(panel.cells_v, >=, 1);
    UMBRA_CHECK(panel.length_m > 0 && panel.width_m > 0);
  }
  m.options = options;
  m.device = EmbreeDevice::shared();
  raytrace_internal::SpacecraftScenes scenes = raytrace_internal::make_spacecraft_scenes(*m.device, spacecraft, "solver");
  m.centre = scenes.centre;
  m.extent_m = scenes.extent_m;
  m.origin_offset_m = scenes.origin_offset_m;
  m.body_scene = std::move(scenes.body_scene);
  m.panel_scene = std::move(scenes.panel_scene);
  m.body = std::move(scenes.body);
  m.panels = std::move(scenes.panels);
  if (m.body) {
    m.has_body = true;
    Eigen::AlignedBox3d body_box;
    for (const BodyPart& part : spacecraft.parts) {
      const Eigen::AlignedBox3d part_box = part.mesh.bounds();
      body_box.extend(part_box);
      std::array<Vec3, 8> corners;
      for (int c = 0; c < 8; ++c) corners[c] = part_box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
      m.part_corners.push_back(corners);
      m.part_convex.push_back(static_cast<char>(part.mesh.is_convex()));
    }
    for (int c = 0; c < 8; ++c) m.body_corners[c] = body_box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
  }
}

EmbreeShadowSolver::~EmbreeShadowSolver() = default;
EmbreeShadowSolver::EmbreeShadowSolver(EmbreeShadowSolver&&) noexcept = default;
EmbreeShadowSolver& EmbreeShadowSolver::operator=(EmbreeShadowSolver&&) noexcept = default;

const RaytraceOptions& EmbreeShadowSolver::options() const { return impl_->options; }

long long EmbreeShadowSolver::last_ray_count() const { return impl_->last_rays; }

long long EmbreeShadowSolver::last_face_ray_count() const { return impl_->last_face_rays; }

long long EmbreeShadowSolver::last_earth_ray_count() const { return impl_->last_earth_rays; }

int earth_subdivisions(double area_m2, double earth_samples_per_m2) {
  return std::max(kMinEarthSubdivisions, triangle_subdivisions(area_m2, earth_samples_per_m2));
}

void EmbreeShadowSolver::solve_lit_panels(const SolveStep& step, Illumination& out) {
  Impl& m = *impl_;
  m.apply_poses(step.state.panel_poses);
  const Vec3& sun = step.sun;
  const int k = m.options.samples_per_cell;

  TraceSetup setup;
  setup.body = m.body_scene.get();
  setup.panels = m.panel_scene.get();
  setup.use_packets = m.options.use_packets;
  setup.k = k;
  setup.dir = {static_cast<float>(sun.x()), static_cast<float>(sun.y()), static_cast<float>(sun.z())};

  m.jobs.clear();
  long long tile_total = 0;
  for (size_t p = 0; p < m.panels.current.size(); ++p) {
    const Panel& panel = m.panels.current[p];
    PanelIllumination& result = out.panels[p];
    // ShadowSolver::solve has set the dark panels (Sun behind, in the plane, or eclipsed).
    if (!step.lit[p]) continue;
    PanelJob job;
    job.panel = static_cast<int>(p);
    job.cells_u = panel.cells_u;
    job.cells_v = panel.cells_v;
    job.tiles_u = (panel.cells_u + kTileSide - 1) / kTileSide;
    job.tiles_v = (panel.cells_v + kTileSide - 1) / kTileSide;
    job.tile_count = static_cast<long long>(job.tiles_u) * job.tiles_v;
    job.first_tile = tile_total;
    job.origin_c = panel.origin_m - m.centre + start_offset(panel.normal(), sun, m.origin_offset_m, m.extent_m);
    job.cell_u = panel.cell_length_m() * panel.u;
    job.cell_v = panel.cell_width_m() * panel.v;
    for (int l = 0; l < kPacketSize; ++l) {
      const Vec3 offset = lane_i(l) * job.cell_u + lane_j(l) * job.cell_v;
      job.lane_x[l] = static_cast<float>(offset.x());
      job.lane_y[l] = static_cast<float>(offset.y());
      job.lane_z[l] = static_cast<float>(offset.z());
    }
    // Which cells' rays can meet the body, or another panel, at all. The margin covers Embree's
    // float arithmetic with a factor of ~100: rounding of the vertices, the origins and the
    // direction, the last growing with the distance a ray climbs, up to extent / dot(n, sun); and
    // the sideways step of start_offset()'s second branch, at most lift / dot(n, sun).
    const double margin = kCullMarginRel * m.extent_m * (1.0 + 2.0 / panel.normal().dot(sun));
    const CellRange everything{0, panel.cells_u - 1, 0, panel.cells_v - 1};
    if (m.has_body) {
      job.body_cells = m.options.cull
                           ? cull_range(panel, m.body_corners.data(), 8, false, sun, m.origin_offset_m, margin)
                           : everything;
    }
    for (size_t q = 0; q < m.panels.current.size(); ++q) {
      if (q == p) continue;  // rays leave their own panel, never reach it again
      const std::array<Vec3, 4> corners = m.panels.current[q].corners();
      job.panel_cells =
          m.options.cull
              ? merge(job.panel_cells, cull_range(panel, corners.data(), 4, true, sun, m.origin_offset_m, margin))
              : everything;
    }
    // Cell fractions are always computed (the totals need them) but kept only when asked for.
    job.cell_out = step.options.cells ? result.cell_lit_fraction.data() : nullptr;
    tile_total += job.tile_count;
    m.jobs.push_back(job);
  }

  const long long rays_per_tile = static_cast<long long>(kPacketSize) * k * k;
  m.last_rays = 0;
  if (m.options.adaptive) {
    for (PanelJob& job : m.jobs) m.last_rays += trace_adaptive(setup, job, m.options.adaptive_spacing, m.adaptive);
  } else if (tile_total > 0) {
    for (const PanelJob& job : m.jobs) m.last_rays += static_cast<long long>(job.cells_u) * job.cells_v * k * k;
    if (tile_total * rays_per_tile < kSequentialRays) {
      trace_tiles(setup, m.jobs, 0, tile_total);
    } else {
      const long long grain = std::max(1LL, kMinRaysPerTask / rays_per_tile);
      tbb::parallel_for(
          tbb::blocked_range<long long>(0, tile_total, static_cast<size_t>(grain)),
          [&](const tbb::blocked_range<long long>& range) { trace_tiles(setup, m.jobs, range.begin(), range.end()); });
    }
  }

  // Eq. (5)-(7): S_a = P_a * sum over cells of (1 - lit fraction) / (M N), with each cell's lit
  // fraction (unblocked samples) / k^2. Summed as integers, so the total is exact and independent of
  // the order tiles were traced in.
  for (const PanelJob& job : m.jobs) {
    PanelIllumination& result = out.panels[static_cast<size_t>(job.panel)];
    const double samples = static_cast<double>(job.cells_u) * job.cells_v * k * k;
    result.shadow_area_m2 = result.area_m2 * (samples - static_cast<double>(job.unblocked)) / samples;
  }

  m.last_face_rays = 0;
  if (!step.receivers.empty()) m.solve_faces(step, setup, out);
  m.solve_earth(step, receivers(), setup, out);
}

std::ostream& operator<<(std::ostream& os, const RaytraceOptions& options) {
  return os << "RaytraceOptions{samples_per_cell=" << options.samples_per_cell
            << ", use_packets=" << (options.use_packets ? "true" : "false")
            << ", cull=" << (options.cull ? "true" : "false") << ", adaptive=" << (options.adaptive ? "true" : "false")
            << ", adaptive_spacing=" << options.adaptive_spacing
            << ", face_samples_per_m2=" << options.face_samples_per_m2
            << ", earth_samples_per_m2=" << options.earth_samples_per_m2 << "}";
}

}  // namespace umbra

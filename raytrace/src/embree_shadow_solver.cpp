#include "umbra/raytrace/embree_shadow_solver.hpp"

#include "internal/embree_handles.hpp"
#include "internal/spacecraft_geometry.hpp"
#include "umbra/model/error.hpp"

#include <embree3/rtcore.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>

namespace umbra {

using raytrace_internal::EmbreeDevice;
using raytrace_internal::GeometryHandle;
using raytrace_internal::SceneHandle;
using raytrace_internal::make_body_geometry;
using raytrace_internal::make_panel_geometry;
using raytrace_internal::apply_panel_poses;

namespace {

// A packet is the 4 x 4 cells of one tile; with k x k samples per cell a tile is traced as k^2
// packets, packet (a, b) holding sub-sample (a, b) of each of the 16 cells. Every packet thus has
// the same shape whatever k is (16 parallel rays one cell pitch apart, as coherent as k = 1), and a
// cell's k^2 samples never straddle two tiles, so tiles can be traced in any order on any thread and
// each cell's count is still summed by one kernel call in one fixed order.
constexpr int kTileSide = 4;
constexpr int kPacketSize = kTileSide * kTileSide;
static_assert(kPacketSize == 16, "the kernel traces rtcOccluded16 packets");

// Lane l of a packet samples cell (i0 + l % 4, j0 + l / 4) of its tile at (i0, j0).
constexpr int lane_i(int lane) { return lane % kTileSide; }
constexpr int lane_j(int lane) { return lane / kTileSide; }

// Rays start this far (relative to the spacecraft's extent L) above the panel, so a ray can never
// hit its own panel: after centring, coordinates are at most ~L, where a float ulp is 2^-23 L =
// 1.2e-7 L, and Embree's robust triangle test and our float origins are each off by a few ulps.
// 1e-5 L is ~80 ulps, a wide margin, yet only 10 um on a 1 m spacecraft, far below any cell pitch,
// so occluders are practically never missed. A ray leaving at height h above the plane only climbs
// (dot(n, sun) > 0), so the margin holds at any incidence, even grazing. The start is moved up the
// ray through the cell centre, not along the normal: lifted along the normal by h, the ray would
// pass h tan(incidence) beside the centre (573 h at 89.9 deg, a shadow edge 6 mm off on a 1 m
// spacecraft, an error that does not shrink with the grid; tests/cross_validation_test.cpp).
// See start_offset().
constexpr double kOriginOffsetRel = 1e-5;

// Largest k the kernel accepts: a tile's 16 k^2 sample counts must fit an int with room to spare.
// The scenario parser enforces the user-facing limit (Limits::kMaxSamplesPerCell, 16); this
// one only guards the arithmetic, and keeps the raytrace module free of the scenario header.
constexpr int kMaxSamplesPerCell = 256;
// Adaptive lattice pitch limits [cells]; the pitch is a multiple of the tile side so that a block
// is made of whole tiles and is traced by the very kernel of the full mode.
constexpr int kMinAdaptiveSpacing = kTileSide;
constexpr int kMaxAdaptiveSpacing = 1024;

// Relative safety margin of the culling of rays that cannot reach an occluder (cull_range()).
constexpr double kCullMarginRel = 1e-5;

// Below this many rays in a step, TBB's task overhead outweighs the work: trace on the caller.
constexpr long long kSequentialRays = 4096;
// Fewest rays handed to one TBB task, so that scheduling stays a small fraction of the time.
constexpr long long kMinRaysPerTask = 1024;

/// A rectangle of cells, [i_lo, i_hi] x [j_lo, j_hi]; empty when i_lo > i_hi or j_lo > j_hi.
struct CellRange {
  int i_lo = 0, i_hi = -1, j_lo = 0, j_hi = -1;
  bool empty() const { return i_lo > i_hi || j_lo > j_hi; }
  /// Whether the rectangle meets the cells [i0, i1] x [j0, j1].
  bool meets(int i0, int i1, int j0, int j1) const { return i0 <= i_hi && i1 >= i_lo && j0 <= j_hi && j1 >= j_lo; }
  bool contains(int i, int j) const { return meets(i, i, j, j); }
};

/// What the tile kernel needs about one panel in one step: plain data, no TBB types.
struct PanelJob {
  int panel = 0;  ///< index in Spacecraft::panels (and Illumination::panels)
  int cells_u = 0;
  int cells_v = 0;
  int tiles_u = 0;
  int tiles_v = 0;
  long long tile_count = 0;
  long long first_tile = 0;  ///< global index of the panel's tile 0 in this step (full mode)
  Vec3 origin_c;             ///< panel corner (0, 0), centred, plus start_offset() [m]
  Vec3 cell_u;               ///< one cell pitch along u [m]
  Vec3 cell_v;               ///< one cell pitch along v [m]
  /// Lane offsets from the packet's lane-0 origin, in float: origins are built as one float add
  /// per lane and coordinate from one double-precision base per packet.
  std::array<float, kPacketSize> lane_x{}, lane_y{}, lane_z{};
  /// Cells whose rays can reach the body's bounding box, and the other panels: rays of any other
  /// cell are not traced through that scene (they cannot be blocked by it). See cull_range().
  CellRange body_cells;
  CellRange panel_cells;
  double* cell_out = nullptr;  ///< cell lit fractions (index j*M + i), or null when not stored
  int* count_out = nullptr;    ///< unblocked samples per cell (adaptive scratch), or null
  long long unblocked = 0;     ///< unblocked rays of the panel, summed over tasks (atomic_ref)
};

/// The scenes and switches of one step, shared read-only by every task.
struct TraceSetup {
  RTCScene body = nullptr;    ///< static: the body parts
  RTCScene panels = nullptr;  ///< every panel, re-committed when one moves
  bool use_packets = true;
  int k = 1;
  std::array<float, 3> dir{};  ///< toward the Sun, unit
};

/// One packet, kept on the task's stack for all the tiles the task traces: the fields that are the
/// same for every ray of a step (direction, tnear, mask, ...) are written once, when it is made.
struct Packet {
  RTCRay16 rays;  // RTC_ALIGN(64) by its declaration
  alignas(64) std::int32_t valid[kPacketSize];
  alignas(64) std::int32_t unblocked_valid[kPacketSize];  // valid lanes the body did not block
  RTCIntersectContext context;

  explicit Packet(const std::array<float, 3>& dir) {
    for (int l = 0; l < kPacketSize; ++l) {
      rays.tnear[l] = 0.0f;
      rays.dir_x[l] = dir[0];
      rays.dir_y[l] = dir[1];
      rays.dir_z[l] = dir[2];
      rays.time[l] = 0.0f;
      rays.tfar[l] = std::numeric_limits<float>::infinity();
      rays.mask[l] = ~0u;  // Debian's Embree is built with ray masks; all bits hit every geometry
      rays.id[l] = static_cast<unsigned>(l);
      rays.flags[l] = 0;
      valid[l] = -1;
      unblocked_valid[l] = 0;
    }
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // the 16 rays are parallel and adjacent
  }
};

// Four floats in one SIMD register (SSE on x86-64, NEON on arm64), through the GCC/Clang vector
// extension. The lane loops of the tile kernel are written with it because GCC 12 unrolls a
// 16-iteration loop over the packet's arrays completely and then does not pack it again: the
// origins went out as 48 scalar adds and stores per packet (callgrind, 141 instructions a tile).
typedef float Float4 __attribute__((vector_size(16)));
inline Float4 load4(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(float* p, Float4 v) { std::memcpy(p, &v, sizeof v); }
constexpr float kInfinity = std::numeric_limits<float>::infinity();
/// out[c] = counts[c] * scale for the 4 cells of one tile row. With SSE2 (all of x86-64) two
/// cvtdq2pd and two mulpd: GCC scalarised both the plain loop and __builtin_convertvector here
/// (callgrind: 56 instructions a tile for the conversions alone).
inline void store_fractions(double* out, const std::int32_t* counts, double scale) {
#if defined(__SSE2__)
  const __m128d s = _mm_set1_pd(scale);
  const __m128i n = _mm_loadu_si128(reinterpret_cast<const __m128i*>(counts));
  _mm_storeu_pd(out, _mm_mul_pd(_mm_cvtepi32_pd(n), s));
  _mm_storeu_pd(out + 2, _mm_mul_pd(_mm_cvtepi32_pd(_mm_unpackhi_epi64(n, n)), s));
#else
  for (int c = 0; c < kTileSide; ++c) out[c] = counts[c] * scale;
#endif
}
// Every lane of a tile inside the panel traces.
alignas(64) constexpr std::int32_t kAllLanes[kPacketSize] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                                               -1, -1, -1, -1, -1, -1, -1, -1};

/// Lane 0's origin for sub-sample (a, b) of the tile whose first cell is (i0, j0): in double
/// (exact enough anywhere on the panel), rounded to float. Every ray of a cell is made from this
/// base plus its float lane offset, in the full and the adaptive mode alike, so a cell's rays are
/// bit-identical whichever path traces them (the target is compiled with -ffp-contract=off, so
/// no inlining site can fuse the arithmetic differently).
inline std::array<float, 3> tile_base(const PanelJob& job, int i0, int j0, int a, int b, double inv_k) {
  const Vec3 base = job.origin_c + (i0 + (a + 0.5) * inv_k) * job.cell_u + (j0 + (b + 0.5) * inv_k) * job.cell_v;
  return {static_cast<float>(base.x()), static_cast<float>(base.y()), static_cast<float>(base.z())};
}

/// Traces the packet's valid lanes through the body and/or the panels, as asked; after it,
/// tfar >= 0 marks an unblocked ray (Embree sets -inf for a blocked one).
inline void trace_packet(const TraceSetup& setup, bool through_body, bool through_panels, Packet& p) {
  if (setup.use_packets) {
    if (through_body) rtcOccluded16(p.valid, setup.body, &p.context, &p.rays);
    if (through_panels) {
      // Only the rays the body let through. Embree's coherent path does not skip a ray it
      // already blocked (tfar = -inf), so the lanes are masked here.
      int any = 0;
      for (int l = 0; l < kPacketSize; ++l) {
        p.unblocked_valid[l] = p.rays.tfar[l] >= 0.0f ? p.valid[l] : 0;
        any |= p.unblocked_valid[l];
      }
      if (any != 0) rtcOccluded16(p.unblocked_valid, setup.panels, &p.context, &p.rays);
    }
    return;
  }
  // The reference path: the very same rays, one by one.
  for (int l = 0; l < kPacketSize; ++l) {
    if (p.valid[l] == 0) continue;
    RTCRay ray;
    ray.org_x = p.rays.org_x[l];
    ray.org_y = p.rays.org_y[l];
    ray.org_z = p.rays.org_z[l];
    ray.tnear = p.rays.tnear[l];
    ray.dir_x = p.rays.dir_x[l];
    ray.dir_y = p.rays.dir_y[l];
    ray.dir_z = p.rays.dir_z[l];
    ray.time = p.rays.time[l];
    ray.tfar = p.rays.tfar[l];
    ray.mask = p.rays.mask[l];
    ray.id = p.rays.id[l];
    ray.flags = p.rays.flags[l];
    if (through_body) rtcOccluded1(setup.body, &p.context, &ray);
    if (through_panels && ray.tfar >= 0.0f) rtcOccluded1(setup.panels, &p.context, &ray);
    p.rays.tfar[l] = ray.tfar;
  }
}

/// Traces the 4 x 4-cell tile whose first cell is (i0, j0) and returns how many of its rays reached
/// the Sun; writes each cell's lit fraction to job.cell_out and its count to job.count_out when
/// those are set. Deterministic: the result depends only on the arguments, never on which thread
/// runs it or in what order tiles are run.
///
/// The hot loop of the solver: per packet it does one double-precision base, 12 four-wide float
/// adds and the stores Embree reads; the other loops over lanes have no branches so that they
/// vectorise.
int trace_tile(const TraceSetup& setup, const PanelJob& job, int i0, int j0, Packet& p) {
  const int lanes_u = std::min(kTileSide, job.cells_u - i0);
  const int lanes_v = std::min(kTileSide, job.cells_v - j0);
  const bool whole = lanes_u == kTileSide && lanes_v == kTileSide;
  // Lanes past the panel's edge (last row/column of tiles) are masked off: -1 traces, 0 skips.
  if (whole) {
    std::memcpy(p.valid, kAllLanes, sizeof kAllLanes);
  } else {
    for (int l = 0; l < kPacketSize; ++l) p.valid[l] = (lane_i(l) < lanes_u && lane_j(l) < lanes_v) ? -1 : 0;
  }

  const int k = setup.k;
  alignas(64) std::int32_t lit[kPacketSize] = {};
  const int i1 = i0 + kTileSide - 1;
  const int j1 = j0 + kTileSide - 1;
  const bool through_body = job.body_cells.meets(i0, i1, j0, j1);
  const bool through_panels = job.panel_cells.meets(i0, i1, j0, j1);
  if (through_body || through_panels) {
    const double inv_k = 1.0 / k;
    for (int b = 0; b < k; ++b) {
      for (int a = 0; a < k; ++a) {
        const std::array<float, 3> base = tile_base(job, i0, j0, a, b, inv_k);
        const Float4 bx = {base[0], base[0], base[0], base[0]};
        const Float4 by = {base[1], base[1], base[1], base[1]};
        const Float4 bz = {base[2], base[2], base[2], base[2]};
        const Float4 far = {kInfinity, kInfinity, kInfinity, kInfinity};
        for (int q = 0; q < kPacketSize; q += 4) {
          store4(p.rays.org_x + q, bx + load4(job.lane_x.data() + q));
          store4(p.rays.org_y + q, by + load4(job.lane_y.data() + q));
          store4(p.rays.org_z + q, bz + load4(job.lane_z.data() + q));
          store4(p.rays.tfar + q, far);
        }
        trace_packet(setup, through_body, through_panels, p);
        for (int l = 0; l < kPacketSize; ++l) lit[l] += static_cast<std::int32_t>(p.rays.tfar[l] >= 0.0f) & p.valid[l];
      }
    }
  } else {
    // No ray of the tile can reach an occluder: every valid sample is lit.
    for (int l = 0; l < kPacketSize; ++l) lit[l] = (k * k) & p.valid[l];
  }

  int total = 0;
  for (int l = 0; l < kPacketSize; ++l) total += lit[l];  // masked lanes hold 0
  if (job.cell_out != nullptr) {
    const double inv_samples = 1.0 / (static_cast<double>(k) * k);
    double* row = job.cell_out + static_cast<long long>(j0) * job.cells_u + i0;
    if (whole) {
      for (int r = 0; r < kTileSide; ++r, row += job.cells_u) store_fractions(row, lit + r * kTileSide, inv_samples);
    } else {
      for (int r = 0; r < lanes_v; ++r, row += job.cells_u) {
        for (int c = 0; c < lanes_u; ++c) row[c] = lit[r * kTileSide + c] * inv_samples;
      }
    }
  }
  if (job.count_out != nullptr) {
    for (int r = 0; r < lanes_v; ++r) {
      int* row = job.count_out + static_cast<long long>(j0 + r) * job.cells_u + i0;
      for (int c = 0; c < lanes_u; ++c) row[c] = lit[r * kTileSide + c];
    }
  }
  return total;
}

void add_unblocked(PanelJob& job, long long count) {
  std::atomic_ref<long long>(job.unblocked).fetch_add(count, std::memory_order_relaxed);
}

/// Traces global tiles [begin, end) of this step's jobs (sorted by first_tile), one after another.
/// Integer counts are summed per job, so the totals do not depend on how the range was split.
void trace_tiles(const TraceSetup& setup, std::vector<PanelJob>& jobs, long long begin, long long end) {
  Packet packet(setup.dir);
  auto job = std::upper_bound(jobs.begin(), jobs.end(), begin,
                              [](long long tile, const PanelJob& j) { return tile < j.first_tile; });
  --job;  // the last job starting at or before `begin`
  long long tile = begin;
  while (tile < end) {
    while (tile >= job->first_tile + job->tile_count) ++job;
    const long long job_end = std::min(end, job->first_tile + job->tile_count);
    const long long local = tile - job->first_tile;
    int ti = static_cast<int>(local % job->tiles_u);
    int tj = static_cast<int>(local / job->tiles_u);
    long long unblocked = 0;
    for (; tile < job_end; ++tile) {
      unblocked += trace_tile(setup, *job, ti * kTileSide, tj * kTileSide, packet);
      if (++ti == job->tiles_u) {
        ti = 0;
        ++tj;
      }
    }
    add_unblocked(*job, unblocked);
  }
}

/// Where a panel's rays start, relative to their cell centres: up the ray through the centre to
/// the height `lift` above the panel (kOriginOffsetRel), so the ray is the one through the centre.
/// That point is lift / dot(n, sun) away, which a Sun nearly in the panel's plane makes large; it
/// is kept within `extent` (so that float origins stay as precise as the geometry), and the
/// height still missing then comes from a step along the normal. Only a Sun within
/// kOriginOffsetRel rad (2 arcsec) of the plane takes that second branch.
Vec3 start_offset(const Vec3& n, const Vec3& sun, double lift, double extent) {
  const double n_sun = n.dot(sun);
  const double along = std::min(lift / n_sun, extent);
  return along * sun + std::max(0.0, lift - along * n_sun) * n;
}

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

/// Writes a panel's two triangles, moved by -centre and rounded to float, into its vertex buffer.
/// The adaptive mode's per-panel scratch, kept across steps so that a step allocates nothing once
/// sizes have settled.
struct AdaptiveScratch {
  std::vector<int> counts;            ///< unblocked samples per cell; valid in traced blocks only
  std::vector<int> lattice;           ///< unblocked samples per lattice cell, (blocks_u + 1) per row
  std::vector<std::uint8_t> traced;   ///< per block: 1 once traced (or queued for it)
  std::vector<int> queue;             ///< blocks to trace this round
  std::vector<int> next;              ///< blocks found for the next round
  std::vector<double> templates;      ///< per block row, the uniform blocks' values (M each)
};

}  // namespace

struct EmbreeShadowSolver::Impl {
  std::shared_ptr<EmbreeDevice> device;  // first member: destroyed last, after the scenes
  RaytraceOptions options;
  std::vector<Panel> panels;                     // scenario poses
  std::vector<Panel> current;                    // poses of the last solve()
  std::vector<Eigen::Isometry3d> applied_poses;  // what moved `panels` to `current`
  Vec3 centre = Vec3::Zero();                    // spacecraft bounding-box centre, body frame [m]
  double origin_offset_m = 0;                    // see kOriginOffsetRel
  double extent_m = 0;                           // largest extent of the spacecraft's box [m]
  std::array<Vec3, 8> body_corners{};            // the body's bounding box, body frame [m]
  SceneHandle body_scene;
  SceneHandle panel_scene;
  bool has_body = false;
  GeometryHandle body;
  std::vector<GeometryHandle> panel_geometry;
  long long last_rays = 0;
  // Per-step scratch, reused so that a step allocates nothing once sizes have settled.
  std::vector<PanelJob> jobs;
  AdaptiveScratch adaptive;

  void apply_poses(const std::vector<Eigen::Isometry3d>& poses);
  long long trace_adaptive(const TraceSetup& setup, PanelJob& job);
};

void EmbreeShadowSolver::Impl::apply_poses(const std::vector<Eigen::Isometry3d>& poses) {
  if (apply_panel_poses(poses, panels, panel_geometry, centre, applied_poses, current)) {
    // Only the panel scene (two triangles per panel) is rebuilt; the body's scene is untouched.
    rtcCommitScene(panel_scene.get());
    device->check("rtcCommitScene (panel poses)");
  }
}

// The adaptive mode of one panel (see RaytraceOptions::adaptive for what it guarantees and why).
// Lattice column c is cell min(c S, M - 1), c = 0 .. blocks_u, and likewise for rows; block
// (bu, bv) holds cells [bu S, min((bu + 1) S, M)) x [bv S, ...) and has the lattice cells (bu, bv),
// (bu + 1, bv), (bu, bv + 1), (bu + 1, bv + 1) as corners, so edge-adjacent blocks share two
// corners and two untraced neighbours always assume the same value. That is what makes the
// guarantee hold: a region of the full mask that contains a traced cell but is wrong somewhere
// would have to pass from a traced block into an untraced one assuming another value, and the
// round that traced the first block would have queued the second.
long long EmbreeShadowSolver::Impl::trace_adaptive(const TraceSetup& setup, PanelJob& job) {
  const int spacing = options.adaptive_spacing;
  const int k = setup.k;
  const int m = job.cells_u;
  const int n = job.cells_v;
  const int blocks_u = (m + spacing - 1) / spacing;
  const int blocks_v = (n + spacing - 1) / spacing;
  const int lattice_u = blocks_u + 1;
  const int lattice_v = blocks_v + 1;
  AdaptiveScratch& s = adaptive;
  s.counts.resize(static_cast<size_t>(m) * n);
  s.lattice.resize(static_cast<size_t>(lattice_u) * lattice_v);
  s.traced.assign(static_cast<size_t>(blocks_u) * blocks_v, 0);
  s.queue.clear();
  s.next.clear();
  job.count_out = s.counts.data();
  double* const cell_out = job.cell_out;
  job.cell_out = nullptr;  // written once at the end, traced and assumed cells alike
  long long rays = 0;

  auto lattice_cell_u = [&](int c) { return std::min(c * spacing, m - 1); };
  auto lattice_cell_v = [&](int r) { return std::min(r * spacing, n - 1); };

  // 1. The coarse lattice, in packets of 4 x 4 lattice cells. Each ray is the one the full mode
  // traces for its cell: its tile's base plus its lane's offset.
  const int groups_u = (lattice_u + kTileSide - 1) / kTileSide;
  const int groups_v = (lattice_v + kTileSide - 1) / kTileSide;
  const double inv_k = 1.0 / k;
  auto trace_lattice = [&](int group_begin, int group_end) {
    Packet p(setup.dir);
    for (int g = group_begin; g < group_end; ++g) {
      const int c0 = (g % groups_u) * kTileSide;
      const int r0 = (g / groups_u) * kTileSide;
      std::array<int, kPacketSize> ci{}, cj{};
      for (int l = 0; l < kPacketSize; ++l) {
        const bool inside = c0 + lane_i(l) < lattice_u && r0 + lane_j(l) < lattice_v;
        p.valid[l] = inside ? -1 : 0;
        ci[l] = lattice_cell_u(std::min(c0 + lane_i(l), lattice_u - 1));
        cj[l] = lattice_cell_v(std::min(r0 + lane_j(l), lattice_v - 1));
      }
      bool through_body = false;
      bool through_panels = false;
      for (int l = 0; l < kPacketSize; ++l) {
        if (p.valid[l] == 0) continue;
        through_body = through_body || job.body_cells.contains(ci[l], cj[l]);
        through_panels = through_panels || job.panel_cells.contains(ci[l], cj[l]);
      }
      alignas(64) std::int32_t lit[kPacketSize] = {};
      if (!through_body && !through_panels) {
        for (int l = 0; l < kPacketSize; ++l) lit[l] = (k * k) & p.valid[l];  // nothing in reach: lit
      }
      for (int b = 0; b < k && (through_body || through_panels); ++b) {
        for (int a = 0; a < k; ++a) {
          for (int l = 0; l < kPacketSize; ++l) {
            const int i = ci[l];
            const int j = cj[l];
            const std::array<float, 3> base = tile_base(job, i - i % kTileSide, j - j % kTileSide, a, b, inv_k);
            const int lane = i % kTileSide + kTileSide * (j % kTileSide);
            p.rays.org_x[l] = base[0] + job.lane_x[lane];
            p.rays.org_y[l] = base[1] + job.lane_y[lane];
            p.rays.org_z[l] = base[2] + job.lane_z[lane];
            p.rays.tfar[l] = std::numeric_limits<float>::infinity();
          }
          trace_packet(setup, through_body, through_panels, p);
          for (int l = 0; l < kPacketSize; ++l) lit[l] += static_cast<std::int32_t>(p.rays.tfar[l] >= 0.0f) & p.valid[l];
        }
      }
      for (int l = 0; l < kPacketSize; ++l) {
        if (p.valid[l] != 0) s.lattice[static_cast<size_t>(r0 + lane_j(l)) * lattice_u + c0 + lane_i(l)] = lit[l];
      }
    }
  };
  const int groups = groups_u * groups_v;
  tbb::parallel_for(tbb::blocked_range<int>(0, groups, 8), [&](const tbb::blocked_range<int>& range) {
    trace_lattice(range.begin(), range.end());
  });
  rays += static_cast<long long>(lattice_u) * lattice_v * k * k;

  auto corner = [&](int c, int r) { return s.lattice[static_cast<size_t>(r) * lattice_u + c]; };
  // A block's assumed value: its corners' common count (only meaningful while its corners agree).
  auto assumed = [&](int bu, int bv) { return corner(bu, bv); };
  auto uniform = [&](int bu, int bv) {
    const int v = corner(bu, bv);
    return corner(bu + 1, bv) == v && corner(bu, bv + 1) == v && corner(bu + 1, bv + 1) == v;
  };

  // 2. Blocks whose corners disagree.
  for (int bv = 0; bv < blocks_v; ++bv) {
    for (int bu = 0; bu < blocks_u; ++bu) {
      if (!uniform(bu, bv)) {
        s.traced[static_cast<size_t>(bv) * blocks_u + bu] = 1;
        s.queue.push_back(bv * blocks_u + bu);
      }
    }
  }

  // 3. Rounds: trace the queued blocks, then queue each untraced neighbour that a traced block's
  // side contradicts.
  const int tiles_per_block = spacing / kTileSide;
  while (!s.queue.empty()) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, s.queue.size(), 4), [&](const tbb::blocked_range<size_t>& range) {
      Packet p(setup.dir);
      long long unblocked = 0;
      for (size_t q = range.begin(); q < range.end(); ++q) {
        const int bu = s.queue[q] % blocks_u;
        const int bv = s.queue[q] / blocks_u;
        const int ti_end = std::min((bu + 1) * tiles_per_block, job.tiles_u);
        const int tj_end = std::min((bv + 1) * tiles_per_block, job.tiles_v);
        for (int tj = bv * tiles_per_block; tj < tj_end; ++tj) {
          for (int ti = bu * tiles_per_block; ti < ti_end; ++ti) {
            unblocked += trace_tile(setup, job, ti * kTileSide, tj * kTileSide, p);
          }
        }
      }
      add_unblocked(job, unblocked);
    });
    for (int block : s.queue) {
      const int bu = block % blocks_u;
      const int bv = block / blocks_u;
      const int i_begin = bu * spacing;
      const int i_end = std::min(i_begin + spacing, m);
      const int j_begin = bv * spacing;
      const int j_end = std::min(j_begin + spacing, n);
      rays += static_cast<long long>(i_end - i_begin) * (j_end - j_begin) * k * k;
      // Side cells of this block next to neighbour (nu, nv), along the column `i` or the row `j`.
      auto check = [&](int nu, int nv, bool column, int fixed) {
        if (nu < 0 || nv < 0 || nu >= blocks_u || nv >= blocks_v) return;
        std::uint8_t& flag = s.traced[static_cast<size_t>(nv) * blocks_u + nu];
        if (flag != 0) return;
        const int value = assumed(nu, nv);
        bool differs = false;
        if (column) {
          for (int j = j_begin; j < j_end && !differs; ++j) differs = s.counts[static_cast<size_t>(j) * m + fixed] != value;
        } else {
          for (int i = i_begin; i < i_end && !differs; ++i) differs = s.counts[static_cast<size_t>(fixed) * m + i] != value;
        }
        if (differs) {
          flag = 1;
          s.next.push_back(nv * blocks_u + nu);
        }
      };
      check(bu - 1, bv, true, i_begin);
      check(bu + 1, bv, true, i_end - 1);
      check(bu, bv - 1, false, j_begin);
      check(bu, bv + 1, false, j_end - 1);
    }
    s.queue.swap(s.next);
    s.next.clear();
  }

  // 4. Totals and cells: traced blocks from their counts, the others from their assumed value.
  long long assumed_unblocked = 0;
  for (int bv = 0; bv < blocks_v; ++bv) {
    for (int bu = 0; bu < blocks_u; ++bu) {
      if (s.traced[static_cast<size_t>(bv) * blocks_u + bu] != 0) continue;
      const long long cells = static_cast<long long>(std::min(spacing, m - bu * spacing)) * std::min(spacing, n - bv * spacing);
      assumed_unblocked += cells * assumed(bu, bv);
    }
  }
  add_unblocked(job, assumed_unblocked);
  if (cell_out != nullptr) {
    // Row by row, from a template per row of blocks: the uniform blocks' values are laid out once
    // per block row, each of its rows is one memcpy of the template and a patch per traced block.
    // Writing the 8 M N bytes is then the fill's whole cost; a store loop per block segment cost
    // twice that in loop overhead (perf: the fill was 60% of an adaptive step at 1000 x 1000).
    // Plain stores: the mask stays in the last-level cache, where streaming stores measured half
    // as fast (9 against 19 GB/s on the benchmark machine).
    const double inv_samples = 1.0 / (static_cast<double>(k) * k);
    s.templates.resize(static_cast<size_t>(blocks_v) * m);
    tbb::parallel_for(tbb::blocked_range<int>(0, blocks_v, 2), [&](const tbb::blocked_range<int>& range) {
      for (int bv = range.begin(); bv < range.end(); ++bv) {
        double* row_template = s.templates.data() + static_cast<size_t>(bv) * m;
        const std::uint8_t* traced = s.traced.data() + static_cast<size_t>(bv) * blocks_u;
        for (int bu = 0; bu < blocks_u; ++bu) {
          const int i_begin = bu * spacing;
          std::fill(row_template + i_begin, row_template + std::min(i_begin + spacing, m), assumed(bu, bv) * inv_samples);
        }
        const int j_end = std::min((bv + 1) * spacing, n);
        for (int j = bv * spacing; j < j_end; ++j) {
          double* row = cell_out + static_cast<size_t>(j) * m;
          const int* counts = s.counts.data() + static_cast<size_t>(j) * m;
          std::copy(row_template, row_template + m, row);
          for (int bu = 0; bu < blocks_u; ++bu) {
            if (traced[bu] == 0) continue;
            const int i_end = std::min((bu + 1) * spacing, m);
            for (int i = bu * spacing; i < i_end; ++i) row[i] = counts[i] * inv_samples;
          }
        }
      }
    });
  }
  job.cell_out = cell_out;
  job.count_out = nullptr;
  return rays;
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
  for (const Panel& panel : spacecraft.panels) {
    UMBRA_CHECK_OP(panel.cells_u, >=, 1);
    UMBRA_CHECK_OP(panel.cells_v, >=, 1);
    UMBRA_CHECK(panel.length_m > 0 && panel.width_m > 0);
  }
  m.options = options;
  m.device = EmbreeDevice::shared();
  m.panels = spacecraft.panels;
  m.current = spacecraft.panels;
  m.applied_poses.assign(m.panels.size(), Eigen::Isometry3d::Identity());

  // Embree works in float. Centring on the bounding box makes the float error a fraction of the
  // spacecraft's size, wherever the body-frame origin happens to be.
  const Eigen::AlignedBox3d box = spacecraft.bounds();
  if (!box.isEmpty()) {
    m.centre = box.center();
    m.extent_m = box.diagonal().maxCoeff();
    m.origin_offset_m = kOriginOffsetRel * m.extent_m;
  }

  const RTCDevice device = m.device->get();
  // Two scenes, traced one after the other. The body's is static: Embree builds one BVH over all
  // its triangles, once, and rays traverse it exactly as they would in a hand-written Embree
  // program. Measured against the previous layout (one DYNAMIC scene of LOW quality, whose top
  // level joins a per-geometry BVH of the body and of each panel), that top level cost 20% of the
  // rays' time on a 12-triangle body (bench/: ray.raw16dyn against ray.raw16, BENCHMARKS.md). The
  // panels' scene is tiny (two triangles each) and is rebuilt whole when a panel moves, and a
  // panel's rays enter it only when may_shade() says another panel can be in their way, which
  // most configurations (wings on opposite sides of the bus) never need.
  // ROBUST makes the triangle test watertight, so rays through shared edges and edge-on triangles
  // are not lost. Embree 3 does not cull back faces unless built to (Debian's is not), so
  // triangles block light from either side.
  m.body_scene = SceneHandle(rtcNewScene(device));
  m.panel_scene = SceneHandle(rtcNewScene(device));
  m.device->check("rtcNewScene");
  rtcSetSceneFlags(m.body_scene.get(), RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneFlags(m.panel_scene.get(), RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);

  m.body = make_body_geometry(*m.device, spacecraft, m.centre, RTC_BUILD_QUALITY_MEDIUM, "solver");
  if (m.body) {
    m.has_body = true;
    Eigen::AlignedBox3d body_box;
    for (const BodyPart& part : spacecraft.parts) body_box.extend(part.mesh.bounds());
    for (int c = 0; c < 8; ++c) m.body_corners[c] = body_box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    rtcAttachGeometry(m.body_scene.get(), m.body.get());
    m.device->check("body geometry");
  }
  rtcCommitScene(m.body_scene.get());
  m.device->check("rtcCommitScene (body)");

  // Each panel is its own geometry, so that steering rewrites only its four vertices.
  m.panel_geometry.reserve(m.panels.size());
  for (const Panel& panel : m.panels) {
    GeometryHandle geometry = make_panel_geometry(*m.device, panel, m.centre, RTC_BUILD_QUALITY_MEDIUM, "solver");
    rtcAttachGeometry(m.panel_scene.get(), geometry.get());
    m.device->check("panel geometry");
    m.panel_geometry.push_back(std::move(geometry));
  }
  rtcCommitScene(m.panel_scene.get());
  m.device->check("rtcCommitScene (panels)");
}

EmbreeShadowSolver::~EmbreeShadowSolver() = default;
EmbreeShadowSolver::EmbreeShadowSolver(EmbreeShadowSolver&&) noexcept = default;
EmbreeShadowSolver& EmbreeShadowSolver::operator=(EmbreeShadowSolver&&) noexcept = default;

const RaytraceOptions& EmbreeShadowSolver::options() const { return impl_->options; }

long long EmbreeShadowSolver::last_ray_count() const { return impl_->last_rays; }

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
  for (size_t p = 0; p < m.current.size(); ++p) {
    const Panel& panel = m.current[p];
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
      job.body_cells = m.options.cull ? cull_range(panel, m.body_corners.data(), 8, false, sun, m.origin_offset_m, margin)
                                      : everything;
    }
    for (size_t q = 0; q < m.current.size(); ++q) {
      if (q == p) continue;  // rays leave their own panel, never reach it again
      const std::array<Vec3, 4> corners = m.current[q].corners();
      job.panel_cells = m.options.cull ? merge(job.panel_cells, cull_range(panel, corners.data(), 4, true, sun,
                                                                          m.origin_offset_m, margin))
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
    for (PanelJob& job : m.jobs) m.last_rays += m.trace_adaptive(setup, job);
  } else if (tile_total > 0) {
    for (const PanelJob& job : m.jobs) m.last_rays += static_cast<long long>(job.cells_u) * job.cells_v * k * k;
    if (tile_total * rays_per_tile < kSequentialRays) {
      trace_tiles(setup, m.jobs, 0, tile_total);
    } else {
      const long long grain = std::max(1LL, kMinRaysPerTask / rays_per_tile);
      tbb::parallel_for(tbb::blocked_range<long long>(0, tile_total, static_cast<size_t>(grain)),
                        [&](const tbb::blocked_range<long long>& range) {
                          trace_tiles(setup, m.jobs, range.begin(), range.end());
                        });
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
}

std::ostream& operator<<(std::ostream& os, const RaytraceOptions& options) {
  return os << "RaytraceOptions{samples_per_cell=" << options.samples_per_cell
            << ", use_packets=" << (options.use_packets ? "true" : "false")
            << ", cull=" << (options.cull ? "true" : "false")
            << ", adaptive=" << (options.adaptive ? "true" : "false")
            << ", adaptive_spacing=" << options.adaptive_spacing << "}";
}

}  // namespace umbra

#pragma once
// The tile kernel both modes of EmbreeShadowSolver trace with: a tile is 4 x 4 cells, traced as
// 16-ray packets (rtcOccluded16, or the same rays one by one), and the plain data a step hands it
// (PanelJob, TraceSetup). The full mode runs trace_tiles() over every tile of a step; the adaptive
// mode (adaptive_trace.hpp) traces its lattice with trace_packet() and its blocks with
// trace_tile(), so a cell's rays are the same, bit for bit, in both.

#include "umbra/model/geometry.hpp"

#include <embree3/rtcore.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <vector>

namespace umbra::raytrace_internal {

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
void trace_packet(const TraceSetup& setup, bool through_body, bool through_panels, Packet& p);

/// Traces the 4 x 4-cell tile whose first cell is (i0, j0) and returns how many of its rays reached
/// the Sun; writes each cell's lit fraction to job.cell_out and its count to job.count_out when
/// those are set. Deterministic: the result depends only on the arguments, never on which thread
/// runs it or in what order tiles are run.
int trace_tile(const TraceSetup& setup, const PanelJob& job, int i0, int j0, Packet& p);

/// Adds `count` unblocked rays to the job's total; safe from concurrent tasks.
inline void add_unblocked(PanelJob& job, long long count) {
  std::atomic_ref<long long>(job.unblocked).fetch_add(count, std::memory_order_relaxed);
}

/// Traces global tiles [begin, end) of this step's jobs (sorted by first_tile), one after another.
/// Integer counts are summed per job, so the totals do not depend on how the range was split.
void trace_tiles(const TraceSetup& setup, std::vector<PanelJob>& jobs, long long begin, long long end);

}  // namespace umbra::raytrace_internal

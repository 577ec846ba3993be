#include "internal/adaptive_trace.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <limits>

namespace umbra::raytrace_internal {

namespace {

// One panel's lattice and blocks in the adaptive mode, and the steps that trace them.
//
// Lattice column c is cell min(c S, M - 1), c = 0 .. blocks_u, and likewise for rows; block
// (bu, bv) holds cells [bu S, min((bu + 1) S, M)) x [bv S, ...) and has the lattice cells (bu, bv),
// (bu + 1, bv), (bu, bv + 1), (bu + 1, bv + 1) as corners, so edge-adjacent blocks share two
// corners and two untraced neighbours always assume the same value. That is what makes the
// guarantee hold: a region of the full mask that contains a traced cell but is wrong somewhere
// would have to pass from a traced block into an untraced one assuming another value, and the
// round that traced the first block would have queued the second.
struct BlockGrid {
  int spacing = 0;  ///< S [cells]
  int k = 1;        ///< samples per cell along each side
  int m = 0;        ///< cells along u
  int n = 0;        ///< cells along v
  int blocks_u = 0;
  int blocks_v = 0;
  int lattice_u = 0;  ///< lattice columns, blocks_u + 1
  int lattice_v = 0;  ///< lattice rows, blocks_v + 1

  BlockGrid(int spacing_cells, int samples, int cells_u, int cells_v)
      : spacing(spacing_cells),
        k(samples),
        m(cells_u),
        n(cells_v),
        blocks_u((m + spacing - 1) / spacing),
        blocks_v((n + spacing - 1) / spacing),
        lattice_u(blocks_u + 1),
        lattice_v(blocks_v + 1) {}

  /// The cell of lattice column c, and of lattice row r.
  int lattice_cell_u(int c) const { return std::min(c * spacing, m - 1); }
  int lattice_cell_v(int r) const { return std::min(r * spacing, n - 1); }

  /// The unblocked samples of lattice cell (c, r).
  int corner(const AdaptiveScratch& s, int c, int r) const { return s.lattice[static_cast<size_t>(r) * lattice_u + c]; }
  /// A block's assumed value: its corners' common count (only meaningful while its corners agree).
  int assumed(const AdaptiveScratch& s, int bu, int bv) const { return corner(s, bu, bv); }
  /// Whether the four corners of block (bu, bv) agree.
  bool uniform(const AdaptiveScratch& s, int bu, int bv) const {
    const int v = corner(s, bu, bv);
    return corner(s, bu + 1, bv) == v && corner(s, bu, bv + 1) == v && corner(s, bu + 1, bv + 1) == v;
  }

  // The steps of trace_adaptive(), in order.
  void trace_lattice_groups(const TraceSetup& setup, const PanelJob& job, AdaptiveScratch& s, int group_begin,
                            int group_end) const;
  long long trace_lattice(const TraceSetup& setup, const PanelJob& job, AdaptiveScratch& s) const;
  void queue_disagreeing_blocks(AdaptiveScratch& s) const;
  long long trace_rounds(const TraceSetup& setup, PanelJob& job, AdaptiveScratch& s) const;
  long long assumed_unblocked(const AdaptiveScratch& s) const;
  void write_cells(AdaptiveScratch& s, double* cell_out) const;
};

/// Lattice groups [group_begin, group_end) (packets of 4 x 4 lattice cells, row by row) into
/// s.lattice. Each ray is the one the full mode traces for its cell: its tile's base plus its
/// lane's offset.
void BlockGrid::trace_lattice_groups(const TraceSetup& setup, const PanelJob& job, AdaptiveScratch& s, int group_begin,
                                     int group_end) const {
  const int groups_u = (lattice_u + kTileSide - 1) / kTileSide;
  const double inv_k = 1.0 / k;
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
}

/// 1. The coarse lattice, in packets of 4 x 4 lattice cells. Returns its rays.
long long BlockGrid::trace_lattice(const TraceSetup& setup, const PanelJob& job, AdaptiveScratch& s) const {
  const int groups_u = (lattice_u + kTileSide - 1) / kTileSide;
  const int groups_v = (lattice_v + kTileSide - 1) / kTileSide;
  const int groups = groups_u * groups_v;
  tbb::parallel_for(tbb::blocked_range<int>(0, groups, 8), [&](const tbb::blocked_range<int>& range) {
    trace_lattice_groups(setup, job, s, range.begin(), range.end());
  });
  return static_cast<long long>(lattice_u) * lattice_v * k * k;
}

/// 2. Blocks whose corners disagree: marked traced and queued for the first round.
void BlockGrid::queue_disagreeing_blocks(AdaptiveScratch& s) const {
  for (int bv = 0; bv < blocks_v; ++bv) {
    for (int bu = 0; bu < blocks_u; ++bu) {
      if (!uniform(s, bu, bv)) {
        s.traced[static_cast<size_t>(bv) * blocks_u + bu] = 1;
        s.queue.push_back(bv * blocks_u + bu);
      }
    }
  }
}

/// 3. Rounds: trace the queued blocks, then queue each untraced neighbour that a traced block's
/// side contradicts. Returns the rays of the traced blocks.
long long BlockGrid::trace_rounds(const TraceSetup& setup, PanelJob& job, AdaptiveScratch& s) const {
  long long rays = 0;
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
        const int value = assumed(s, nu, nv);
        bool differs = false;
        if (column) {
          for (int j = j_begin; j < j_end && !differs; ++j)
            differs = s.counts[static_cast<size_t>(j) * m + fixed] != value;
        } else {
          for (int i = i_begin; i < i_end && !differs; ++i)
            differs = s.counts[static_cast<size_t>(fixed) * m + i] != value;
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
  return rays;
}

/// 4a. The unblocked samples of the blocks never traced, from their assumed values.
long long BlockGrid::assumed_unblocked(const AdaptiveScratch& s) const {
  long long total = 0;
  for (int bv = 0; bv < blocks_v; ++bv) {
    for (int bu = 0; bu < blocks_u; ++bu) {
      if (s.traced[static_cast<size_t>(bv) * blocks_u + bu] != 0) continue;
      const long long cells =
          static_cast<long long>(std::min(spacing, m - bu * spacing)) * std::min(spacing, n - bv * spacing);
      total += cells * assumed(s, bu, bv);
    }
  }
  return total;
}

/// 4b. Every cell's lit fraction into cell_out (index j*M + i): traced blocks from their counts,
/// the others from their assumed value.
///
/// Row by row, from a template per row of blocks: the uniform blocks' values are laid out once
/// per block row, each of its rows is one memcpy of the template and a patch per traced block.
/// Writing the 8 M N bytes is then the fill's whole cost; a store loop per block segment cost
/// twice that in loop overhead (perf: the fill was 60% of an adaptive step at 1000 x 1000).
/// Plain stores: the mask stays in the last-level cache, where streaming stores measured half
/// as fast (9 against 19 GB/s on the benchmark machine).
void BlockGrid::write_cells(AdaptiveScratch& s, double* cell_out) const {
  const double inv_samples = 1.0 / (static_cast<double>(k) * k);
  s.templates.resize(static_cast<size_t>(blocks_v) * m);
  tbb::parallel_for(tbb::blocked_range<int>(0, blocks_v, 2), [&](const tbb::blocked_range<int>& range) {
    for (int bv = range.begin(); bv < range.end(); ++bv) {
      double* row_template = s.templates.data() + static_cast<size_t>(bv) * m;
      const std::uint8_t* traced = s.traced.data() + static_cast<size_t>(bv) * blocks_u;
      for (int bu = 0; bu < blocks_u; ++bu) {
        const int i_begin = bu * spacing;
        std::fill(row_template + i_begin, row_template + std::min(i_begin + spacing, m),
                  assumed(s, bu, bv) * inv_samples);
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

}  // namespace

// The adaptive mode of one panel (see RaytraceOptions::adaptive for what it guarantees and why,
// and BlockGrid above for the lattice and its blocks).
long long trace_adaptive(const TraceSetup& setup, PanelJob& job, int spacing, AdaptiveScratch& s) {
  const BlockGrid grid(spacing, setup.k, job.cells_u, job.cells_v);
  s.counts.resize(static_cast<size_t>(grid.m) * grid.n);
  s.lattice.resize(static_cast<size_t>(grid.lattice_u) * grid.lattice_v);
  s.traced.assign(static_cast<size_t>(grid.blocks_u) * grid.blocks_v, 0);
  s.queue.clear();
  s.next.clear();
  job.count_out = s.counts.data();
  double* const cell_out = job.cell_out;
  job.cell_out = nullptr;  // written once at the end, traced and assumed cells alike

  long long rays = grid.trace_lattice(setup, job, s);
  grid.queue_disagreeing_blocks(s);
  rays += grid.trace_rounds(setup, job, s);
  add_unblocked(job, grid.assumed_unblocked(s));
  if (cell_out != nullptr) grid.write_cells(s, cell_out);

  job.cell_out = cell_out;
  job.count_out = nullptr;
  return rays;
}

}  // namespace umbra::raytrace_internal

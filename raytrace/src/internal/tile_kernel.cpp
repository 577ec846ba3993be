#include "internal/tile_kernel.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cstring>

namespace umbra::raytrace_internal {

namespace {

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

}  // namespace

void trace_packet(const TraceSetup& setup, bool through_body, bool through_panels, Packet& p) {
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

}  // namespace umbra::raytrace_internal

#include "internal/face_trace.hpp"

#include <algorithm>
#include <limits>

namespace umbra::raytrace_internal {

void trace_face_chunk(const TraceSetup& setup, const FaceBatch& batch, FaceChunk& chunk, Packet& p) {
  const std::vector<Vec3>& points = *batch.points;
  const FaceTriangle& tri = (*batch.triangles)[static_cast<std::size_t>(chunk.triangle)];
  // Origins in double relative to the scenes' centre, rounded once to float, like the cells'.
  const Vec3 shift = tri.lift - batch.centre;
  // Counted in locals and stored once: through the reference the compiler must store every
  // increment (the hot loop of the Earth's rays). The same additions in the same order.
  int lit = 0;
  Vec3 lit_sum = Vec3::Zero();
  for (std::size_t first = chunk.begin; first < chunk.end; first += kPacketSize) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kPacketSize, chunk.end - first));
    for (int l = 0; l < kPacketSize; ++l) {
      // A lane past the chunk's end repeats the last sample, masked off.
      const Vec3 o = points[first + static_cast<std::size_t>(std::min(l, lanes - 1))] + shift;
      p.rays.org_x[l] = static_cast<float>(o.x());
      p.rays.org_y[l] = static_cast<float>(o.y());
      p.rays.org_z[l] = static_cast<float>(o.z());
      p.rays.tfar[l] = std::numeric_limits<float>::infinity();
      p.valid[l] = l < lanes ? -1 : 0;
    }
    if (batch.through_body || batch.through_panels) {
      trace_packet(setup, batch.through_body, batch.through_panels, p);
    }
    if (!batch.sum_points && !batch.sample_lit) {
      for (int l = 0; l < lanes; ++l) lit += static_cast<int>(p.rays.tfar[l] >= 0.0f);
      continue;
    }
    for (int l = 0; l < lanes; ++l) {
      if (p.rays.tfar[l] >= 0.0f) {
        ++lit;
        lit_sum += points[first + static_cast<std::size_t>(l)];
        if (batch.sample_lit) batch.sample_lit[first + static_cast<std::size_t>(l)] = 1;
      }
    }
  }
  chunk.lit = lit;
  chunk.lit_sum = lit_sum;
}

void add_face_chunks(int t, std::size_t first, std::size_t count, std::vector<FaceChunk>& chunks,
                     std::size_t chunk_samples) {
  for (std::size_t begin = 0; begin < count; begin += chunk_samples) {
    FaceChunk chunk;
    chunk.triangle = t;
    chunk.begin = first + begin;
    chunk.end = first + std::min(count, begin + chunk_samples);
    chunks.push_back(chunk);
  }
}

}  // namespace umbra::raytrace_internal

#pragma once
// The receivers' samples (SolveOptions::faces): each triangle of a receiver is sampled n x n ways
// (triangle_samples(), receiver.hpp) and each sample casts one occlusion ray toward the Sun
// through the body and every panel, as 16-ray packets of the tile kernel's Packet. A step's
// samples are cut into chunks of fixed size that never straddle two triangles; each chunk's
// counts are its own, so the totals summed in chunk order are the same for any thread count.

#include "internal/tile_kernel.hpp"
#include "umbra/model/geometry.hpp"

#include <cstddef>
#include <vector>

namespace umbra::raytrace_internal {

/// Samples per chunk: whole packets, and enough rays that a task's overhead is small.
constexpr std::size_t kFaceChunkSamples = 16 * kPacketSize;

/// One receiver triangle of a batch.
struct FaceTriangle {
  int receiver = 0;  ///< index in ShadowSolver::receivers()
  double area_m2 = 0.0;
  int n = 1;                    ///< subdivisions: n^2 samples, each standing for area / n^2
  Vec3 lift = Vec3::Zero();     ///< start_offset() for the receiver's normal [m]
  std::size_t first = 0;        ///< its first sample in the batch
  long long lit = 0;            ///< unblocked samples, summed from its chunks
  Vec3 lit_sum = Vec3::Zero();  ///< sum of its unblocked sample points, body frame [m]
};

/// A run of one triangle's samples, [begin, end) of the batch, and what its rays found.
struct FaceChunk {
  int triangle = 0;  ///< index in the batch's triangles
  std::size_t begin = 0;
  std::size_t end = 0;
  int lit = 0;                  ///< unblocked samples
  Vec3 lit_sum = Vec3::Zero();  ///< sum of the unblocked sample points, body frame [m]
};

/// The read-only data of one batch's trace.
struct FaceBatch {
  const std::vector<Vec3>* points = nullptr;  ///< every sample, body frame [m]
  const std::vector<FaceTriangle>* triangles = nullptr;
  Vec3 centre = Vec3::Zero();  ///< the scenes' centre (their coordinates are relative to it) [m]
  bool through_body = false;   ///< the spacecraft has body triangles
  bool through_panels = false;
  /// When set (one entry per sample of `points`), each unblocked sample's entry is set to 1; a
  /// chunk writes only its own samples' entries. The reflection tracer's sources use it.
  char* sample_lit = nullptr;
  /// Whether chunks sum their lit points (lit_sum, for the lit centroid); the Earth's directions
  /// need only the counts, which a branch-free loop takes.
  bool sum_points = true;
};

/// Traces chunk's samples and sets its lit and (if batch.sum_points) lit_sum; depends only on its
/// arguments.
void trace_face_chunk(const TraceSetup& setup, const FaceBatch& batch, FaceChunk& chunk, Packet& p);

/// Appends the chunks of triangle `t` (its n^2 samples from `first`), of `chunk_samples` each (the
/// last one shorter), to `chunks`.
void add_face_chunks(int t, std::size_t first, std::size_t count, std::vector<FaceChunk>& chunks,
                     std::size_t chunk_samples = kFaceChunkSamples);

}  // namespace umbra::raytrace_internal

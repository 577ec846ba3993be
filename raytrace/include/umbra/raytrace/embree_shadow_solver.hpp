#pragma once
// Algorithm 1: ray-traced shadows. One occlusion ray per cell (or k x k per cell) from the panel
// toward the Sun through an Embree BVH of the body and the other panels; the cell is lit when the
// ray escapes. Embree stays behind this module's wall: this header does not include
// <embree3/rtcore.h> (the Embree objects live behind a pimpl) and umbra_raytrace links it PRIVATE.

#include "umbra/model/illumination.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/spacecraft.hpp"

#include <iosfwd>
#include <memory>
#include <string_view>

namespace umbra {

/// Settings of the ray-traced solver that are not per step.
struct RaytraceOptions {
  /// k: each cell is sampled by k x k rays at the centres of a k x k sub-grid (stratified), and its
  /// lit fraction is (unblocked rays) / k^2. At least 1; scenario files allow up to
  /// Limits::kMaxSamplesPerCell, the solver itself up to 256.
  int samples_per_cell = 1;
  /// Trace 16-ray packets with rtcOccluded16 (fast). false traces exactly the same rays one at a
  /// time with rtcOccluded1, as a reference for tests.
  bool use_packets = true;
  /// Skip the rays that cannot reach an occluder: per step, the body's bounding box and each other
  /// panel are projected along the Sun onto the panel, and tiles of cells outside those footprints
  /// (grown by a margin ~100 times Embree's float error) are lit without calling Embree. The result
  /// is the same, cell for cell; false traces every ray through every scene, as a reference.
  bool cull = true;
  /// Adaptive tracing: rays in proportion to the shadow's boundary instead of the panel's area.
  ///
  /// The cells at every adaptive_spacing-th column and row (and the last column and row) form a
  /// coarse lattice, traced first. The lattice cuts the panel into blocks of spacing x spacing
  /// cells, each with four lattice cells as corners; a block whose corners agree (same number of
  /// unblocked samples) is taken to be uniform, a block whose corners disagree is traced cell by
  /// cell. Then, round after round, every traced block whose cells along a side differ from the
  /// value assumed for the untraced block on that side has that neighbour traced too, until no
  /// block changes. Rays are the same, bit for bit, as in the full mode.
  ///
  /// Guarantee: the per-cell result equals the full mode's wherever the cell's region (the
  /// 4-connected set of cells with its full-mode value) contains at least one traced cell; a
  /// region that contains a lattice cell is always found, and then traced out to its whole
  /// boundary. So every shadow, and every lit gap in a shadow, that covers a spacing x spacing
  /// square of cells is exact; a feature that fits between lattice cells (narrower than the
  /// spacing in some direction, e.g. the shadow of a thin boom) can be missed entirely. Choose the
  /// spacing below the narrowest feature that matters, in cells. Deterministic and bit-identical
  /// for any thread count, like the full mode.
  bool adaptive = false;
  /// Lattice pitch of the adaptive mode [cells]: a multiple of 4 (blocks are whole 4 x 4 ray
  /// packets), 4 ... 1024. 8 keeps features of 8 cells (8 mm at 1 mm cells) and decides 1/42 of
  /// the rays of the default scenario's wing at 1000 x 1000 cells (BENCHMARKS.md).
  int adaptive_spacing = 8;
  /// Receivers (SolveOptions::faces): samples per square metre of a receiver's surface. Each of
  /// its triangles is cut into n x n sub-triangles with n^2 >= area * density
  /// (triangle_subdivisions(), receiver.hpp) and one ray from each sub-triangle's centroid decides
  /// it. 10000 is a 1 cm pitch, for code that builds the solver itself; scenarios use their
  /// solver.face_samples_per_m2 (kDefaultFaceSamplesPerM2 when unset). Positive and finite.
  double face_samples_per_m2 = 10000.0;
  /// The Earth's light (BodyFrameState::earth): samples per square metre of every receiver (the
  /// body faces and both sides of every panel, whether or not SolveOptions::faces is set), for one
  /// occlusion ray per sample and per direction of the source. The Earth's field varies slowly over
  /// a panel, so this grid is much coarser than the Sun's: each triangle is cut into n x n
  /// sub-triangles with n^2 >= area * density and n >= kMinEarthSubdivisions, i.e. a 10 cm pitch by
  /// default and at least 2 x 16 samples per panel side. The error of a side's irradiance is at most
  /// sum_i w_i cos_i times triangle_sample_area_bound() of the shadow boundary along d_i over the
  /// side's area (docs/models.md). Positive and finite.
  double earth_samples_per_m2 = kDefaultEarthSamplesPerM2;
};

/// Fewest subdivisions of a receiver triangle for the Earth's rays (RaytraceOptions::earth_samples_per_m2).
inline constexpr int kMinEarthSubdivisions = 4;

/// n for a receiver triangle of `area_m2` on the Earth's grid: triangle_subdivisions() at
/// `earth_samples_per_m2`, at least kMinEarthSubdivisions. compare's bound uses the same n.
int earth_subdivisions(double area_m2, double earth_samples_per_m2);

std::ostream& operator<<(std::ostream& os, const RaytraceOptions& options);

/// Embree ray tracer bound to one spacecraft. The body is a static Embree scene of its own, built
/// once in the constructor and never touched again; the panels are a second, small scene, so a
/// step that moves panels (BodyFrameState::panel_poses) rebuilds only that one. A panel's rays
/// are traced through the panel scene only when another panel can stand between it and the Sun.
/// With SolveOptions::faces every receiver the Sun is in front of is sampled too
/// (face_samples_per_m2), each sample's ray traced through the body and all the panels, unculled;
/// with faces off a step costs what it did before.
///
/// Not thread-safe: solve() updates the panel geometry and reuses scratch buffers, so use one solver
/// per thread (solve() itself runs on all cores through oneTBB). Results are bit-identical for any
/// number of threads.
class EmbreeShadowSolver final : public ShadowSolver {
 public:
  /// Builds the Embree scene. Throws InternalError if Embree fails (a bug, never bad input: the
  /// spacecraft is validated when the scenario is parsed) or if the options are out of range.
  explicit EmbreeShadowSolver(const Spacecraft& spacecraft, const RaytraceOptions& options = {});
  ~EmbreeShadowSolver() override;

  EmbreeShadowSolver(const EmbreeShadowSolver&) = delete;
  EmbreeShadowSolver& operator=(const EmbreeShadowSolver&) = delete;
  EmbreeShadowSolver(EmbreeShadowSolver&&) noexcept;
  EmbreeShadowSolver& operator=(EmbreeShadowSolver&&) noexcept;

  std::string_view method() const override { return "raytrace"; }
  const RaytraceOptions& options() const;
  /// Rays the last solve() decided one by one, over all panels: traced through Embree or culled as
  /// out of every occluder's reach; cells the adaptive mode takes as uniform are not counted. A
  /// diagnostic: the adaptive mode's saving.
  long long last_ray_count() const;
  /// Rays the last solve() traced for the receivers (SolveOptions::faces): one per sample of every
  /// receiver the Sun is in front of; 0 with faces off. Not part of last_ray_count().
  long long last_face_ray_count() const;
  /// Rays the last solve() traced for the Earth's light (BodyFrameState::earth): per direction, one
  /// per Earth sample of every receiver in front of which it lies and that an occluder can reach.
  long long last_earth_ray_count() const;

 private:
  /// Applies the step's panel poses to the panel scene (poses equal to the previous call's cost
  /// nothing), then traces every panel the Sun reaches.
  void solve_lit_panels(const SolveStep& step, Illumination& out) override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace umbra

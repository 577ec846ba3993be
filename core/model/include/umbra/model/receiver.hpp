#pragma once
// Every surface that receives sunlight: each body part's face groups (the faces sharing a normal,
// as faces.csv names them: `bus:+x`) and each panel's front and back. Both solvers compute the lit
// area and its centroid of every receiver (SolveOptions::faces); SRP (srp.hpp) and the thermal
// outputs are built on them.

#include "umbra/model/geometry.hpp"
#include "umbra/model/spacecraft.hpp"

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace umbra {

using Triangle3 = std::array<Vec3, 3>;

enum class ReceiverKind { body_face, panel_front, panel_back };

struct Receiver {
  std::string name;  ///< `<part>:+x`, `<part>:n<k>`, `<part>:+x:back` (two-sided parts), `<panel>:front`, `<panel>:back`
  ReceiverKind kind = ReceiverKind::body_face;
  int index = -1;  ///< body_face: the part (Spacecraft::parts); panel sides: the panel
  /// body_face: the receiving side's unit normal and the group's triangles, wound so that
  /// (b - a) x (c - a) points along it (they may lie in several parallel planes: an L-shaped part's
  /// two +x faces). Panel sides: empty; receiver_geometry() gives them at the step's pose.
  Vec3 normal = Vec3::UnitZ();
  std::vector<Triangle3> triangles;
  /// body_face: each triangle's index in its part's mesh (TriangleMesh::faces()), in `triangles`
  /// order, so a picture can map a hit triangle back to its receiver. Panel sides: empty.
  std::vector<int> faces;
  double area_m2 = 0.0;
  std::optional<OpticalProperties> optical;
  /// The receiver on the other side of the same surface (a panel's other side, a two-sided part's
  /// `:back` and its front), or -1 (a face of a closed part: its other side is inside the body).
  int opposite = -1;
};

/// Parts with more distinct face normals than this (curved CAD surfaces, thousands of facets) are
/// not split into receivers: a group per facet would be noise, not a face an engineer can place
/// a radiator on. They still shade every receiver.
inline constexpr int kMaxFaceGroupsPerPart = 64;

/// The spacecraft's receivers: for each part in order its face groups (normals equal to 1e-6; for a
/// two-sided part each group followed by its back, `:back`), then for each panel its front and back.
/// Parts with more than `max_groups_per_part` normals are left out and named in `skipped`.
std::vector<Receiver> make_receivers(const Spacecraft& spacecraft, int max_groups_per_part = kMaxFaceGroupsPerPart,
                                     std::vector<std::string>* skipped = nullptr);

/// A receiver's receiving normal and triangles at the step's pose: a face's own, a panel side's from
/// the posed panel (its rectangle as two triangles, wound along the front's or the back's normal).
void receiver_geometry(const Receiver& receiver, const std::vector<Panel>& posed_panels, Vec3& normal,
                       std::vector<Triangle3>& triangles);

/// The centroid of a set of triangles (area-weighted) [m]; zero for no area.
Vec3 triangles_centroid(std::span<const Triangle3> triangles);

// Stratified sampling of a receiver (the ray tracer's pattern, and the bound on its error).
//
// A triangle is cut into n x n congruent sub-triangles by three families of n - 1 lines parallel
// to its sides; one sample sits at each sub-triangle's centroid and stands for its area A / n^2.
// A sample is wrong only when the exact shadow boundary passes through its sub-triangle; a straight
// segment meets at most |extent across family f| / spacing_f + 1 lines of each family and so
// visits at most (those crossings) + 1 sub-triangles.

/// The receiver density of a scenario that does not set solver.face_samples_per_m2, and so of
/// `compare`'s bound, which must use the rays' own density: a 5 cm pitch, which keeps a run's face
/// rays near its panel rays for a small bus (BENCHMARKS.md, "Receivers").
inline constexpr double kDefaultFaceSamplesPerM2 = 400.0;

/// The ray tracer's grid for the Earth's light (RaytraceOptions::earth_samples_per_m2) unless set
/// otherwise, and so `compare`'s: a 10 cm pitch, the Earth's field varying slowly over a panel.
inline constexpr double kDefaultEarthSamplesPerM2 = 100.0;

/// n for a triangle of `area_m2` at `samples_per_m2`: n^2 >= area * density, at least 1, at most 4096.
int triangle_subdivisions(double area_m2, double samples_per_m2);

/// The n^2 sample points of `tri`, appended to `out`.
void triangle_samples(const Triangle3& tri, int n, std::vector<Vec3>& out);

/// Upper bound on |lit area(samples) - lit area(exact)| [m^2] for `tri` sampled n ways, given the
/// exact shadow boundary as segments in the triangle's plane (parts outside the triangle are clipped
/// away here, so the boundary of a whole receiver can be passed to each of its triangles).
double triangle_sample_area_bound(const Triangle3& tri, int n, std::span<const std::array<Vec3, 2>> boundary);

}  // namespace umbra

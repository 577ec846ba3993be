#pragma once
// The spacecraft in its body frame: rigid body parts (meshes) and flat rectangular solar panels.

#include "umbra/model/geometry.hpp"
#include "umbra/model/mesh.hpp"

#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace umbra {

/// How a surface turns the light it receives into force (solar radiation pressure): the fractions
/// reflected specularly and diffusely (Lambertian); the rest, 1 - specular - diffuse, is absorbed.
/// Each in [0, 1] and their sum at most 1 (the scenario reader checks, with the key path).
struct OpticalProperties {
  double specular = 0.0;  ///< rs
  double diffuse = 0.0;   ///< rd
  /// Infrared emissivity in [0, 1]: how a plate's re-emitted power divides between its two sides
  /// (SrpConfig::reemission, srp.hpp). Needed only on panels when re-emission is on.
  std::optional<double> emissivity = std::nullopt;
  double absorbed() const { return 1.0 - specular - diffuse; }
};

/// A rectangular solar panel in the body frame, divided into an M x N grid of cells.
///
/// The panel spans origin + s*u + t*v for s in [0, length_m], t in [0, width_m]. Its lit face is
/// the side its normal n = u x v points to. Cell (i, j) covers s in [i, i+1] * length_m / M and
/// t in [j, j+1] * width_m / N; results store cell (i, j) at index j*M + i.
struct Panel {
  std::string name;
  Vec3 origin_m = Vec3::Zero();  ///< corner at (s, t) = (0, 0) [m], body frame
  Vec3 u = Vec3::UnitX();        ///< unit edge direction along the length
  Vec3 v = Vec3::UnitY();        ///< unit edge direction along the width, orthogonal to u
  double length_m = 1.0;         ///< extent along u [m]
  double width_m = 1.0;          ///< extent along v [m]
  int cells_u = 1;               ///< M: cells along u
  int cells_v = 1;               ///< N: cells along v
  /// The lit (front) face's and the back face's optical properties; none: the panel has no SRP
  /// model (an invented default would be an invented force).
  std::optional<OpticalProperties> optical;
  std::optional<OpticalProperties> optical_back;

  /// A panel with its corner (s, t) = (0, 0) at `corner`, checked: u and v unit and orthogonal
  /// within 1e-9, sizes positive and finite, at least one cell each way. Throws
  /// std::invalid_argument otherwise (it is for code and tests; the scenario reader reports bad
  /// input itself, with the key path).
  static Panel from_corner(std::string name, const Vec3& corner, const Vec3& u, const Vec3& v, double length_m,
                           double width_m, int cells_u, int cells_v);

  Vec3 normal() const { return u.cross(v); }
  double area_m2() const { return length_m * width_m; }
  int cell_count() const { return cells_u * cells_v; }
  double cell_length_m() const { return length_m / cells_u; }
  double cell_width_m() const { return width_m / cells_v; }
  /// The body-frame point at panel coordinates (s, t) [m].
  Vec3 point(double s, double t) const { return origin_m + s * u + t * v; }
  /// Panel coordinates (s, t) of a body-frame point projected orthogonally onto the panel plane.
  Vec2 coordinates(const Vec3& p) const { return {(p - origin_m).dot(u), (p - origin_m).dot(v)}; }
  /// The four corners, counter-clockwise seen from the lit side.
  std::array<Vec3, 4> corners() const;
  /// The same panel moved rigidly (for steering): pose maps the scenario pose to the current one.
  Panel transformed(const Eigen::Isometry3d& pose) const;
};

/// One rigid part of the body (a box, inline triangles or a mesh file), kept apart so that
/// per-part properties (convexity, closedness) can be decided once.
struct BodyPart {
  BodyPart() = default;
  /// {label, mesh} as before the optical keys existed: brace-initialised parts stay short.
  BodyPart(std::string label_in, TriangleMesh mesh_in, bool two_sided_in = false,
           std::optional<OpticalProperties> optical_in = std::nullopt)
      : label(std::move(label_in)), mesh(std::move(mesh_in)), two_sided(two_sided_in), optical(optical_in) {}

  std::string label;  ///< the part's `name` in the scenario, or `part<i>`
  TriangleMesh mesh;
  /// Its faces receive light on both sides (a sheet, an open dish); otherwise on the side their
  /// winding's normal points to.
  bool two_sided = false;
  std::optional<OpticalProperties> optical;  ///< none: no SRP model for its faces
};

/// What becomes of the power a surface absorbs, for SRP: nothing (it is not re-emitted, or not
/// modelled), or `instant`: re-emitted at once as Lambertian infrared from the plate's side(s) by
/// their emissivities (srp.hpp, emission_fraction).
enum class Reemission { none, instant };

/// Where solar radiation pressure acts from: the torque is taken about the centre of mass.
struct SrpConfig {
  Vec3 center_of_mass_m = Vec3::Zero();  ///< body frame [m]
  std::optional<double> mass_kg;         ///< with a mass, the acceleration too
  /// Interactions of the light followed: 1 is the direct light alone (its reflections leave);
  /// N > 1 traces the reflected light onto other surfaces N - 1 more times (srp.hpp, ReflectedSrp).
  int bounces = 1;
  Reemission reemission = Reemission::none;
};

struct Spacecraft {
  std::vector<BodyPart> parts;
  std::vector<Panel> panels;
  /// With it, every receiver (receiver.hpp) has optical properties and a step's SRP is defined.
  std::optional<SrpConfig> srp;

  /// All parts merged into one mesh (the occluder set).
  TriangleMesh merged_body() const;
  /// Bounding box of the body parts and the panels together.
  Eigen::AlignedBox3d bounds() const;
};

std::ostream& operator<<(std::ostream& os, const Panel& panel);

}  // namespace umbra

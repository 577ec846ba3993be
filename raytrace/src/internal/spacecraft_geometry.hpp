#pragma once
// The spacecraft as Embree geometry, shared by the shadow solver and the renderer so that both
// trace exactly the same triangles: the body parts in one triangle geometry, each panel a quad of
// its own (so steering rewrites four vertices). Coordinates are relative to a centre (the
// spacecraft's bounding-box centre) before rounding to float, so float error is a fraction of the
// spacecraft's size however far from the origin the model was built.

#include "internal/embree_handles.hpp"
#include "umbra/model/spacecraft.hpp"

#include <Eigen/Geometry>

#include <vector>

namespace umbra::raytrace_internal {

/// Every body part's triangles in one committed geometry, at `quality`; an empty handle when the
/// spacecraft has no body triangles. `what` names the caller in Embree error messages.
GeometryHandle make_body_geometry(EmbreeDevice& device, const Spacecraft& spacecraft, const Vec3& centre,
                                  RTCBuildQuality quality, const char* what);

/// Where each part's triangles start in make_body_geometry's one geometry: the parts are merged in
/// order, each part's faces in its mesh's order, so part p's face f has primitive ID first[p] + f.
/// One more entry at the end: the total.
std::vector<unsigned> body_part_first_face(const Spacecraft& spacecraft);

/// A panel's two triangles (corners() order, a convex quad), committed, at `quality`.
GeometryHandle make_panel_geometry(EmbreeDevice& device, const Panel& panel, const Vec3& centre,
                                   RTCBuildQuality quality, const char* what);

/// Rewrites a panel geometry's four vertices for the panel's current pose and recommits it.
void write_panel_vertices(RTCGeometry geometry, const Panel& panel, const Vec3& centre);

/// The panels of a traced scene and their poses: as the scenario gives them, as last posed, the
/// poses that moved them there, and one Embree geometry each (made by the owner, which also owns
/// the scene they are attached to).
struct PosedPanels {
  std::vector<Panel> scenario;                   ///< scenario poses
  std::vector<Panel> current;                    ///< as last posed
  std::vector<Eigen::Isometry3d> applied_poses;  ///< what moved `scenario` to `current`
  std::vector<GeometryHandle> geometry;          ///< panel p's quad, scenario order

  PosedPanels() = default;
  /// At the scenario poses (identity poses applied); no geometry yet.
  explicit PosedPanels(const std::vector<Panel>& panels);

  /// Moves the panels to `poses` (one per panel, or none for the scenario poses): each panel p whose
  /// pose differs from applied_poses[p] (bit-exact comparison on purpose: an unchanged pose must
  /// give an unchanged scene) becomes current[p] = scenario[p] moved by it, and its geometry's
  /// vertices are rewritten about `centre`. Returns whether any panel moved: the owner then
  /// recommits its scene.
  bool apply(const std::vector<Eigen::Isometry3d>& poses, const Vec3& centre);
};

/// What every tracer of a spacecraft (the shadow solver, the reflection tracer) traces through:
/// the body's static scene and the panels' dynamic one, with the frame they are built in.
struct SpacecraftScenes {
  Vec3 centre = Vec3::Zero();   ///< the bounding box's centre, body frame [m]
  double extent_m = 0.0;        ///< the box's largest side [m]
  double origin_offset_m = 0.0; ///< kOriginOffsetRel x extent: how far rays start off a surface [m]
  SceneHandle body_scene;       ///< committed; empty of geometry when the body has no triangles
  SceneHandle panel_scene;      ///< committed, one geometry per panel (attached in panel order)
  GeometryHandle body;          ///< empty when the body has no triangles
  PosedPanels panels;           ///< at the scenario poses, with their geometries
};

/// Builds both scenes on `device`; `what` names the caller in Embree error messages.
SpacecraftScenes make_spacecraft_scenes(EmbreeDevice& device, const Spacecraft& spacecraft, const char* what);

}  // namespace umbra::raytrace_internal

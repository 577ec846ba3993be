#pragma once
// The spacecraft as Embree geometry, shared by the shadow solver and the renderer so that both
// trace exactly the same triangles: the body parts in one triangle geometry, each panel a quad of
// its own (so steering rewrites four vertices). Coordinates are relative to a centre (the
// spacecraft's bounding-box centre) before rounding to float, so float error is a fraction of the
// spacecraft's size however far from the origin the model was built.

#include "internal/embree_handles.hpp"
#include "umbra/model/spacecraft.hpp"

namespace umbra::raytrace_internal {

/// Every body part's triangles in one committed geometry, at `quality`; an empty handle when the
/// spacecraft has no body triangles. `what` names the caller in Embree error messages.
GeometryHandle make_body_geometry(EmbreeDevice& device, const Spacecraft& spacecraft, const Vec3& centre,
                                  RTCBuildQuality quality, const char* what);

/// A panel's two triangles (corners() order, a convex quad), committed, at `quality`.
GeometryHandle make_panel_geometry(EmbreeDevice& device, const Panel& panel, const Vec3& centre,
                                   RTCBuildQuality quality, const char* what);

/// Rewrites a panel geometry's four vertices for the panel's current pose and recommits it.
void write_panel_vertices(RTCGeometry geometry, const Panel& panel, const Vec3& centre);

}  // namespace umbra::raytrace_internal

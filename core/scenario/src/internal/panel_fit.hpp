#pragma once
// The best-fit rectangle of a mesh part, for "panels_from_mesh": a CAD model's solar panel is a
// flat rectangle (often two triangles, sometimes a thin slab) that becomes a Panel with cells.

#include "umbra/model/mesh.hpp"
#include "umbra/model/spacecraft.hpp"

namespace umbra::internal {

/// A vertex may lie this far from the fitted plane, relative to the rectangle's diagonal, before
/// the part counts as not planar: 1 mm on a 1 m panel, above CAD export noise (float32 vertices
/// hold ~1e-7 relative), well below a real bend or a slab's thickness.
constexpr double kPanelPlanarityTolerance = 1e-3;
/// The part's triangles, projected on the plane, must cover the rectangle to this relative
/// tolerance (1 %): a trapezoid, an L or a panel with a cut-out corner is reported.
constexpr double kPanelFillTolerance = 0.01;

struct PanelFit {
  Panel panel;             ///< name empty, 1 x 1 cells; u along the longer side, u x v the lit side
  double planarity_m = 0;  ///< largest vertex distance from the plane [m]
  double fill_ratio = 0;   ///< projected triangle area / rectangle area (2 for a closed slab)
  bool planar = true;
  bool rectangular = true;
  bool winding_decides = true;  ///< false: the faces' normals cancel (closed or two-sided), side is a guess
};

/// Plane by principal components of the vertices (the normal is the direction of least spread),
/// lit side from the area-weighted face normals, then the minimum-area rectangle of the projected
/// convex hull (one of its sides lies along a hull edge: Freeman & Shapira 1975), so a square
/// panel's edges are found too, where principal axes would be arbitrary. Precondition: mesh not empty.
PanelFit fit_panel_rectangle(const TriangleMesh& mesh);

}  // namespace umbra::internal

#include "umbra/projection/contour_projection_solver.hpp"

#include "internal/cell_coverage.hpp"
#include "internal/clip.hpp"
#include "internal/contour_shadow.hpp"
#include "internal/panel_frame.hpp"
#include "internal/polygon_union.hpp"
#include "internal/receiver_plane.hpp"
#include "internal/silhouette.hpp"
#include "umbra/model/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <ostream>
#include <span>

namespace umbra {

namespace {

// Body points closer to a panel's plane than this fraction of the spacecraft's size count as behind
// the panel. A panel mounted flush on a body face has that face in its own plane, where the computed
// height is rounding, ~1e-16 of the distances involved; without a margin such a face would project
// onto the panel and shadow all of it. The price is a slab of this thickness ignored in front of the
// panel, whose shadow is at most 1e-12 * tan(incidence) of the size wide: 6e-10 at 89.9 deg.
constexpr double kSunSideTolRel = 1e-12;

// Triangles of one face group whose heights along the normal overlap within this fraction of the
// spacecraft's size lie in one plane. The group's normals agree to 1e-6 (make_receivers), so a
// "flat" CAD face may be that far from flat; an L-shaped part's two faces are a step apart, far more.
constexpr double kPlaneTolRel = 1e-6;

// A shaded panel front whose lit area, the rectangle's less the shadow's, is at or below this
// fraction of the rectangle is wholly shaded: the difference is then the areas' rounding.
constexpr double kEmptyLitRel = 1e-12;

// Where a body part lies relative to one panel, from its bounding box first.
enum class Extent { behind, misses, front, straddles };

// +1 when the stored normals of a closed, consistently wound mesh point outward (positive enclosed
// volume by the divergence theorem, V = sum over faces of a.(b x c) / 6), -1 when inward. Taken about
// the box centre so the triple products stay small for bodies far from the origin.
int outward_sign(const TriangleMesh& mesh) {
  const Vec3 c = mesh.bounds().center();
  double six_volume = 0.0;
  for (const auto& f : mesh.faces()) {
    const Vec3 a = mesh.vertices()[f[0]] - c;
    const Vec3 b = mesh.vertices()[f[1]] - c;
    const Vec3 d = mesh.vertices()[f[2]] - c;
    six_volume += a.dot(b.cross(d));
  }
  return six_volume >= 0.0 ? 1 : -1;
}

struct PartState {
  const TriangleMesh* mesh = nullptr;
  OccluderPath path = OccluderPath::face_union;
  std::optional<SilhouetteExtractor> extractor;
  std::optional<ContourShadow> contour;  // non-convex parts: the shadow from contour edges
  bool contour_current = false;  // the whole contour toward this step's Sun
  bool contour_for_one = false;  // a receiver's own contour was taken this step (classify_for)
  ContourLoops loops;
  std::vector<int> used_vertices;  // welded representatives referenced by faces
  std::array<Vec3, 8> box_corners;
  bool loops_current = false;
  bool classified_current = false;
  ContourLoops traced;  // SilhouetteExtractor::trace_convex(), convex parts only
  bool traced_ok = false;
  bool traced_current = false;
};

// The walks of add_cut_convex_traced() on one convex part's surface, for one panel: half-edge h
// runs from(h) -> to(h) in face h / 3; crossings of the plane h = eps go to `points`. Panel
// coordinates of a vertex are computed once per call (local[v] is current when stamp[v] ==
// stamp_now): the walks meet each vertex several times.
class ConvexCut {
 public:
  ConvexCut(const TriangleMesh& mesh, const SilhouetteExtractor& extractor, const PanelFrame& frame, const Vec3& sun,
            std::vector<Vec3>& local, std::vector<unsigned>& stamp, unsigned stamp_now, std::vector<Vec2>& points)
      : vertices_(mesh.vertices()),
        faces_(mesh.faces()),
        welded_(mesh.welded_index()),
        twins_(extractor.twins()),
        extractor_(extractor),
        frame_(frame),
        sun_(sun),
        local_(local),
        stamp_(stamp),
        stamp_now_(stamp_now),
        points_(points) {}

  int from(int h) const { return welded_[faces_[h / 3][h % 3]]; }
  int to(int h) const { return welded_[faces_[h / 3][(h % 3 + 1) % 3]]; }
  static int next(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
  static int prev(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }

  const Vec3& local_of(int v) {
    if (stamp_[v] != stamp_now_) {
      local_[v] = frame_.local(vertices_[v]);
      stamp_[v] = stamp_now_;
    }
    return local_[v];
  }
  double height(int v) { return local_of(v).z(); }
  bool above(int v) { return height(v) > frame_.eps; }

  /// Appends where half-edge h crosses the plane, computed from the edge's smaller vertex
  /// whichever face reaches it.
  void emit(int h) {
    const Vec3 a = local_of(std::min(from(h), to(h)));
    const Vec3 b = local_of(std::max(from(h), to(h)));
    const double da = a.z() - frame_.eps;
    const double db = b.z() - frame_.eps;
    Vec3 x = a + (b - a) * (da / (da - db));
    x.z() = frame_.eps;
    points_.push_back(frame_.project(x));
  }

  /// The cut's arc across the lit region from loop half-edge g (entering the plane's upper side),
  /// walked face to face through lit faces back to the loop. False when the walk fails.
  bool walk_lit_arc(int g) {
    emit(g);
    for (size_t guard = 0; guard <= faces_.size(); ++guard) {
      const int n1 = next(g);  // g runs p -> q in a lit face; n1 is q -> r, next(n1) is r -> p
      const int c = above(to(n1)) != above(to(g)) ? n1 : next(n1);
      emit(c);
      const int t = twins_[c];
      if (t < 0) return false;
      const double cos_t = extractor_.lit_cosine(t / 3, sun_);
      if (cos_t < -SilhouetteExtractor::kEdgeOnCos) return true;  // back at the loop
      if (!(cos_t > SilhouetteExtractor::kEdgeOnCos)) return false;
      g = t;
    }
    return false;
  }

  /// Climbs from vertex u toward the highest vertex until an edge reaches above the plane:
  /// `crossing` is that half-edge, or -1 when no vertex is above. False when the walk fails.
  bool climb_to_plane(int u, int& crossing) {
    crossing = -1;
    double hu = height(u);
    const int vertex_count = static_cast<int>(vertices_.size());
    for (int steps = 0; crossing < 0; ++steps) {
      if (steps > vertex_count) return false;
      const int first = extractor_.out_half_edge(u);
      int best = -1;
      double best_h = hu;
      int h = first;
      do {
        const double hw = height(to(h));
        if (hw > frame_.eps) {
          crossing = h;
          break;
        }
        if (hw > best_h) {
          best = to(h);
          best_h = hw;
        }
        h = twins_[prev(h)];
        if (h < 0) return false;
      } while (h != first);
      if (crossing >= 0) break;
      if (best < 0) return true;  // on a convex surface a vertex with no higher neighbour is the highest
      u = best;
      hu = best_h;
    }
    return true;
  }

  /// The whole ring from half-edge g0 across the plane. Walk: g runs from p to q across the plane;
  /// in the face on its other side, the edge from p to that face's third vertex r is crossed when r
  /// is on the other side from p, else the edge from r to q is. Either way the next edge starts on
  /// p's side: one new height a face. False when the walk fails.
  bool walk_ring(int g0) {
    int g = g0;
    const bool p_above = above(from(g));
    for (size_t guard = 0;; ++guard) {
      if (guard > faces_.size()) return false;
      emit(g);
      const int t = twins_[g];
      if (t < 0) return false;
      const int n1 = next(t);  // p -> r
      const int r = to(n1);
      g = above(r) != p_above ? n1 : next(n1);  // p -> r, or r -> q
      if (g == g0) break;
    }
    return true;
  }

 private:
  const std::vector<Vec3>& vertices_;
  const std::vector<TriangleMesh::Face>& faces_;
  const std::vector<int>& welded_;
  const std::vector<int>& twins_;
  const SilhouetteExtractor& extractor_;
  const PanelFrame& frame_;
  const Vec3& sun_;
  std::vector<Vec3>& local_;
  std::vector<unsigned>& stamp_;
  unsigned stamp_now_;
  std::vector<Vec2>& points_;
};

}  // namespace

std::ostream& operator<<(std::ostream& os, OccluderPath path) {
  switch (path) {
    case OccluderPath::convex: return os << "convex";
    case OccluderPath::silhouette_union: return os << "silhouette-union";
    case OccluderPath::face_union: return os << "face-union";
  }
  return os << "?";
}

struct ContourProjectionSolver::Impl {
  Spacecraft spacecraft;
  std::vector<PartState> parts;
  const std::vector<Panel>* posed = nullptr;  // panels at the current step's pose (ShadowSolver's)
  std::vector<ShadowRegion> shadows;
  double sun_side_tol = 0.0;
  Vec3 sun = Vec3::UnitZ();

  // Scratch, reused across panels and steps.
  std::vector<Vec3> local;      // per vertex (a_u, a_v, h) for the current panel
  std::vector<unsigned> stamp;  // add_cut_convex_traced(): local[v] is current when stamp[v] == stamp_now
  unsigned stamp_now = 0;
  size_t cut_split = 0;  // add_cut_convex_traced(): points before it are the loop's, after it the ring's
  std::vector<Vec2> points, hull, candidates, piece, polygon;
  ShadowRegion convex_pieces;
  ShadowRegion contour_loops;  // ContourShadow::loops() of one part
  PolygonUnion polygon_union;
  bool union_active = false;
  CellCoverage coverage;

  // Face receivers: per receiver its planes (body faces framed once here; a panel side's one plane
  // at each step's pose), and the last step's boundary and lit rings, per receiver.
  std::vector<std::vector<ReceiverPlane>> receiver_planes_of;
  std::vector<std::vector<std::array<Vec3, 2>>> face_boundary;
  std::vector<std::vector<std::vector<Vec3>>> face_lit_rings;
  // Per receiver: its boundary and lit rings are still to be made from this step's panel shadow
  // (a shaded panel front, whose area and centroid need no polygon operation): made when read.
  std::vector<int> face_rings_pending;  // the panel whose shadow it is, or -1
  ShadowRegion face_shadow, face_lit;
  PolygonUnion lit_union;

  explicit Impl(const Spacecraft& sc);
  void frame_receivers(const std::vector<Receiver>& receivers);
  void solve_face(const Receiver& receiver, int r, const ShadowRegion* known_shadow, FaceIllumination& out);
  void lit_of_plane(const ReceiverPlane& plane, const ShadowRegion& shadow, int r);
  void make_pending_face_rings();
  static void add_lit_rings(const ShadowRegion& lit, const Panel& rect, std::vector<std::vector<Vec3>>& rings,
                            size_t& used);
  void shadow_on(const PanelFrame& frame, int skip_panel, ShadowRegion& region);
  Extent extent_of(const PartState& part, const PanelFrame& frame);
  void compute_local(const PartState& part, const PanelFrame& frame);
  const ContourLoops& loops_of(PartState& part);
  const ContourLoops* traced_loop_of(PartState& part);
  bool add_cut_convex_traced(PartState& part, const ContourLoops& loop, const PanelFrame& frame);
  std::span<const FaceSide> sides_of(PartState& part);
  void add_convex_body(PartState& part, const PanelFrame& frame);
  void add_union_body(PartState& part, const PanelFrame& frame);
  void add_faces_one_by_one(PartState& part, const PanelFrame& frame);
  void add_panel_occluder(const Panel& occluder, const PanelFrame& frame);
  void add_face(const TriangleMesh::Face& face, const PanelFrame& frame);
  void clip_to_sun_side(std::span<const Vec3> local_polygon, const PanelFrame& frame, std::vector<Vec2>& out) const;
  void add_convex_piece(const PanelFrame& frame, size_t split = static_cast<size_t>(-1));
  void start_union(const PanelFrame& frame);
};

ContourProjectionSolver::Impl::Impl(const Spacecraft& sc) : spacecraft(sc) {
  const Eigen::AlignedBox3d bounds = spacecraft.bounds();
  const double scale = bounds.isEmpty() ? 1.0 : std::max(bounds.diagonal().norm(), 1e-300);
  sun_side_tol = kSunSideTolRel * scale;

  size_t max_vertices = 0;
  parts.resize(spacecraft.parts.size());
  for (size_t p = 0; p < parts.size(); ++p) {
    PartState& part = parts[p];
    const TriangleMesh& mesh = spacecraft.parts[p].mesh;
    part.mesh = &mesh;
    const bool consistent = mesh.is_consistently_wound();
    const int sign = consistent ? outward_sign(mesh) : 1;
    part.path = !consistent ? OccluderPath::face_union
                            : (mesh.is_convex() ? OccluderPath::convex : OccluderPath::silhouette_union);
    part.extractor.emplace(mesh, sign);
    if (part.path != OccluderPath::convex) {
      part.contour.emplace(mesh, consistent ? ContourShadow::Counted::lit_only : ContourShadow::Counted::all, sign);
    }
    std::vector<char> seen(mesh.vertices().size(), 0);
    for (const auto& f : mesh.faces()) {
      for (int i : f) {
        const int w = mesh.welded_index()[i];
        if (!seen[w]) part.used_vertices.push_back(w);
        seen[w] = 1;
      }
    }
    const Eigen::AlignedBox3d box = mesh.bounds();
    for (int c = 0; c < 8; ++c) {
      part.box_corners[c] = mesh.empty() ? Vec3::Zero() : box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    }
    max_vertices = std::max(max_vertices, mesh.vertices().size());
  }
  local.resize(max_vertices);
  stamp.assign(max_vertices, 0u);
  shadows.resize(spacecraft.panels.size());
}

void ContourProjectionSolver::Impl::frame_receivers(const std::vector<Receiver>& receivers) {
  const Eigen::AlignedBox3d bounds = spacecraft.bounds();
  const double scale = bounds.isEmpty() ? 1.0 : bounds.diagonal().norm();
  receiver_planes_of.resize(receivers.size());
  for (size_t r = 0; r < receivers.size(); ++r) {
    const Receiver& receiver = receivers[r];
    if (receiver.kind == ReceiverKind::body_face) {
      receiver_planes_of[r] = receiver_planes(receiver.normal, receiver.triangles, kPlaneTolRel * scale);
    } else {
      receiver_planes_of[r].resize(1);  // framed at each step's pose
    }
  }
}

// The lit set of one plane, its triangles less `shadow`, into face_lit, and its light-shadow
// boundary appended to receiver r's.
void ContourProjectionSolver::Impl::lit_of_plane(const ReceiverPlane& plane, const ShadowRegion& shadow, int r) {
  lit_union.reset(Box2(Vec2::Zero(), Vec2(plane.rect.length_m, plane.rect.width_m)));
  for (int k = 0; k < plane.surface.ring_count(); ++k) lit_union.add(plane.surface.ring(k));
  for (int k = 0; k < shadow.ring_count(); ++k) lit_union.subtract(shadow.ring(k));
  lit_union.compute(face_lit);
  append_shadow_boundary(face_lit, plane, face_boundary[static_cast<size_t>(r)]);
}

void ContourProjectionSolver::Impl::make_pending_face_rings() {
  for (size_t r = 0; r < face_rings_pending.size(); ++r) {
    const int panel = face_rings_pending[r];
    if (panel < 0) continue;
    face_rings_pending[r] = -1;
    const ReceiverPlane& plane = receiver_planes_of[r][0];
    lit_of_plane(plane, shadows[static_cast<size_t>(panel)], static_cast<int>(r));
    size_t used = 0;
    add_lit_rings(face_lit, plane.rect, face_lit_rings[r], used);
    face_lit_rings[r].resize(used);
  }
}

// The lit rings in 3D, into `rings` from index `used` on, reusing the rings' storage across steps.
void ContourProjectionSolver::Impl::add_lit_rings(const ShadowRegion& lit, const Panel& rect,
                                                  std::vector<std::vector<Vec3>>& rings, size_t& used) {
  for (int k = 0; k < lit.ring_count(); ++k, ++used) {
    if (rings.size() <= used) rings.emplace_back();
    std::vector<Vec3>& ring = rings[used];
    ring.clear();
    for (const Vec2& p : lit.ring(k)) ring.push_back(rect.point(p.x(), p.y()));
  }
}

// One receiver the Sun faces: per plane, the shadow from the same occluder pass as a panel's, and
// the lit set = the plane's triangles minus it. Area and centroid from the lit rings' moments.
// `known_shadow`: the shadow in the receiver's one plane when the step has it already (a panel's
// front is the panel, framed alike), else null.
void ContourProjectionSolver::Impl::solve_face(const Receiver& receiver, int r, const ShadowRegion* known_shadow,
                                               FaceIllumination& out) {
  const int skip_panel = receiver.kind == ReceiverKind::body_face ? -1 : receiver.index;
  if (receiver.kind != ReceiverKind::body_face) {
    panel_side_plane((*posed)[static_cast<size_t>(receiver.index)], receiver.kind == ReceiverKind::panel_back,
                     receiver_planes_of[r][0]);
  }
  std::vector<std::vector<Vec3>>& rings = face_lit_rings[r];
  size_t rings_used = 0;
  double area = 0.0;
  Vec3 moment = Vec3::Zero();
  if (known_shadow != nullptr && !known_shadow->empty() && receiver_planes_of[r].size() == 1) {
    // A shaded panel front: the shadow lies in the panel's rectangle, which is the whole plane, so
    // the lit set's area and first moment are the rectangle's less the shadow's. Its rings and
    // boundary, which only a reader of last_face_*() wants, are made when read.
    const ReceiverPlane& plane = receiver_planes_of[r][0];
    const RingMoments whole = ring_moments(plane.area);
    const RingMoments shade = ring_moments(*known_shadow);
    area = whole.area - shade.area;
    if (area <= kEmptyLitRel * whole.area) {
      area = 0.0;
    } else {
      const Vec2 first = whole.first - shade.first;
      out.lit_centroid_m = plane.rect.origin_m + (first.x() * plane.rect.u + first.y() * plane.rect.v) / area;
    }
    out.lit_area_m2 = area;
    rings.clear();
    face_rings_pending[static_cast<size_t>(r)] = receiver.index;
    return;
  }
  for (const ReceiverPlane& plane : receiver_planes_of[r]) {
    const PanelFrame frame(plane.rect, sun, sun_side_tol);
    const ShadowRegion* shadow = known_shadow;
    if (shadow == nullptr) {
      face_shadow.clear();
      shadow_on(frame, skip_panel, face_shadow);
      shadow = &face_shadow;
    }
    // Most faces are unshadowed or wholly behind every occluder: their moments are the triangles'
    // own, exact. Only a shadow needs Clipper.
    const ShadowRegion* lit = &plane.area;
    const ShadowRegion* lit_rings = &plane.surface;
    if (!shadow->empty()) {
      lit_of_plane(plane, *shadow, r);
      lit = lit_rings = &face_lit;
    }
    const RingMoments m = ring_moments(*lit);
    area += m.area;
    moment += m.area * plane.rect.origin_m + m.first.x() * plane.rect.u + m.first.y() * plane.rect.v;
    add_lit_rings(*lit_rings, plane.rect, rings, rings_used);
  }
  rings.resize(rings_used);
  out.lit_area_m2 = area;
  if (area > 0.0) out.lit_centroid_m = moment / area;
}

Extent ContourProjectionSolver::Impl::extent_of(const PartState& part, const PanelFrame& frame) {
  if (part.mesh->empty()) return Extent::behind;
  // The bounding box holds the part, so the box's heights bound the part's, and the shadow of the
  // box's part above the plane holds the part's (box_shadow_outcode): O(1) settles most parts, a
  // part the plane cuts (a wing hinged on the bus) too.
  double h_min = std::numeric_limits<double>::infinity();
  double h_max = -h_min;
  for (const Vec3& c : part.box_corners) {
    const double h = frame.height(c);
    h_min = std::min(h_min, h);
    h_max = std::max(h_max, h);
  }
  if (h_max <= frame.eps) return Extent::behind;
  if (box_shadow_outcode(frame, part.box_corners.front(), part.box_corners.back(), frame.window_margin()) != 0) {
    return Extent::misses;
  }
  return h_min > frame.eps ? Extent::front : Extent::straddles;
}

void ContourProjectionSolver::Impl::compute_local(const PartState& part, const PanelFrame& frame) {
  const auto& vertices = part.mesh->vertices();
  const auto& welded = part.mesh->welded_index();
  // Faces index raw vertices; coincident raw vertices share the welded representative's value.
  for (int w : part.used_vertices) local[w] = frame.local(vertices[w]);
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (welded[i] != static_cast<int>(i)) local[i] = local[welded[i]];
  }
}

const ContourLoops& ContourProjectionSolver::Impl::loops_of(PartState& part) {
  if (!part.loops_current) {
    part.extractor->extract(sun, part.loops);
    part.loops_current = true;
    part.classified_current = true;
  }
  return part.loops;
}

const ContourLoops* ContourProjectionSolver::Impl::traced_loop_of(PartState& part) {
  if (!part.traced_current) {
    part.traced_ok = part.extractor->trace_convex(sun, part.traced);
    part.traced_current = true;
  }
  return part.traced_ok ? &part.traced : nullptr;
}

// The convex body ∩ {h > eps} from the traced silhouette loop, without touching every face: the hull
// of the loop's vertices above the plane and of the points where the plane crosses the body's edges
// (see add_convex_body for why those suffice). The crossed edges form one ring around the body (the
// vertices above the plane, and those below, are each connected on a convex surface), walked face by
// face from one crossing, found by descending (or climbing) the height from a loop vertex; on a
// convex body a vertex with no lower neighbour is the lowest, so a stalled descent means no crossing.
// Returns false when a walk fails; the caller then takes the full path.
bool ContourProjectionSolver::Impl::add_cut_convex_traced(PartState& part, const ContourLoops& loop,
                                                          const PanelFrame& frame) {
  if (++stamp_now == 0) {
    std::fill(stamp.begin(), stamp.end(), 0u);
    stamp_now = 1;
  }
  ConvexCut cut(*part.mesh, *part.extractor, frame, sun, local, stamp, stamp_now, points);

  points.clear();
  const std::span<const int> loop_vertices = loop.loop(0);
  for (int v : loop_vertices) {
    if (cut.above(v)) points.push_back(frame.project(cut.local_of(v)));
  }
  cut_split = points.size();
  // Where the loop crosses the plane, only the plane's cut through the lit faces is needed: every
  // point of the body above the plane has its exit point toward the Sun on a lit face (or the rim)
  // and still above the plane (heights grow toward the Sun), so the shadow is the projection of
  // the lit faces above the plane, bounded by the loop there and by the cut's arcs across the lit
  // region. Each arc runs from a loop edge entering the plane's upper side to one leaving it; it is
  // walked face to face through lit faces from the entering one.
  const std::span<const int> loop_edges = part.extractor->loop_half_edges();
  bool loop_crosses = false;
  for (size_t i = 0; i < loop_vertices.size(); ++i) {
    const bool a = cut.above(loop_vertices[i]);
    const bool b = cut.above(loop_vertices[i + 1 == loop_vertices.size() ? 0 : i + 1]);
    if (a == b) continue;
    loop_crosses = true;
    if (!a && !cut.walk_lit_arc(loop_edges[i])) return false;
  }
  if (loop_crosses) return true;
  // The whole loop above the plane: the lit faces are too, and the loop bounds the shadow.
  if (!loop_vertices.empty() && cut.above(loop_vertices[0])) return true;
  // The whole loop below: any part above is cut off by a ring through the lit region alone, or
  // there is none; climb to the highest vertex to find out, and walk the whole ring.
  int crossing = -1;
  if (!cut.climb_to_plane(loop_vertices[0], crossing)) return false;
  if (crossing < 0) {
    points.clear();  // no vertex above the plane
    return true;
  }
  return cut.walk_ring(crossing);
}

std::span<const FaceSide> ContourProjectionSolver::Impl::sides_of(PartState& part) {
  if (!part.classified_current) {
    part.extractor->classify(sun);
    part.classified_current = true;
  }
  return part.extractor->face_sides();
}

void ContourProjectionSolver::Impl::start_union(const PanelFrame& frame) {
  if (union_active) return;
  polygon_union.reset(frame.window);
  union_active = true;
}

void ContourProjectionSolver::Impl::add_convex_piece(const PanelFrame& frame, size_t split) {
  // `points` holds the projection's candidate vertices; its hull is the projection of the convex
  // occluder, strictly convex as the section VII clipper needs.
  if (split < points.size()) {
    convex_hull_of_parts(points, split, hull, candidates);
  } else {
    convex_hull(points, hull);
  }
  if (hull.size() < 3) return;  // edge-on: no area
  intersect_convex_with_box(hull, frame.window, candidates, piece);
  if (piece.size() >= 3) convex_pieces.add_ring(piece);
}

void ContourProjectionSolver::Impl::clip_to_sun_side(std::span<const Vec3> in, const PanelFrame& frame,
                                                     std::vector<Vec2>& out) const {
  // Sutherland-Hodgman against the half-space h > eps, in (a_u, a_v, h): the map to the panel is
  // affine, so cutting before projecting equals cutting the 3D polygon at the plane h = eps.
  out.clear();
  const size_t n = in.size();
  Vec3 prev = in[n - 1];
  double d_prev = prev.z() - frame.eps;
  for (size_t i = 0; i < n; ++i) {
    const Vec3& cur = in[i];
    const double d_cur = cur.z() - frame.eps;
    if ((d_prev > 0.0) != (d_cur > 0.0)) {
      Vec3 x = prev + (cur - prev) * (d_prev / (d_prev - d_cur));
      x.z() = frame.eps;
      out.push_back(frame.project(x));
    }
    if (d_cur > 0.0) out.push_back(frame.project(cur));
    prev = cur;
    d_prev = d_cur;
  }
}

void ContourProjectionSolver::Impl::add_convex_body(PartState& part, const PanelFrame& frame) {
  const Extent extent = extent_of(part, frame);
  if (extent == Extent::behind || extent == Extent::misses) return;
  const TriangleMesh& mesh = *part.mesh;
  points.clear();
  const ContourLoops* traced = traced_loop_of(part);
  if (extent == Extent::front) {
    // Steps 3 and 5: the silhouette loop of a convex body, projected, is the boundary of its shadow.
    const ContourLoops& loops = traced != nullptr ? *traced : loops_of(part);
    if (loops.closed && loops.loop_count() == 1) {
      for (int v : loops.loop(0)) points.push_back(frame.project(frame.local(mesh.vertices()[v])));
    } else {
      // No single loop (a body so thin that every face is edge-on): the hull of all vertices is the
      // projection of a convex body all the same.
      for (int v : part.used_vertices) points.push_back(frame.project(frame.local(mesh.vertices()[v])));
    }
  } else if (traced != nullptr && add_cut_convex_traced(part, *traced, frame)) {
    // The loop's points and the ring's, each a convex polygon in order: hulled by merging.
    if (points.empty()) return;
    add_convex_piece(frame, cut_split);
    return;
  } else {
    points.clear();
    // The body crosses the panel's plane: only its part on the Sun side, body ∩ {h > eps}, casts a
    // shadow. That part is convex with vertices the body's vertices above the plane and the points
    // where edges cross it; the projection of a convex polytope is the hull of its projected vertices.
    // Of the body's vertices above the plane only those on its rim (tangent to a line along the Sun)
    // can be hull vertices: any other has the body's interior just before or behind it along the
    // Sun, still above the plane, so it projects inside. A rim vertex either has lit and unlit faces
    // around it, and the silhouette loop passes through it, or belongs to an edge-on face. Hulling
    // those and the crossings, not every vertex above the plane, keeps the sort to the boundary.
    const ContourLoops& loops = loops_of(part);
    compute_local(part, frame);
    bool any_above = false;
    for (int v : part.used_vertices) any_above = any_above || local[v].z() > frame.eps;
    if (!any_above) return;
    if (loops.closed && loops.loop_count() == 1) {
      for (int v : loops.loop(0)) {
        if (local[v].z() > frame.eps) points.push_back(frame.project(local[v]));
      }
      const std::span<const FaceSide> sides = part.extractor->face_sides();
      const auto& faces = mesh.faces();
      for (size_t f = 0; f < faces.size(); ++f) {
        if (sides[f] != FaceSide::edge_on) continue;
        for (int v : faces[f]) {
          if (local[v].z() > frame.eps) points.push_back(frame.project(local[v]));
        }
      }
    } else {
      for (int v : part.used_vertices) {
        if (local[v].z() > frame.eps) points.push_back(frame.project(local[v]));
      }
    }
    for (const MeshEdge& e : mesh.edges()) {
      const Vec3& a = local[e.v0];
      const Vec3& b = local[e.v1];
      const double da = a.z() - frame.eps;
      const double db = b.z() - frame.eps;
      if ((da > 0.0) == (db > 0.0)) continue;
      Vec3 x = a + (b - a) * (da / (da - db));
      x.z() = frame.eps;
      points.push_back(frame.project(x));
    }
  }
  add_convex_piece(frame);
}

void ContourProjectionSolver::Impl::add_face(const TriangleMesh::Face& face, const PanelFrame& frame) {
  const std::array<Vec3, 3> tri = {local[face[0]], local[face[1]], local[face[2]]};
  if (tri[0].z() <= frame.eps && tri[1].z() <= frame.eps && tri[2].z() <= frame.eps) return;
  clip_to_sun_side(tri, frame, polygon);
  const double area = ring_signed_area(polygon);
  if (area == 0.0) return;
  // A face blocks light whichever way it is wound: give every face the union's positive orientation.
  if (area < 0.0) std::reverse(polygon.begin(), polygon.end());
  polygon_union.add(polygon);
}

void ContourProjectionSolver::Impl::add_union_body(PartState& part, const PanelFrame& frame) {
  const Extent extent = extent_of(part, frame);
  if (extent == Extent::behind || extent == Extent::misses) return;
  // The part's sub-mesh boxes next: when none can shade the panel, neither the contour nor the
  // loops are needed for it.
  if (!part.contour->may_reach(frame, frame.window_margin())) return;
  start_union(frame);
  // The loops of the contour edges and cut segments, whose positive winding is the union of the
  // counted faces' projections. For a closed, consistently wound part wholly in front of the panel
  // these are the silhouette loops (the lit surface's boundary); the hierarchy finds them without
  // a pass over every face.
  // The first receiver of a step that needs the part's contour walks only what can shade it
  // (classify_for); a second takes the whole contour, which every later one shares. When the last
  // step took the whole contour and the Sun moved little, updating it serves every receiver.
  if (!part.contour_current) {
    if (!part.contour_for_one && !part.contour->would_update(sun)) {
      part.contour->classify_for(sun, frame);
      part.contour_for_one = true;
    } else {
      part.contour->classify(sun);
      part.contour_current = true;
    }
  }
  contour_loops.clear();
  bool closed = part.contour->loops(frame, contour_loops);
  if (!closed && part.contour->work().incremental) {
    // The loops close whenever the contour is the walk's; if an updated one does not, walk again.
    part.contour->classify_from_scratch(sun);
    contour_loops.clear();
    closed = part.contour->loops(frame, contour_loops);
  }
  if (closed) {
    for (int r = 0; r < contour_loops.ring_count(); ++r) polygon_union.add(contour_loops.ring(r));
    return;
  }
  add_faces_one_by_one(part, frame);
}

// The fallback when the contour arcs do not chain (never expected): every counted face into the union.
void ContourProjectionSolver::Impl::add_faces_one_by_one(PartState& part, const PanelFrame& frame) {
  const TriangleMesh& mesh = *part.mesh;
  compute_local(part, frame);
  const std::span<const FaceSide> sides = sides_of(part);
  // Closed and consistently wound (here: crossing the plane): the lit faces suffice, because a ray
  // from a shadowed panel point leaves the body's Sun-side part through a lit face, which lies at
  // least as far on the Sun side as where the ray entered. Otherwise every face that is not edge-on
  // counts, lit or backlit: for an open or inconsistently wound mesh the sides mean nothing.
  const bool lit_only = part.path == OccluderPath::silhouette_union;
  const auto& faces = mesh.faces();
  for (size_t f = 0; f < faces.size(); ++f) {
    const FaceSide side = sides[f];
    if (side == FaceSide::edge_on || (lit_only && side != FaceSide::lit)) continue;
    add_face(faces[f], frame);
  }
}

void ContourProjectionSolver::Impl::add_panel_occluder(const Panel& occluder, const PanelFrame& frame) {
  // A panel is a flat rectangle that blocks light from both sides: a convex occluder with four
  // vertices, cut at the receiving panel's plane like a body.
  const std::array<Vec3, 4> corners = occluder.corners();
  std::array<Vec3, 4> l;
  bool any_front = false;
  for (int c = 0; c < 4; ++c) {
    l[c] = frame.local(corners[c]);
    any_front |= l[c].z() > frame.eps;
  }
  if (!any_front) return;
  clip_to_sun_side(l, frame, points);
  add_convex_piece(frame);
}

// The exact shadow inside frame's window from every body part and every panel but `skip_panel`
// (the receiver itself, or -1), cut at the frame's plane: one pass for panels and for receivers,
// whose frame is their plane's bounding rectangle.
void ContourProjectionSolver::Impl::shadow_on(const PanelFrame& frame, int skip_panel, ShadowRegion& region) {
  convex_pieces.clear();
  union_active = false;
  for (PartState& part : parts) {
    if (part.path == OccluderPath::convex) {
      add_convex_body(part, frame);
    } else {
      add_union_body(part, frame);
    }
  }
  for (size_t j = 0; j < posed->size(); ++j) {
    if (static_cast<int>(j) != skip_panel) add_panel_occluder((*posed)[j], frame);
  }
  // One convex piece is the whole shadow (the paper's case, no library). Several pieces, or any
  // non-convex occluder, overlap in ways only a union settles.
  if (!union_active && convex_pieces.ring_count() <= 1) {
    if (convex_pieces.ring_count() == 1) region.add_ring(convex_pieces.ring(0));
    return;
  }
  start_union(frame);
  for (int r = 0; r < convex_pieces.ring_count(); ++r) polygon_union.add(convex_pieces.ring(r));
  polygon_union.compute(region);
}

ContourProjectionSolver::ContourProjectionSolver(const Spacecraft& spacecraft)
    : ShadowSolver(spacecraft), impl_(std::make_unique<Impl>(spacecraft)) {
  impl_->frame_receivers(receivers());
}
ContourProjectionSolver::~ContourProjectionSolver() = default;
ContourProjectionSolver::ContourProjectionSolver(ContourProjectionSolver&&) noexcept = default;
ContourProjectionSolver& ContourProjectionSolver::operator=(ContourProjectionSolver&&) noexcept = default;

const std::vector<ShadowRegion>& ContourProjectionSolver::last_shadow() const { return impl_->shadows; }

const std::vector<std::vector<std::array<Vec3, 2>>>& ContourProjectionSolver::last_face_boundary() const {
  impl_->make_pending_face_rings();
  return impl_->face_boundary;
}

const std::vector<std::vector<std::vector<Vec3>>>& ContourProjectionSolver::last_face_lit_polygons() const {
  impl_->make_pending_face_rings();
  return impl_->face_lit_rings;
}

OccluderPath ContourProjectionSolver::occluder_path(int part) const {
  UMBRA_CHECK(part >= 0 && part < static_cast<int>(impl_->parts.size()));
  return impl_->parts[part].path;
}

void ContourProjectionSolver::solve_lit_panels(const SolveStep& step, Illumination& out) {
  Impl& m = *impl_;
  m.sun = step.sun;
  m.posed = &step.panels;
  for (PartState& part : m.parts) {
    part.loops_current = part.classified_current = part.traced_current = part.contour_current = false;
    part.contour_for_one = false;
  }

  for (size_t k = 0; k < step.panels.size(); ++k) {
    const Panel& panel = step.panels[k];
    PanelIllumination& result = out.panels[k];
    ShadowRegion& region = m.shadows[k];
    region.clear();
    if (!step.lit[k]) {
      const std::array<Vec2, 4> whole = {Vec2(0.0, 0.0), Vec2(panel.length_m, 0.0), Vec2(panel.length_m, panel.width_m),
                                         Vec2(0.0, panel.width_m)};
      region.add_ring(whole);
      continue;
    }
    const PanelFrame frame(panel, m.sun, m.sun_side_tol);
    m.shadow_on(frame, static_cast<int>(k), region);
    result.shadow_area_m2 = region.area_m2();
    if (!step.options.cells) continue;
    std::vector<double>& lit = result.cell_lit_fraction;
    if (region.empty()) {
      std::fill(lit.begin(), lit.end(), 1.0);
      continue;
    }
    m.coverage.reset(panel.cells_u, panel.cells_v, panel.length_m, panel.width_m);
    for (int r = 0; r < region.ring_count(); ++r) m.coverage.add_ring(region.ring(r));
    m.coverage.write_lit(lit);
  }
  solve_lit_faces(step, out);
}

void ContourProjectionSolver::solve_lit_faces(const SolveStep& step, Illumination& out) {
  Impl& m = *impl_;
  if (step.receivers.empty()) {
    // Faces off: nothing to do per step, and no stale faces from an earlier step to read.
    if (!m.face_boundary.empty()) {
      m.face_boundary.clear();
      m.face_lit_rings.clear();
    }
    m.face_rings_pending.clear();
    return;
  }
  m.face_boundary.resize(step.receivers.size());
  m.face_lit_rings.resize(step.receivers.size());
  m.face_rings_pending.assign(step.receivers.size(), -1);
  for (size_t r = 0; r < step.receivers.size(); ++r) {
    m.face_boundary[r].clear();
    if (!step.face_lit[r]) {
      m.face_lit_rings[r].clear();
      continue;
    }
    const Receiver& receiver = step.receivers[r];
    // A lit panel's front is lit on the same condition and its shadow is this step's panel shadow.
    const auto panel = static_cast<size_t>(receiver.index);
    const bool front_known = receiver.kind == ReceiverKind::panel_front && step.lit[panel];
    m.solve_face(receiver, static_cast<int>(r), front_known ? &m.shadows[panel] : nullptr, out.faces[r]);
  }
}

}  // namespace umbra

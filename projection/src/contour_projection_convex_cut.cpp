// The cut of a convex part by a frame's plane, from its traced silhouette loop alone: the walks
// across its surface that find where the plane crosses it, without touching every face.
#include "internal/contour_projection_impl.hpp"

#include <algorithm>
#include <span>

namespace umbra {

namespace {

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

}  // namespace umbra

#include "internal/silhouette.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <utility>

namespace umbra {

std::ostream& operator<<(std::ostream& os, FaceSide side) {
  switch (side) {
    case FaceSide::backlit: return os << "backlit";
    case FaceSide::edge_on: return os << "edge-on";
    case FaceSide::lit: return os << "lit";
  }
  return os << "?";
}

void ContourLoops::clear() {
  vertices.clear();
  loop_offsets.clear();
  closed = true;
}

std::ostream& operator<<(std::ostream& os, const ContourLoops& loops) {
  os << "ContourLoops{" << loops.loop_count() << " loops" << (loops.closed ? "" : ", NOT closed");
  for (int k = 0; k < loops.loop_count(); ++k) {
    os << (k ? "; " : ": ");
    for (int v : loops.loop(k)) os << v << " ";
  }
  return os << "}";
}

SilhouetteExtractor::SilhouetteExtractor(const TriangleMesh& mesh, int outward_sign)
    : mesh_(&mesh), outward_sign_(outward_sign < 0 ? -1 : 1) {
  const size_t edges = mesh.edges().size();
  sides_.resize(mesh.faces().size(), FaceSide::edge_on);
  directed_.reserve(edges);
  loop_half_edges_.reserve(edges);
  next_outgoing_.reserve(edges);
  used_.reserve(edges);
  first_outgoing_.assign(mesh.vertices().size(), -1);
  touched_.reserve(mesh.vertices().size());
  twins_ = mesh.half_edge_twins();
  out_half_edge_.assign(mesh.vertices().size(), -1);
  for (size_t h = 0; h < twins_.size(); ++h) {
    int& first = out_half_edge_[mesh.welded_index()[mesh.faces()[h / 3][h % 3]]];
    if (first == -1) first = static_cast<int>(h);
  }
}

// The lit set of a small mesh as a bit mask; false when the mesh is too large or a face is edge-on
// (the walk then depends on more than the lit set).
bool SilhouetteExtractor::lit_set(const Vec3& sun_body, unsigned long long& lit) const {
  const std::vector<Vec3>& normals = mesh_->face_normals();
  if (normals.size() > kLoopCacheFaces) return false;
  lit = 0;
  for (size_t f = 0; f < normals.size(); ++f) {
    const double c = lit_cosine(static_cast<int>(f), sun_body);
    if (!(std::abs(c) > kEdgeOnCos)) return false;
    if (c > 0.0) lit |= 1ull << f;
  }
  return true;
}

bool SilhouetteExtractor::trace_convex(const Vec3& sun_body, ContourLoops& out) {
  if (mesh_->face_normals().empty()) return false;
  unsigned long long lit = 0;
  const bool keyed = lit_set(sun_body, lit);
  if (keyed) {
    for (const TracedLoop& known : loop_cache_) {
      if (known.lit != lit) continue;
      out.clear();
      out.vertices.assign(known.vertices.begin(), known.vertices.end());
      loop_half_edges_.assign(known.half_edges.begin(), known.half_edges.end());
      if (!loop_certifies(sun_body, out)) return false;
      out.loop_offsets = {0, static_cast<int>(out.vertices.size())};
      out.closed = true;
      return true;
    }
  }
  if (!trace_convex_walk(sun_body, out)) return false;
  if (keyed) {
    constexpr size_t kLoopCacheEntries = 8;  // a box has at most 26 lit sets; a step's Earth meets a few
    if (loop_cache_.size() < kLoopCacheEntries) {
      loop_cache_.emplace_back();
      loop_cache_next_ = loop_cache_.size() - 1;
    }
    TracedLoop& entry = loop_cache_[loop_cache_next_];
    loop_cache_next_ = (loop_cache_next_ + 1) % kLoopCacheEntries;
    entry.lit = lit;
    entry.vertices.assign(out.vertices.begin(), out.vertices.end());
    entry.half_edges.assign(loop_half_edges_.begin(), loop_half_edges_.end());
  }
  return true;
}

bool SilhouetteExtractor::trace_convex_walk(const Vec3& sun_body, ContourLoops& out) {
  const int u = climb_to_rim(sun_body);
  if (u < 0) return false;
  hint_vertex_ = u;
  const int h0 = boundary_half_edge_at(u, sun_body);
  if (h0 < 0) return false;
  if (!walk_loop(h0, sun_body, out)) return false;
  if (outward_sign_ < 0) {
    // Reversed, loop edge i (vertex i to i + 1) is the twin of stored half-edge n - 2 - i.
    std::reverse(out.vertices.begin(), out.vertices.end());
    std::reverse(loop_half_edges_.begin(), loop_half_edges_.end());
    std::rotate(loop_half_edges_.begin(), loop_half_edges_.begin() + 1, loop_half_edges_.end());
  }
  if (!loop_certifies(sun_body, out)) return false;
  out.loop_offsets = {0, static_cast<int>(out.vertices.size())};
  out.closed = true;
  return true;
}

// One boundary half-edge: in a lit face, with its twin's face not lit. The vertex farthest along
// a direction w across the Sun lies on the rim (its supporting plane contains the Sun direction),
// so lit and unlit faces meet around it. On a convex surface a vertex with no neighbour farther
// along w is the farthest (the body lies in the cone of its edges), so a climb from the last
// call's vertex finds it without plateaus, which a descent over coplanar face pairs would meet.
int SilhouetteExtractor::climb_to_rim(const Vec3& sun_body) const {
  const TriangleMesh& mesh = *mesh_;
  const auto& faces = mesh.faces();
  const auto& welded = mesh.welded_index();
  auto prev = [](int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; };
  auto to = [&](int h) { return welded[faces[h / 3][(h % 3 + 1) % 3]]; };
  const std::vector<Vec3>& vertices = mesh.vertices();
  const Vec3 w = sun_body.unitOrthogonal();
  int u = hint_vertex_;
  if (u < 0 || u >= static_cast<int>(out_half_edge_.size()) || out_half_edge_[u] < 0) u = welded[faces[0][0]];
  double wu = w.dot(vertices[u]);
  for (size_t steps = 0;; ++steps) {
    if (steps > out_half_edge_.size()) return -1;
    const int first = out_half_edge_[u];
    int best = -1;
    double best_w = wu;
    int h = first;
    do {
      const double ww = w.dot(vertices[to(h)]);
      if (ww > best_w) {
        best = to(h);
        best_w = ww;
      }
      h = twins_[prev(h)];
      if (h < 0) return -1;
    } while (h != first);
    if (best < 0) break;
    u = best;
    wu = best_w;
  }
  return u;
}

// Around rim vertex u, the half-edge where the lit faces end: a lit face's edge whose twin's face
// is not lit. -1 when the faces around u are all lit or all unlit.
int SilhouetteExtractor::boundary_half_edge_at(int u, const Vec3& sun_body) const {
  auto prev = [](int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; };
  auto cosine = [&](int f) { return lit_cosine(f, sun_body); };
  int h0 = -1;
  const int first = out_half_edge_[u];
  int h = first;
  do {
    const int next_out = twins_[prev(h)];
    const bool lit_here = cosine(h / 3) > kEdgeOnCos;
    const bool lit_next = cosine(next_out / 3) > kEdgeOnCos;
    if (lit_here && !lit_next) h0 = prev(h);
    if (!lit_here && lit_next) h0 = next_out;
    h = next_out;
  } while (h != first && h0 < 0);
  return h0;
}

// The loop from boundary half-edge h0 into out.vertices and loop_half_edges_ (as stored, before any
// reversal): each next boundary half-edge leaves the current one's end, found by rotating through
// the lit faces around it. False when a walk fails or a face across the loop is edge-on.
bool SilhouetteExtractor::walk_loop(int h0, const Vec3& sun_body, ContourLoops& out) {
  const TriangleMesh& mesh = *mesh_;
  const auto& faces = mesh.faces();
  const auto& welded = mesh.welded_index();
  auto next = [](int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; };
  auto cosine = [&](int f) { return lit_cosine(f, sun_body); };
  const int nf = static_cast<int>(mesh.face_normals().size());
  out.clear();
  loop_half_edges_.clear();
  int h = h0;
  long long guard = 0;
  const long long limit = 3LL * nf;
  double across = cosine(twins_[h] / 3);  // the unlit face across the current boundary edge
  do {
    if (std::abs(across) <= kEdgeOnCos) return false;
    out.vertices.push_back(welded[faces[h / 3][h % 3]]);
    loop_half_edges_.push_back(h);
    // The next boundary half-edge leaves this one's end: rotate through the lit faces around it.
    int g = next(h);
    for (;;) {
      if (++guard > limit) return false;
      const int t = twins_[g];
      if (t < 0) return false;
      across = cosine(t / 3);
      if (!(across > kEdgeOnCos)) break;
      g = next(t);
    }
    h = g;
  } while (h != h0);
  return true;
}

// Certificate: the loop, projected onto a plane across the Sun, turns left (within rounding) at
// every vertex and winds once around its centroid.
bool SilhouetteExtractor::loop_certifies(const Vec3& sun_body, const ContourLoops& out) {
  const std::vector<Vec3>& vertices = mesh_->vertices();
  const Vec3 e1 = sun_body.unitOrthogonal();
  const Vec3 e2 = sun_body.normalized().cross(e1);
  const size_t n = out.vertices.size();
  if (n < 3) return false;
  Vec2 centroid = Vec2::Zero();
  flat_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = vertices[out.vertices[i]];
    flat_[i] = Vec2(p.dot(e1), p.dot(e2));
    centroid += flat_[i];
  }
  centroid /= static_cast<double>(n);
  int winding = 0;
  Vec2 last = flat_[n - 1] - centroid;
  Vec2 cur = flat_[0] - centroid;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 nxt = flat_[i + 1 == n ? 0 : i + 1] - centroid;
    const Vec2 a = cur - last;
    const Vec2 b = nxt - cur;
    // A right turn beyond rounding: sin(turn) < -1e-9, compared squared to spare two roots.
    const double turn = a.x() * b.y() - a.y() * b.x();
    if (turn < 0.0 && turn * turn > 1e-18 * a.squaredNorm() * b.squaredNorm()) return false;
    const double is_left = cur.x() * nxt.y() - cur.y() * nxt.x();
    if (cur.y() <= 0.0 && nxt.y() > 0.0 && is_left > 0.0) ++winding;
    if (cur.y() > 0.0 && nxt.y() <= 0.0 && is_left < 0.0) --winding;
    last = cur;
    cur = nxt;
  }
  return winding == 1;
}

void SilhouetteExtractor::classify(const Vec3& sun_body) {
  const std::vector<Vec3>& normals = mesh_->face_normals();
  const double sign = outward_sign_;
  for (size_t f = 0; f < normals.size(); ++f) {
    // Step 3.2-3.3 with our sun vector pointing toward the Sun: a positive dot product with the
    // outward normal means the face sees the Sun.
    const double c = sign * normals[f].dot(sun_body);
    sides_[f] = c > kEdgeOnCos ? FaceSide::lit : (c < -kEdgeOnCos ? FaceSide::backlit : FaceSide::edge_on);
  }
}

int SilhouetteExtractor::pop_outgoing(int vertex) {
  int e = first_outgoing_[vertex];
  while (e != -1 && used_[e]) e = next_outgoing_[e];
  first_outgoing_[vertex] = e == -1 ? -1 : next_outgoing_[e];
  return e;
}

void SilhouetteExtractor::extract(const Vec3& sun_body, ContourLoops& out) {
  classify(sun_body);
  const TriangleMesh& mesh = *mesh_;
  const auto& faces = mesh.faces();
  const auto& face_edges = mesh.face_edges();
  const auto& edges = mesh.edges();
  const auto& welded = mesh.welded_index();

  for (int v : touched_) first_outgoing_[v] = -1;
  touched_.clear();
  directed_.clear();
  next_outgoing_.clear();

  // Steps 3.4-3.5: an edge of a lit face is interior to the lit region exactly when its other
  // face is lit too; the adjacency gives that other face directly, so no edge list is sorted or
  // searched and the cost is three edge look-ups per lit face.
  for (size_t f = 0; f < faces.size(); ++f) {
    if (sides_[f] != FaceSide::lit) continue;
    for (int k = 0; k < 3; ++k) {
      const MeshEdge& e = edges[face_edges[f][k]];
      const int other = e.face0 == static_cast<int>(f) ? e.face1 : e.face0;
      if (e.face_count == 2 && sides_[other] == FaceSide::lit) continue;
      int a = welded[faces[f][k]];
      int b = welded[faces[f][(k + 1) % 3]];
      if (outward_sign_ < 0) std::swap(a, b);  // the outward winding is the reverse of the stored one
      const int id = static_cast<int>(directed_.size());
      directed_.push_back({a, b});
      if (first_outgoing_[a] == -1) touched_.push_back(a);
      next_outgoing_.push_back(first_outgoing_[a]);
      first_outgoing_[a] = id;
    }
  }

  // Chaining: follow outgoing edges until the walk returns to its first vertex. In a closed,
  // consistently wound mesh every vertex has as many silhouette edges in as out (the boundary of a
  // set of faces is a cycle), so the walk always returns; a dead end means the mesh is not closed
  // (or is non-manifold there) and is reported through out.closed.
  out.clear();
  out.vertices.reserve(edges.size());
  out.loop_offsets.reserve(edges.size() + 1);
  used_.assign(directed_.size(), 0);
  out.loop_offsets.push_back(0);
  for (size_t start = 0; start < directed_.size(); ++start) {
    if (used_[start]) continue;
    const int first_vertex = directed_[start][0];
    int e = static_cast<int>(start);
    for (;;) {
      used_[e] = 1;
      out.vertices.push_back(directed_[e][0]);
      const int v = directed_[e][1];
      if (v == first_vertex) break;
      e = pop_outgoing(v);
      if (e == -1) {
        out.vertices.push_back(v);  // keep the dangling end so the chain is complete
        out.closed = false;
        break;
      }
    }
    out.loop_offsets.push_back(static_cast<int>(out.vertices.size()));
  }
  if (out.loop_offsets.size() == 1) out.loop_offsets.clear();
}

}  // namespace umbra

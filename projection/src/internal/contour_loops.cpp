// The loops (loops() and may_reach()): the contour arcs and the plane cut of the faces whose boxes
// straddle the panel's plane, cut at it, what lies beyond the window's outer side left out and
// closed by chords, chained into rings in the panel's (s, t).
#include "internal/contour_shadow.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace umbra {

namespace {

// Box heights are compared with a margin of this fraction of the distances involved, so that a box
// said to lie wholly on one side of the plane never holds a vertex whose own computed height
// (rounding ~1e-16 of the same distances) falls on the other side: a straddling face missed by the
// hierarchy would leave a loop open.
constexpr double kBoxMarginRel = 1e-9;
constexpr double kFloatMarginRel = 1e-6;

int next_half_edge(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }

}  // namespace

ContourShadow::OuterHalfPlane ContourShadow::outer_half_plane(const PanelFrame& frame) const {
  OuterHalfPlane outer;
  if (box_nodes_.empty()) return outer;
  const BoxNode& root = box_nodes_[0];
  const Box2 shadow = box_shadow_bounds(frame, Vec3(root.lo[0], root.lo[1], root.lo[2]),
                                        Vec3(root.hi[0], root.hi[1], root.hi[2]));
  outer.side = outer_side(frame, shadow);
  if (outer.side == 0) return outer;
  const double margin = frame.window_margin();
  // Where a point x projects: s = (x - o).(u - ku n), t = (x - o).(v - kv n) (PanelFrame).
  const Vec3 gs = frame.u - frame.ku * frame.n;
  const Vec3 gt = frame.v - frame.kv * frame.n;
  const Box2& w = frame.window;
  switch (outer.side) {
    case kOutLeft:  // s < s_min
      outer.g = gs;
      outer.bound = w.min().x() - margin + gs.dot(frame.origin);
      break;
    case kOutRight:  // s > s_max
      outer.g = -gs;
      outer.bound = -(w.max().x() + margin) - gs.dot(frame.origin);
      break;
    case kOutBelow:  // t < t_min
      outer.g = gt;
      outer.bound = w.min().y() - margin + gt.dot(frame.origin);
      break;
    default:  // t > t_max
      outer.g = -gt;
      outer.bound = -(w.max().y() + margin) - gt.dot(frame.origin);
      break;
  }
  return outer;
}
double ContourShadow::height(int v, const PanelFrame& frame) {
  Stamped<double>& h = height_[v];
  if (h.stamp != stamp_now_) {
    h.value = frame.height(mesh_->vertices()[v]);
    h.stamp = stamp_now_;
  }
  return h.value;
}

Vec2 ContourShadow::position(int node, const PanelFrame& frame) {
  const auto& vertices = mesh_->vertices();
  if (node < vertex_count_) return frame.project(frame.local(vertices[node]));
  // The plane's crossing of an edge, computed from its two welded ends in one order whichever face
  // reaches it.
  const MeshEdge& e = mesh_->edges()[node - vertex_count_];
  const Vec3 a = frame.local(vertices[e.v0]);
  const Vec3 b = frame.local(vertices[e.v1]);
  const double da = a.z() - frame.eps;
  const double db = b.z() - frame.eps;
  Vec3 x = a + (b - a) * (da / (da - db));
  x.z() = frame.eps;
  return frame.project(x);
}

void ContourShadow::add_arc(int from, int to) {
  const int id = static_cast<int>(arcs_.size());
  arcs_.push_back({from, to});
  for (int node : {from, to}) {
    NodeArcs& n = node_arcs_[node];
    if (n.stamp != stamp_now_) {
      n = {stamp_now_, -1, 0};
      touched_.push_back(node);
    }
  }
  next_out_.push_back(node_arcs_[from].first_out);
  node_arcs_[from].first_out = id;
  ++node_arcs_[from].degree;
  --node_arcs_[to].degree;
}

void ContourShadow::add_face_cut(int f, const PanelFrame& frame) {
  const int o = orientation(f);
  if (o == 0) return;
  bool above[3];
  for (int k = 0; k < 3; ++k) above[k] = height(welded_[faces_[f][k]], frame) > frame.eps;
  if (above[0] == above[1] && above[1] == above[2]) return;
  ++cut_faces_;
  // In the stored order the cut face runs ... v_k -> X(exit) -> X(entry) -> v_(j+1) ...: the cut arc
  // goes from the edge leaving the upper side to the edge entering it.
  int exit_edge = -1;
  int entry_edge = -1;
  for (int k = 0; k < 3; ++k) {
    const bool a = above[k];
    const bool b = above[(k + 1) % 3];
    if (a && !b) exit_edge = mesh_->face_edges()[f][k];
    if (!a && b) entry_edge = mesh_->face_edges()[f][k];
  }
  const int from = node_of_crossing(exit_edge);
  const int to = node_of_crossing(entry_edge);
  if (o > 0) {
    add_arc(from, to);
  } else {
    add_arc(to, from);
  }
}

// Depth first through the box hierarchy, the left child (next in memory) before the right: a node
// is looked inside when open(node) says so, and an opened leaf is handed to leaf(node), which
// returns false to stop the walk. False when stopped.
template <class Open, class Leaf>
bool ContourShadow::walk_boxes(Open&& open, Leaf&& leaf) {
  stack_.clear();
  if (!box_nodes_.empty()) stack_.push_back(0);
  while (!stack_.empty()) {
    int index = stack_.back();
    stack_.pop_back();
    for (;;) {
      const BoxNode& node = box_nodes_[static_cast<size_t>(index)];
      if (!open(node)) break;
      if (node.count != 0) {
        if (!leaf(node)) return false;
        break;
      }
      stack_.push_back(node.first);  // the right child later
      ++index;
    }
  }
  return true;
}

bool ContourShadow::may_reach(const PanelFrame& frame, double margin) {
  work_.reach_nodes = 0;
  const bool none = walk_boxes(
      [&](const BoxNode& node) {
        ++work_.reach_nodes;
        const Vec3 lo(node.lo[0], node.lo[1], node.lo[2]);
        const Vec3 hi(node.hi[0], node.hi[1], node.hi[2]);
        return box_shadow_outcode(frame, lo, hi, margin) == 0;
      },
      [](const BoxNode&) { return false; });  // one leaf that may shade settles it
  return !none;
}

// Chords from each node where more arcs end than start to one where more start than end, so that
// every node has as many arcs out as in. The counts match: every arc adds one to each.
void ContourShadow::close_loose_ends() {
  ends_.clear();
  starts_.clear();
  for (int node : touched_) {
    for (int d = node_arcs_[node].degree; d < 0; ++d) ends_.push_back(node);
    for (int d = node_arcs_[node].degree; d > 0; --d) starts_.push_back(node);
  }
  work_.chords = ends_.size();
  for (size_t i = 0; i < ends_.size() && i < starts_.size(); ++i) add_arc(ends_[i], starts_[i]);
}

bool ContourShadow::loops(const PanelFrame& frame, ShadowRegion& out) {
  if (++stamp_now_ == 0) {
    for (auto& h : height_) h.stamp = 0u;
    for (auto& o : node_arcs_) o.stamp = 0u;
    stamp_now_ = 1;
  }
  arcs_.clear();
  next_out_.clear();
  touched_.clear();
  cut_faces_ = 0;
  work_.box_nodes = 0;
  work_.chords = 0;
  // The half-plane beyond the window that classify_for() left out, or one for the plane cut alone.
  const OuterHalfPlane outer = pruned_.side != 0 ? pruned_ : outer_half_plane(frame);
  // The contour arcs, oriented as their face projects counter-clockwise, cut at the plane.
  for (int h : contour_) {
    const int f = h / 3;
    int a = vertex_of(h);
    int b = vertex_of(next_half_edge(h));
    if (orientation(f) < 0) std::swap(a, b);
    const bool a_above = height(a, frame) > frame.eps;
    const bool b_above = height(b, frame) > frame.eps;
    if (a_above && b_above) {
      add_arc(a, b);
    } else if (a_above != b_above) {
      const int x = node_of_crossing(mesh_->face_edges()[f][h % 3]);
      if (a_above) {
        add_arc(a, x);
      } else {
        add_arc(x, b);
      }
    }
  }
  // The cut segments, from the faces whose boxes straddle the plane only, and of those only the
  // ones not wholly beyond the window's outer side (a wing hinged beside the body: the plane's
  // section is where the body is, the panel beside it).
  if (!box_nodes_.empty()) {
    const double margin = kBoxMarginRel * (scale_ + (center_ - frame.origin).norm());
    // A face whose float vertices lie beyond this from the plane, all on one side, has its exact
    // vertices on that side too (a float is within 6e-8 of its double, relative): it is settled
    // from the leaf's contiguous copy without touching the mesh.
    const double float_margin = kFloatMarginRel * (scale_ + center_.norm() + (center_ - frame.origin).norm());
    const Vec3 abs_n = frame.n.cwiseAbs();
    walk_boxes(
        [&](const BoxNode& node) {
          ++work_.box_nodes;
          const Vec3 lo(node.lo[0], node.lo[1], node.lo[2]);
          const Vec3 hi(node.hi[0], node.hi[1], node.hi[2]);
          const double hc = frame.height(0.5 * (lo + hi));
          const double r = abs_n.dot(0.5 * (hi - lo));
          if (hc - r > frame.eps + margin || hc + r < frame.eps - margin) return false;
          if (outer.side != 0 && outer.holds(node.lo, node.hi)) {
            ++work_.outer_nodes;
            return false;
          }
          return true;
        },
        [&](const BoxNode& node) {
          for (int i = node.first; i < node.first + node.count; ++i) {
            const std::array<float, 9>& q = box_face_points_[static_cast<size_t>(i)];
            int above = 0;
            int below = 0;
            for (int k = 0; k < 3; ++k) {
              const double h = frame.height(Vec3(q[3 * k], q[3 * k + 1], q[3 * k + 2]));
              above += h > frame.eps + float_margin;
              below += h <= frame.eps - float_margin;
            }
            if (above == 3 || below == 3) continue;
            add_face_cut(box_order_[i], frame);
          }
          return true;
        });
  }
  if (outer.side != 0) close_loose_ends();
  return chain(frame, out);
}

// Follows outgoing arcs until each walk returns to its start. Every node has as many arcs in as out
// (the arcs are a sum of closed boundaries with cancelled pairs removed), so a dead end means an
// inconsistency and the caller falls back.
bool ContourShadow::chain(const PanelFrame& frame, ShadowRegion& out) {
  work_.arcs = arcs_.size();
  used_.assign(arcs_.size(), 0);
  auto pop_outgoing = [&](int node) {
    int e = node_arcs_[node].first_out;
    while (e != -1 && used_[e]) e = next_out_[e];
    node_arcs_[node].first_out = e == -1 ? -1 : next_out_[e];
    return e;
  };
  for (size_t start = 0; start < arcs_.size(); ++start) {
    if (used_[start]) continue;
    ring_.clear();
    const int first_node = arcs_[start][0];
    int e = static_cast<int>(start);
    for (;;) {
      used_[e] = 1;
      const int from = arcs_[e][0];
      ring_.push_back(position(from, frame));
      const int to = arcs_[e][1];
      if (to == first_node) break;
      e = pop_outgoing(to);
      if (e == -1) return false;
    }
    out.add_ring(ring_);
  }
  return true;
}

}  // namespace umbra

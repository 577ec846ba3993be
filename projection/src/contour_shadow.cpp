#include "umbra/projection/contour_shadow.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace umbra {

namespace {

constexpr int kLeafFaces = 8;

// Box heights are compared with a margin of this fraction of the distances involved, so that a box
// said to lie wholly on one side of the plane never holds a vertex whose own computed height
// (rounding ~1e-16 of the same distances) falls on the other side: a straddling face missed by the
// hierarchy would leave a loop open.
constexpr double kBoxMarginRel = 1e-9;

int next_half_edge(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }

// A node's cone is taken as one orientation only when the Sun is at least this far [rad] from the
// cone's edge: then every face's computed cosine to the Sun is beyond +-1e-7, far outside the
// edge-on band and the rounding of the cone's own arithmetic (~1e-15), so the node's faces get the
// orientation each would get alone.
constexpr double kConeMargin = 1e-7;

}  // namespace

ContourShadow::ContourShadow(const TriangleMesh& mesh, Counted counted, int outward_sign)
    : mesh_(&mesh),
      faces_(mesh.faces()),
      welded_(mesh.welded_index()),
      counted_(counted),
      outward_sign_(outward_sign < 0 ? -1 : 1),
      vertex_count_(static_cast<int>(mesh.vertices().size())) {
  twins_ = mesh.half_edge_twins();
  twin_same_direction_.assign(twins_.size(), 0);
  for (size_t h = 0; h < twins_.size(); ++h) {
    const int t = twins_[h];
    if (t >= 0) twin_same_direction_[h] = vertex_of(static_cast<int>(h)) == vertex_of(t) ? 1 : 0;
  }
  const size_t nf = faces_.size();
  order_.resize(nf);
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<Vec3> centroids(nf);
  const auto& vertices = mesh.vertices();
  for (size_t f = 0; f < nf; ++f) {
    centroids[f] = (vertices[faces_[f][0]] + vertices[faces_[f][1]] + vertices[faces_[f][2]]) / 3.0;
  }
  nodes_.reserve(2 * nf / kLeafFaces + 2);
  if (nf > 0) build(0, static_cast<int>(nf), centroids);
  if (!mesh.empty()) {
    center_ = mesh.bounds().center();
    scale_ = mesh.scale();
  }
  const size_t nodes = vertices.size() + mesh.edges().size();
  height_stamp_.assign(vertices.size(), 0u);
  height_.resize(vertices.size());
  node_stamp_.assign(nodes, 0u);
  first_out_.resize(nodes);
  orientation_.assign(nf, 0);
  orientation_stamp_.assign(nf, 0u);
  build_cones_and_seams();
}

// Per node: the cone about the mean normal through every face normal, and the seam. A face's
// position in order_ says which nodes hold it (node ranges nest), so "twin outside the node" is a
// range test.
void ContourShadow::build_cones_and_seams() {
  const std::vector<Vec3>& normals = mesh_->face_normals();
  std::vector<int> position(order_.size());
  for (size_t i = 0; i < order_.size(); ++i) position[order_[i]] = static_cast<int>(i);
  for (Node& node : nodes_) {
    Vec3 sum = Vec3::Zero();
    for (int i = node.face_begin; i < node.face_end; ++i) sum += normals[order_[i]];
    const double norm = sum.norm();
    node.cone_angle = 4.0;
    if (norm > 1e-6 * (node.face_end - node.face_begin)) {
      node.cone_axis = sum / norm;
      double widest = 0.0;
      for (int i = node.face_begin; i < node.face_end; ++i) {
        const double c = std::clamp(node.cone_axis.dot(normals[order_[i]]), -1.0, 1.0);
        widest = std::max(widest, std::acos(c));
      }
      node.cone_angle = widest;
    }
    node.seam_begin = static_cast<int>(seam_.size());
    for (int i = node.face_begin; i < node.face_end; ++i) {
      const int f = order_[i];
      for (int k = 0; k < 3; ++k) {
        const int h = 3 * f + k;
        const int t = twins_[h];
        const bool inside = t >= 0 && position[t / 3] >= node.face_begin && position[t / 3] < node.face_end;
        if (!inside || twin_same_direction_[h]) seam_.push_back(h);
      }
    }
    node.seam_end = static_cast<int>(seam_.size());
  }
}

// Median split on the longest axis of the centroids' box, leaves of up to kLeafFaces faces; node
// boxes bound the faces' vertices.
int ContourShadow::build(int begin, int end, std::vector<Vec3>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box;
  Eigen::AlignedBox3d centroid_box;
  const auto& vertices = mesh_->vertices();
  for (int i = begin; i < end; ++i) {
    const int f = order_[i];
    for (int v : faces_[f]) box.extend(vertices[v]);
    centroid_box.extend(centroids[f]);
  }
  nodes_[index].center = box.center();
  nodes_[index].half = box.sizes() / 2.0;
  nodes_[index].face_begin = begin;
  nodes_[index].face_end = end;
  if (end - begin <= kLeafFaces) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  int axis = 0;
  centroid_box.sizes().maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  const int left = build(begin, mid, centroids);
  const int right = build(mid, end, centroids);
  nodes_[index].first = left;
  nodes_[index].right = right;
  return index;
}

int ContourShadow::orientation(int f) {
  if (orientation_stamp_[f] != step_now_) {
    const double c = mesh_->face_normals()[f].dot(sun_);
    signed char o = c > kEdgeOnCos ? 1 : (c < -kEdgeOnCos ? -1 : 0);
    if (counted_ == Counted::lit_only && o != outward_sign_) o = 0;
    orientation_[f] = o;
    orientation_stamp_[f] = step_now_;
  }
  return orientation_[f];
}

// Face f runs its edge a -> b as o_f (a -> b); its twin g runs it as o_g (a -> b) when stored the
// same way, as -o_g (a -> b) otherwise. The two cancel when those sum to zero.
void ContourShadow::add_contour_of_face(int f) {
  const int o = orientation(f);
  if (o == 0) return;
  for (int k = 0; k < 3; ++k) {
    const int h = 3 * f + k;
    const int t = twins_[h];
    if (t >= 0) {
      const int ot = orientation(t / 3);
      if (ot != 0 && (twin_same_direction_[h] ? ot == -o : ot == o)) continue;
    }
    contour_.push_back(h);
  }
}

void ContourShadow::classify_every_face(const Vec3& sun_body) {
  sun_ = sun_body;
  if (++step_now_ == 0) {
    std::fill(orientation_stamp_.begin(), orientation_stamp_.end(), 0u);
    step_now_ = 1;
  }
  contour_.clear();
  for (size_t f = 0; f < faces_.size(); ++f) add_contour_of_face(static_cast<int>(f));
}

void ContourShadow::classify(const Vec3& sun_body) {
  sun_ = sun_body;
  if (++step_now_ == 0) {
    std::fill(orientation_stamp_.begin(), orientation_stamp_.end(), 0u);
    step_now_ = 1;
  }
  contour_.clear();
  if (nodes_.empty()) return;
  const double quarter = 0.5 * std::numbers::pi;
  stack_.clear();
  stack_.push_back(0);
  while (!stack_.empty()) {
    const Node& node = nodes_[stack_.back()];
    stack_.pop_back();
    const double to_sun = std::acos(std::clamp(node.cone_axis.dot(sun_body), -1.0, 1.0));
    int uniform = 0;  // +1 every face toward the Sun, -1 every face away, 0 mixed or unknown
    if (node.cone_angle < quarter) {
      if (to_sun + node.cone_angle < quarter - kConeMargin) uniform = 1;
      if (to_sun - node.cone_angle > quarter + kConeMargin) uniform = -1;
    }
    if (uniform != 0) {
      // One orientation for every face here: only the seam can hold contour edges.
      const int o = counted_ == Counted::lit_only && uniform != outward_sign_ ? 0 : uniform;
      if (o == 0) continue;
      for (int i = node.seam_begin; i < node.seam_end; ++i) {
        const int h = seam_[i];
        orientation_[h / 3] = static_cast<signed char>(o);
        orientation_stamp_[h / 3] = step_now_;
        const int t = twins_[h];
        if (t >= 0) {
          const int ot = orientation(t / 3);
          if (ot != 0 && (twin_same_direction_[h] ? ot == -o : ot == o)) continue;
        }
        contour_.push_back(h);
      }
      continue;
    }
    if (node.count == 0) {
      stack_.push_back(node.first);
      stack_.push_back(node.right);
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) add_contour_of_face(order_[i]);
  }
}

double ContourShadow::height(int v, const PanelFrame& frame) {
  if (height_stamp_[v] != stamp_now_) {
    height_[v] = frame.height(mesh_->vertices()[v]);
    height_stamp_[v] = stamp_now_;
  }
  return height_[v];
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
    if (node_stamp_[node] != stamp_now_) {
      node_stamp_[node] = stamp_now_;
      first_out_[node] = -1;
    }
  }
  next_out_.push_back(first_out_[from]);
  first_out_[from] = id;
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

bool ContourShadow::loops(const PanelFrame& frame, ShadowRegion& out) {
  if (++stamp_now_ == 0) {
    std::fill(height_stamp_.begin(), height_stamp_.end(), 0u);
    std::fill(node_stamp_.begin(), node_stamp_.end(), 0u);
    stamp_now_ = 1;
  }
  arcs_.clear();
  next_out_.clear();
  cut_faces_ = 0;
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
  // The cut segments, from the faces whose boxes straddle the plane only.
  if (!nodes_.empty()) {
    const double margin = kBoxMarginRel * (scale_ + (center_ - frame.origin).norm());
    const Vec3 abs_n = frame.n.cwiseAbs();
    stack_.clear();
    stack_.push_back(0);
    while (!stack_.empty()) {
      const Node& node = nodes_[stack_.back()];
      stack_.pop_back();
      const double hc = frame.height(node.center);
      const double r = abs_n.dot(node.half);
      if (hc - r > frame.eps + margin || hc + r < frame.eps - margin) continue;
      if (node.count == 0) {
        stack_.push_back(node.first);
        stack_.push_back(node.right);
        continue;
      }
      for (int i = node.first; i < node.first + node.count; ++i) add_face_cut(order_[i], frame);
    }
  }
  return chain(frame, out);
}

// Follows outgoing arcs until each walk returns to its start. Every node has as many arcs in as out
// (the arcs are a sum of closed boundaries with cancelled pairs removed), so a dead end means an
// inconsistency and the caller falls back.
bool ContourShadow::chain(const PanelFrame& frame, ShadowRegion& out) {
  used_.assign(arcs_.size(), 0);
  auto pop_outgoing = [&](int node) {
    int e = first_out_[node];
    while (e != -1 && used_[e]) e = next_out_[e];
    first_out_[node] = e == -1 ? -1 : next_out_[e];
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

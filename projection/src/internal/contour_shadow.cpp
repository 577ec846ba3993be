#include "internal/contour_shadow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace umbra {

namespace {

constexpr int kLeafFaces = 8;
constexpr int kChunkEdges = 16;

// Box heights are compared with a margin of this fraction of the distances involved, so that a box
// said to lie wholly on one side of the plane never holds a vertex whose own computed height
// (rounding ~1e-16 of the same distances) falls on the other side: a straddling face missed by the
// hierarchy would leave a loop open.
constexpr double kBoxMarginRel = 1e-9;
constexpr double kFloatMarginRel = 1e-6;

int next_half_edge(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }

// The nearest float at or below (above) x: boxes rounded outward still hold what they bound.
float float_below(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float float_above(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// A node's cone is taken as one orientation only when every direction in it has a cosine to the
// Sun beyond +-kConeMargin: then every face's computed cosine is beyond +-1e-7 less the rounding
// of the cone's own arithmetic (~1e-15), far outside the edge-on band, so the node's faces get the
// orientation each would get alone. The cone's cosine is widened by kConeSlack for the same reason.
constexpr double kConeMargin = 1e-7;
constexpr double kConeSlack = 1e-12;

// Per normal of a run: +keep_front when it faces the Sun, -keep_back when it faces away, 0
// edge-on; the products in orientation_of_normal()'s order, so that both agree bit for bit.
void orient_run(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                signed char* __restrict out, int n, double sx, double sy, double sz, long long keep_front,
                long long keep_back) {
  for (int i = 0; i < n; ++i) {
    const double c = x[i] * sx + y[i] * sy + z[i] * sz;
    const long long front = c > ContourShadow::kEdgeOnCos;
    const long long back = c < -ContourShadow::kEdgeOnCos;
    out[i] = static_cast<signed char>(keep_front * front - keep_back * back);
  }
}

}  // namespace

ContourShadow::ContourShadow(const TriangleMesh& mesh, Counted counted, int outward_sign,
                             double coherent_max_angle_deg)
    : mesh_(&mesh),
      faces_(mesh.faces()),
      welded_(mesh.welded_index()),
      counted_(counted),
      outward_sign_(outward_sign < 0 ? -1 : 1),
      vertex_count_(static_cast<int>(mesh.vertices().size())) {
  coherent_min_cos_ = std::cos(std::clamp(coherent_max_angle_deg, 0.0, 180.0) * std::numbers::pi / 180.0);
  twins_ = mesh.half_edge_twins();
  twin_same_direction_.assign(twins_.size(), 0);
  for (size_t h = 0; h < twins_.size(); ++h) {
    const int t = twins_[h];
    if (t >= 0) twin_same_direction_[h] = vertex_of(static_cast<int>(h)) == vertex_of(t) ? 1 : 0;
  }
  const size_t nf = faces_.size();
  const auto& vertices = mesh.vertices();
  std::vector<Vec3> centroids(nf);
  for (size_t f = 0; f < nf; ++f) {
    centroids[f] = (vertices[faces_[f][0]] + vertices[faces_[f][1]] + vertices[faces_[f][2]]) / 3.0;
  }
  // Two hierarchies over the same faces, each split on what its walk asks: the cone hierarchy on
  // the faces' normals (classify(): its nodes are patches of the Gauss sphere, so their cones stay
  // narrow from the top down and the walk follows the terminator's great circle), the box
  // hierarchy on their centroids (loops(): its nodes are compact in space, so the plane cut opens
  // only the boxes the plane passes through).
  order_.resize(nf);
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * nf / kLeafFaces + 2);
  if (nf > 0) build(0, static_cast<int>(nf), mesh.face_normals());
  box_order_.resize(nf);
  std::iota(box_order_.begin(), box_order_.end(), 0);
  box_nodes_.reserve(2 * nf / kLeafFaces + 2);
  if (nf > 0) build_boxes(0, static_cast<int>(nf), centroids);
  box_face_points_.resize(nf);
  for (size_t i = 0; i < nf; ++i) {
    const auto& face = faces_[box_order_[i]];
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = vertices[welded_[face[k]]];
      for (int d = 0; d < 3; ++d) box_face_points_[i][3 * k + d] = static_cast<float>(p[d]);
    }
  }
  if (!mesh.empty()) {
    center_ = mesh.bounds().center();
    scale_ = mesh.scale();
  }
  const size_t nodes = vertices.size() + mesh.edges().size();
  height_.assign(vertices.size(), {});
  node_arcs_.assign(nodes, {});
  orientation_.assign(nf, {});
  member_.assign(3 * nf, {});
  build_cones_and_edge_lists();
  // Each cone node's box in space (children follow their parent in nodes_), for classify_for().
  node_boxes_.resize(nodes_.size());
  for (size_t i = nodes_.size(); i-- > 0;) {
    const Node& node = nodes_[i];
    Eigen::AlignedBox3d box;
    if (node.count != 0) {
      for (int p = node.first; p < node.first + node.count; ++p) {
        for (int k = 0; k < 3; ++k) box.extend(vertices[welded_[faces_[order_[p]][k]]]);
      }
    } else {
      for (int child : {node.first, node.right}) {
        for (int d = 0; d < 3; ++d) {
          box.min()[d] = std::min(box.min()[d], static_cast<double>(node_boxes_[child][0][d]));
          box.max()[d] = std::max(box.max()[d], static_cast<double>(node_boxes_[child][1][d]));
        }
      }
    }
    for (int d = 0; d < 3; ++d) {
      node_boxes_[i][0][d] = float_below(box.min()[d]);
      node_boxes_[i][1][d] = float_above(box.max()[d]);
    }
  }
}

// Per node: the cone about the mean normal through every face normal, the cross edges and the
// specials. A face's position in order_ says which nodes hold it (node ranges nest).
void ContourShadow::build_cones_and_edge_lists() {
  const std::vector<Vec3>& normals = mesh_->face_normals();
  position_.resize(order_.size());
  for (size_t i = 0; i < order_.size(); ++i) position_[order_[i]] = static_cast<int>(i);
  // The incremental classification's view of the faces, in the cone hierarchy's order: a leaf's
  // faces and (mostly) their neighbours sit together in memory.
  ordered_normals_.resize(order_.size());
  ordered_twin_.assign(3 * order_.size(), -1);
  for (size_t i = 0; i < order_.size(); ++i) {
    ordered_normals_[i] = normals[order_[i]];
    for (int k = 0; k < 3; ++k) {
      const int t = twins_[3 * order_[i] + k];
      if (t >= 0) ordered_twin_[3 * i + k] = (ordered_half_edge(t) << 1) | twin_same_direction_[3 * order_[i] + k];
    }
  }
  for (Node& node : nodes_) {
    Vec3 sum = Vec3::Zero();
    for (int i = node.face_begin; i < node.face_end; ++i) sum += normals[order_[i]];
    const double norm = sum.norm();
    node.cone_cos = -1.0;
    node.cone_sin = 1.0;
    if (norm > 1e-6 * (node.face_end - node.face_begin)) {
      node.cone_axis = sum / norm;
      double narrowest = 1.0;
      for (int i = node.face_begin; i < node.face_end; ++i) {
        narrowest = std::min(narrowest, node.cone_axis.dot(normals[order_[i]]));
      }
      node.cone_cos = std::clamp(narrowest - kConeSlack, -1.0, 1.0);
      node.cone_sin = std::min(1.0, std::sqrt(std::max(0.0, 1.0 - node.cone_cos * node.cone_cos)) + kConeSlack);
    }
  }
  // Specials in face order, so that every node's are one range.
  std::vector<int> special_before(order_.size() + 1, 0);
  for (size_t i = 0; i < order_.size(); ++i) {
    special_before[i] = static_cast<int>(special_.size());
    for (int k = 0; k < 3; ++k) {
      const int h = 3 * order_[i] + k;
      if (twins_[h] < 0 || twin_same_direction_[h]) special_.push_back(h);
    }
  }
  special_before[order_.size()] = static_cast<int>(special_.size());
  for (Node& node : nodes_) {
    node.special_begin = special_before[node.face_begin];
    node.special_end = special_before[node.face_end];
  }
  // Each opposite-direction pair at the lowest node holding both faces (none when that is a leaf).
  std::vector<std::pair<int, int>> at_node;  // (node, half-edge of the face on the left)
  for (size_t h = 0; h < twins_.size(); ++h) {
    const int t = twins_[h];
    if (t < 0 || twin_same_direction_[h]) continue;
    int a = position_[h / 3];
    int b = position_[t / 3];
    if (a > b) continue;  // each pair once, from the face earlier in order_ (the left side)
    int n = 0;
    for (;;) {
      const Node& node = nodes_[n];
      if (node.count != 0) break;  // both in this leaf
      const int mid = nodes_[node.right].face_begin;
      if (b < mid) {
        n = node.first;
      } else if (a >= mid) {
        n = node.right;
      } else {
        break;
      }
    }
    at_node.emplace_back(n, static_cast<int>(h));
  }
  // By node, then in the hierarchy's face order, so that a run of consecutive cross edges is a
  // compact stretch of the cut between the children.
  std::sort(at_node.begin(), at_node.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return position_[a.second / 3] < position_[b.second / 3] ||
           (position_[a.second / 3] == position_[b.second / 3] && a.second < b.second);
  });
  std::vector<int> count(nodes_.size() + 1, 0);
  for (const auto& [n, h] : at_node) ++count[n + 1];
  for (size_t n = 0; n < nodes_.size(); ++n) count[n + 1] += count[n];
  for (size_t n = 0; n < nodes_.size(); ++n) {
    nodes_[n].cross_begin = count[n];
    nodes_[n].cross_end = count[n + 1];
  }
  for (auto& column : cross_.normal) column.resize(at_node.size());
  cross_.h.resize(at_node.size());
  cross_.t.resize(at_node.size());
  for (size_t i = 0; i < at_node.size(); ++i) {
    const int h = at_node[i].second;
    const int t = twins_[h];
    cross_.h[i] = h;
    cross_.t[i] = t;
    for (int d = 0; d < 3; ++d) {
      cross_.normal[d][i] = normals[h / 3][d];
      cross_.normal[3 + d][i] = normals[t / 3][d];
    }
  }
  for (Node& node : nodes_) {
    node.chunk_begin = static_cast<int>(chunks_.size());
    for (int b = node.cross_begin; b < node.cross_end; b += kChunkEdges) {
      Chunk chunk;
      chunk.begin = b;
      chunk.end = std::min(node.cross_end, b + kChunkEdges);
      Vec3 sum = Vec3::Zero();
      for (int i = chunk.begin; i < chunk.end; ++i) sum += normals[cross_.h[i] / 3] + normals[cross_.t[i] / 3];
      const double norm = sum.norm();
      if (norm > 1e-6 * 2 * (chunk.end - chunk.begin)) {
        chunk.cone_axis = sum / norm;
        double narrowest = 1.0;
        for (int i = chunk.begin; i < chunk.end; ++i) {
          narrowest = std::min({narrowest, chunk.cone_axis.dot(normals[cross_.h[i] / 3]),
                                chunk.cone_axis.dot(normals[cross_.t[i] / 3])});
        }
        chunk.cone_cos = std::clamp(narrowest - kConeSlack, -1.0, 1.0);
        chunk.cone_sin = std::min(1.0, std::sqrt(std::max(0.0, 1.0 - chunk.cone_cos * chunk.cone_cos)) + kConeSlack);
      }
      chunks_.push_back(chunk);
    }
    node.chunk_end = static_cast<int>(chunks_.size());
  }
}

// Median split on the longest axis of the keys' box (the faces' normals), leaves of up to
// kLeafFaces faces.
int ContourShadow::build(int begin, int end, const std::vector<Vec3>& keys) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_[index].face_begin = begin;
  nodes_[index].face_end = end;
  if (end - begin <= kLeafFaces) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  Eigen::AlignedBox3d key_box;
  for (int i = begin; i < end; ++i) key_box.extend(keys[order_[i]]);
  int axis = 0;
  key_box.sizes().maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return keys[a][axis] < keys[b][axis]; });
  const int left = build(begin, mid, keys);
  const int right = build(mid, end, keys);
  nodes_[index].first = left;
  nodes_[index].right = right;
  return index;
}

// Median split on the longest axis of the centroids' box, leaves of up to kLeafFaces faces; node
// boxes bound the faces' vertices.
int ContourShadow::build_boxes(int begin, int end, const std::vector<Vec3>& centroids) {
  const int index = static_cast<int>(box_nodes_.size());
  box_nodes_.emplace_back();
  Eigen::AlignedBox3d box;
  Eigen::AlignedBox3d centroid_box;
  const auto& vertices = mesh_->vertices();
  for (int i = begin; i < end; ++i) {
    const int f = box_order_[i];
    for (int v : faces_[f]) {
      box.extend(vertices[v]);
      box.extend(vertices[welded_[v]]);  // the arcs' ends are welded vertices
    }
    centroid_box.extend(centroids[f]);
  }
  // Floats, rounded outward so that the box still holds every vertex: half the node's bytes, so a
  // walk that misses the cache on most nodes misses half as often (two nodes a line, the left child
  // beside its parent).
  for (int d = 0; d < 3; ++d) {
    box_nodes_[index].lo[d] = float_below(box.min()[d]);
    box_nodes_[index].hi[d] = float_above(box.max()[d]);
  }
  if (end - begin <= kLeafFaces) {
    box_nodes_[index].first = begin;
    box_nodes_[index].count = end - begin;
    return index;
  }
  int axis = 0;
  centroid_box.sizes().maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(box_order_.begin() + begin, box_order_.begin() + mid, box_order_.begin() + end,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  build_boxes(begin, mid, centroids);  // the left child, at index + 1
  const int right = build_boxes(mid, end, centroids);
  box_nodes_[index].first = right;
  return index;
}

// The one place a face's orientation is computed, so that every path agrees bit for bit.
int ContourShadow::orientation_of_normal(const Vec3& normal) const { return orientation_toward(normal, sun_); }

int ContourShadow::orientation_toward(const Vec3& normal, const Vec3& sun) const {
  const double c = normal.x() * sun.x() + normal.y() * sun.y() + normal.z() * sun.z();
  const int o = c > kEdgeOnCos ? 1 : (c < -kEdgeOnCos ? -1 : 0);
  return counted_ == Counted::lit_only && o != outward_sign_ ? 0 : o;
}

int ContourShadow::orientation(int f) {
  Stamped<signed char>& o = orientation_[f];
  if (o.stamp != step_now_) {
    o.value = static_cast<signed char>(orientation_of_normal(mesh_->face_normals()[f]));
    o.stamp = step_now_;
  }
  return o.value;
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
  next_step(sun_body);
  pruned_ = {};
  contour_.clear();
  for (size_t f = 0; f < faces_.size(); ++f) add_contour_of_face(static_cast<int>(f));
  members_current_ = false;
  coherent_ = true;
  coherent_sun_ = sun_;
}

// +1 (-1) when every face under the node has its stored normal toward (away from) the Sun, as
// orientation() of each would say; 0 when mixed or unknown.
// With d = cos(angle of the axis to the Sun), the cone's directions have cosines to the Sun between
// cos(angle + half-angle) and cos(angle - half-angle), expanded without an arc cosine.
int ContourShadow::uniform_orientation(const Vec3& axis, double cone_cos, double cone_sin) const {
  return uniform_orientation_toward(axis, cone_cos, cone_sin, sun_);
}

int ContourShadow::uniform_orientation_toward(const Vec3& axis, double cone_cos, double cone_sin,
                                              const Vec3& sun) const {
  if (!(cone_cos > 0.0)) return 0;
  const double d = std::clamp(axis.dot(sun), -1.0, 1.0);
  const double across = std::sqrt(1.0 - d * d) * cone_sin;
  if (d * cone_cos - across > kConeMargin) return 1;
  if (d * cone_cos + across < -kConeMargin) return -1;
  return 0;
}

int ContourShadow::uniform_orientation(const Node& node) const {
  return uniform_orientation(node.cone_axis, node.cone_cos, node.cone_sin);
}

// Appends h when its face counts and its twin does not cancel it.
void ContourShadow::add_if_contour(int h) {
  const int o = orientation(h / 3);
  if (o == 0) return;
  const int t = twins_[h];
  if (t >= 0) {
    const int ot = orientation(t / 3);
    if (ot != 0 && (twin_same_direction_[h] ? ot == -o : ot == o)) return;
  }
  contour_.push_back(h);
}

// An opposite-direction pair cancels when both faces count alike. The orientations are computed
// as orientation_of_normal() computes them (the same products in the same order), in a loop the
// compiler vectorises, then the few pairs that differ are emitted.
void ContourShadow::check_cross_edges(const Node& node) {
  // Runs whose cone has one orientation cancel whole; neighbouring runs that do not are checked
  // together.
  int pending = -1;
  for (int c = node.chunk_begin; c < node.chunk_end; ++c) {
    const Chunk& chunk = chunks_[c];
    ++work_.cross_chunks;
    if (uniform_orientation(chunk.cone_axis, chunk.cone_cos, chunk.cone_sin) != 0) {
      if (pending >= 0) check_cross_range(pending, chunk.begin);
      pending = -1;
    } else if (pending < 0) {
      pending = chunk.begin;
    }
  }
  if (pending >= 0) check_cross_range(pending, node.cross_end);
}

void ContourShadow::check_cross_range(int begin, int end) {
  const int n = end - begin;
  work_.cross_edges += static_cast<size_t>(n);
  if (cross_side_.size() < 2 * static_cast<size_t>(n)) cross_side_.resize(2 * static_cast<size_t>(n));
  const double sx = sun_.x(), sy = sun_.y(), sz = sun_.z();
  // orientation_of_normal() without branches (which keep the compiler from vectorising): a side
  // that does not count contributes 0.
  const bool lit_only = counted_ == Counted::lit_only;
  // (64-bit lanes as wide as the doubles', which GCC 12 vectorises where it does not for int.)
  const long long keep_front = !lit_only || outward_sign_ > 0 ? 1 : 0;
  const long long keep_back = !lit_only || outward_sign_ < 0 ? 1 : 0;
  for (int side = 0; side < 2; ++side) {
    orient_run(cross_.normal[3 * side].data() + begin, cross_.normal[3 * side + 1].data() + begin,
               cross_.normal[3 * side + 2].data() + begin, cross_side_.data() + side * n, n, sx, sy, sz, keep_front,
               keep_back);
  }
  for (int i = 0; i < n; ++i) {
    const int a = cross_side_[i];
    const int b = cross_side_[n + i];
    if (a == b) continue;
    if (a != 0) contour_.push_back(cross_.h[begin + i]);
    if (b != 0) contour_.push_back(cross_.t[begin + i]);
  }
}

void ContourShadow::classify(const Vec3& sun_body) {
  if (would_update(sun_body)) {
    if (classify_incremental(sun_body)) return;
    const size_t tried = work_.changed_faces;
    classify_from_scratch(sun_body);
    work_.abandoned_after = tried;
    return;
  }
  classify_from_scratch(sun_body);
}

void ContourShadow::next_step(const Vec3& sun_body) {
  sun_ = sun_body;
  if (++step_now_ == 0) {
    for (auto& o : orientation_) o.stamp = 0u;
    step_now_ = 1;
  }
  const size_t reach_nodes = work_.reach_nodes;  // may_reach() runs before classify() for a panel
  work_ = Work{};
  work_.reach_nodes = reach_nodes;
}

void ContourShadow::classify_from_scratch(const Vec3& sun_body) {
  next_step(sun_body);
  contour_.clear();
  coherent_ = false;
  pruned_ = {};
  if (nodes_.empty()) return;
  walk_from_root(pruned_);
  // The set view of the contour is made only when an update needs it: a run of 60 s steps never does.
  members_current_ = false;
  coherent_ = true;
  coherent_sun_ = sun_;
}

void ContourShadow::classify_for(const Vec3& sun_body, const PanelFrame& frame) {
  next_step(sun_body);
  contour_.clear();
  coherent_ = false;  // not the whole contour: the next step walks
  members_current_ = false;
  pruned_ = outer_half_plane(frame);
  if (!nodes_.empty()) walk_from_root(pruned_);
}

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

// The contour toward sun_body from the last step's: the faces whose orientation changed have their
// normals between the two Suns' terminators, so the walk opens only the nodes whose cones are not
// one orientation alike under both, and each changed face re-decides its three edges and their
// twins. An edge neither of whose faces changed keeps its status, so the result is the set the walk
// from scratch finds (contour_shadow_test checks it on every step of random Sun paths).
bool ContourShadow::classify_incremental(const Vec3& sun_body) {
  const Vec3 previous = coherent_sun_;
  next_step(sun_body);
  work_.incremental = true;
  coherent_ = false;  // until the update completes
  const size_t budget = std::max<size_t>(256, faces_.size() / 8);
  if (!members_current_) {
    if (++member_epoch_ == 0) {
      for (Member& m : member_) m.epoch = 0u;
      member_epoch_ = 1;
    }
    for (size_t i = 0; i < contour_.size(); ++i) member_[ordered_half_edge(contour_[i])] = {member_epoch_, static_cast<int>(i)};
    members_current_ = true;
  }
  auto update = [&](int oh) {
    const int p = oh / 3;
    const int o = orientation_toward(ordered_normals_[static_cast<size_t>(p)], sun_);
    bool member = o != 0;
    const int twin = ordered_twin_[static_cast<size_t>(oh)];
    if (member && twin >= 0) {
      const int ot = orientation_toward(ordered_normals_[static_cast<size_t>((twin >> 1) / 3)], sun_);
      if (ot != 0 && ((twin & 1) ? ot == -o : ot == o)) member = false;
    }
    Member& m = member_[static_cast<size_t>(oh)];
    const bool was = m.epoch == member_epoch_ && m.index >= 0;
    if (member && !was) {
      m = {member_epoch_, static_cast<int>(contour_.size())};
      contour_.push_back(3 * order_[static_cast<size_t>(p)] + oh % 3);
    } else if (!member && was) {
      const int last = contour_.back();
      contour_[static_cast<size_t>(m.index)] = last;
      member_[ordered_half_edge(last)].index = m.index;
      contour_.pop_back();
      m.index = -1;
    }
  };
  walk_.clear();
  walk_.push_back({0, 0});
  while (!walk_.empty()) {
    const Node& node = nodes_[walk_.back()[0]];
    walk_.pop_back();
    ++work_.cone_nodes;
    const int before = uniform_orientation_toward(node.cone_axis, node.cone_cos, node.cone_sin, previous);
    if (before != 0 && before == uniform_orientation(node)) continue;  // no face here changed
    if (node.count == 0) {
      walk_.push_back({node.first, 0});
      walk_.push_back({node.right, 0});
      continue;
    }
    work_.leaf_faces += static_cast<size_t>(node.count);
    for (int p = node.first; p < node.first + node.count; ++p) {
      const Vec3& normal = ordered_normals_[static_cast<size_t>(p)];
      if (orientation_toward(normal, previous) == orientation_toward(normal, sun_)) continue;
      if (++work_.changed_faces > budget) return false;  // the walk from scratch is cheaper
      for (int k = 0; k < 3; ++k) {
        update(3 * p + k);
        const int twin = ordered_twin_[static_cast<size_t>(3 * p + k)];
        if (twin >= 0) update(twin >> 1);
      }
    }
  }
  coherent_ = true;
  coherent_sun_ = sun_;
  return true;
}

void ContourShadow::walk_from_root(const OuterHalfPlane& outer) {
  auto counted = [&](int uniform) { return counted_ == Counted::lit_only && uniform != outward_sign_ ? 0 : uniform; };
  walk_.clear();
  walk_.push_back({0, uniform_orientation(nodes_[0])});
  while (!walk_.empty()) {
    const int index = walk_.back()[0];
    const Node& node = nodes_[index];
    const int uniform = walk_.back()[1];
    walk_.pop_back();
    ++work_.cone_nodes;
    // Every arc of these faces projects beyond the window's outer side: loops() closes without it.
    if (outer.side != 0 && outer.holds(node_boxes_[index][0], node_boxes_[index][1])) {
      ++work_.outer_nodes;
      continue;
    }
    // Twins with no partner or running the same way never cancel by position; look at each.
    auto add_specials = [&] {
      work_.special_edges += static_cast<size_t>(node.special_end - node.special_begin);
      for (int i = node.special_begin; i < node.special_end; ++i) add_if_contour(special_[i]);
    };
    if (uniform != 0) {
      // One orientation for every face here: every opposite-direction edge inside cancels.
      add_specials();
      continue;
    }
    if (node.count != 0) {
      // A mixed leaf: the pairs inside it (pairs leaving it are an ancestor's cross edges).
      work_.leaf_faces += static_cast<size_t>(node.count);
      check_cross_edges(node);
      add_specials();
      continue;
    }
    const int left_uniform = uniform_orientation(nodes_[node.first]);
    const int right_uniform = uniform_orientation(nodes_[node.right]);
    const int left = counted(left_uniform);
    const int right = counted(right_uniform);
    if (left_uniform != 0 && right_uniform != 0) {
      // Opposite-direction pairs across: they cancel when both sides count alike.
      if (left != right) {
        for (int i = node.cross_begin; i < node.cross_end; ++i) {
          if (left != 0) contour_.push_back(cross_.h[i]);
          if (right != 0) contour_.push_back(cross_.t[i]);
        }
      }
    } else {
      check_cross_edges(node);
    }
    walk_.push_back({node.first, left_uniform});
    walk_.push_back({node.right, right_uniform});
  }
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

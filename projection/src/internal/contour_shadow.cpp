// The construction: the twin table, the cone hierarchy on the faces' normals with its cross edges,
// chunks and specials (classify(), contour_walk.cpp), and the box hierarchy on their centroids
// (loops() and may_reach(), contour_loops.cpp).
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

}  // namespace umbra

// The contour walk (classify() and its variants): which half-edges are contour edges toward this
// step's Sun, found through the cone hierarchy from the root, or updated from the last step's.
#include "internal/contour_shadow.hpp"

#include <algorithm>
#include <cmath>

namespace umbra {

namespace {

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

}  // namespace umbra

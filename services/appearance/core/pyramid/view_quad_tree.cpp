#include "services/appearance/core/pyramid/view_quad_tree.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::appearance::pyramid {

ViewQuadTree::ViewQuadTree(int leaf_capacity, int max_depth, float initial_half_extent_m)
    : leaf_capacity_(std::max(1, leaf_capacity)),
      max_depth_(std::clamp(max_depth, 1, 40)),
      initial_half_(initial_half_extent_m > 0.0f ? initial_half_extent_m : 32.0f) {}

void ViewQuadTree::clear() {
  nodes_.clear();
  free_.clear();
  root_ = -1;
  size_ = 0;
}

std::int32_t ViewQuadTree::newNode(const Eigen::Vector2f& centre, float half) {
  std::int32_t idx;
  if (!free_.empty()) {
    idx = free_.back();
    free_.pop_back();
    nodes_[static_cast<std::size_t>(idx)] = Node{};
  } else {
    idx = static_cast<std::int32_t>(nodes_.size());
    nodes_.emplace_back();
  }
  Node& n = nodes_[static_cast<std::size_t>(idx)];
  n.centre = centre;
  n.half = half;
  return idx;
}

void ViewQuadTree::growToContain(const Eigen::Vector2f& p) {
  if (root_ < 0) {
    // Centre the first root on a grid of its own size, so roots are reproducible.
    const float side = 2.0f * initial_half_;
    const Eigen::Vector2f c((std::floor(p.x() / side) + 0.5f) * side, (std::floor(p.y() / side) + 0.5f) * side);
    root_ = newNode(c, initial_half_);
    return;
  }
  for (;;) {
    // Copies: newNode() may reallocate nodes_.
    const Eigen::Vector2f rc = nodes_[static_cast<std::size_t>(root_)].centre;
    const float rh = nodes_[static_cast<std::size_t>(root_)].half;
    if (contains(rc, rh, p)) return;
    // New root twice the size with the old root as the quadrant facing away from p.
    const float sx = p.x() >= rc.x() ? 1.0f : -1.0f;
    const float sy = p.y() >= rc.y() ? 1.0f : -1.0f;
    const Eigen::Vector2f c = rc + Eigen::Vector2f(sx, sy) * rh;
    const std::int32_t old_root = root_;
    const std::int32_t nr = newNode(c, 2.0f * rh);
    const int old_quadrant = (rc.x() >= c.x() ? 1 : 0) | (rc.y() >= c.y() ? 2 : 0);
    for (int q = 0; q < 4; ++q) {
      const Eigen::Vector2f qc = c + Eigen::Vector2f((q & 1) ? 1.0f : -1.0f, (q & 2) ? 1.0f : -1.0f) * rh;
      const std::int32_t child = q == old_quadrant ? old_root : newNode(qc, rh);
      nodes_[static_cast<std::size_t>(nr)].child[q] = child;
    }
    root_ = nr;
  }
}

void ViewQuadTree::split(std::int32_t node, int depth) {
  if (depth >= max_depth_) return;
  const Eigen::Vector2f c = nodes_[static_cast<std::size_t>(node)].centre;
  const float h = nodes_[static_cast<std::size_t>(node)].half * 0.5f;
  std::int32_t kids[4];
  for (int q = 0; q < 4; ++q) {
    kids[q] = newNode(c + Eigen::Vector2f((q & 1) ? h : -h, (q & 2) ? h : -h), h);
  }
  Node& n = nodes_[static_cast<std::size_t>(node)];
  for (const Entry& e : n.entries) nodes_[static_cast<std::size_t>(kids[quadrant(n, e.xy)])].entries.push_back(e);
  n.entries.clear();
  n.entries.shrink_to_fit();
  for (int q = 0; q < 4; ++q) n.child[q] = kids[q];
  for (int q = 0; q < 4; ++q) {
    if (static_cast<int>(nodes_[static_cast<std::size_t>(kids[q])].entries.size()) > leaf_capacity_) {
      split(kids[q], depth + 1);
    }
  }
}

void ViewQuadTree::insert(std::uint32_t id, const Eigen::Vector2f& xy) {
  growToContain(xy);
  std::int32_t node = root_;
  int depth = 0;
  while (!nodes_[static_cast<std::size_t>(node)].leaf()) {
    const Node& n = nodes_[static_cast<std::size_t>(node)];
    node = n.child[quadrant(n, xy)];
    ++depth;
  }
  Node& leaf = nodes_[static_cast<std::size_t>(node)];
  leaf.entries.push_back({id, xy});
  ++size_;
  if (static_cast<int>(leaf.entries.size()) > leaf_capacity_) split(node, depth);
}

bool ViewQuadTree::remove(std::uint32_t id, const Eigen::Vector2f& xy) {
  if (root_ < 0) return false;
  std::vector<std::int32_t> path;
  path.reserve(32);
  std::int32_t node = root_;
  const Node& r = nodes_[static_cast<std::size_t>(root_)];
  if (!contains(r.centre, r.half, xy)) return false;
  while (!nodes_[static_cast<std::size_t>(node)].leaf()) {
    path.push_back(node);
    const Node& n = nodes_[static_cast<std::size_t>(node)];
    node = n.child[quadrant(n, xy)];
  }
  auto& entries = nodes_[static_cast<std::size_t>(node)].entries;
  const auto it = std::find_if(entries.begin(), entries.end(),
                               [&](const Entry& e) { return e.id == id && e.xy == xy; });
  if (it == entries.end()) return false;
  *it = entries.back();
  entries.pop_back();
  --size_;
  // Merge parents whose four children are leaves holding few points, so the
  // tree shrinks behind the robot as old views are dropped.
  for (auto d = path.rbegin(); d != path.rend(); ++d) {
    Node& parent = nodes_[static_cast<std::size_t>(*d)];
    std::size_t total = 0;
    bool all_leaves = true;
    for (std::int32_t c : parent.child) {
      const Node& ch = nodes_[static_cast<std::size_t>(c)];
      all_leaves = all_leaves && ch.leaf();
      total += ch.entries.size();
    }
    if (!all_leaves || static_cast<int>(total) > leaf_capacity_ / 2) break;
    std::vector<Entry> merged;
    merged.reserve(total);
    std::int32_t kids[4];
    std::copy(std::begin(parent.child), std::end(parent.child), kids);
    for (std::int32_t c : kids) {
      auto& ce = nodes_[static_cast<std::size_t>(c)].entries;
      merged.insert(merged.end(), ce.begin(), ce.end());
      nodes_[static_cast<std::size_t>(c)] = Node{};
      free_.push_back(c);
    }
    Node& p = nodes_[static_cast<std::size_t>(*d)];
    for (auto& c : p.child) c = -1;
    p.entries = std::move(merged);
  }
  return true;
}

ViewMemory::ViewMemory(int feature_dim, int max_views, float value_min, float value_max, int leaf_capacity)
    : dim_(std::max(1, feature_dim)),
      lo_(value_min),
      scale_(255.0f / std::max(1e-6f, value_max - value_min)),
      inv_scale_(1.0f / scale_),
      views_(static_cast<std::size_t>(std::max(1, max_views))),
      bytes_(static_cast<std::size_t>(std::max(1, max_views)) * static_cast<std::size_t>(dim_)),
      tree_(leaf_capacity) {}

void ViewMemory::clear() {
  tree_.clear();
  next_ = 0;
  count_ = 0;
}

std::uint32_t ViewMemory::add(const Eigen::Vector2f& xy_odom, float range_m, std::uint32_t frame, const float* features) {
  const auto slot = static_cast<std::uint32_t>(next_);
  if (count_ == views_.size()) {
    tree_.remove(slot, views_[slot].xy_odom);  // the oldest view
    ++dropped_;
  } else {
    ++count_;
  }
  views_[slot] = StoredView{xy_odom, range_m, frame, -1};
  std::uint8_t* dst = bytes_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(dim_);
  for (int i = 0; i < dim_; ++i) {
    const float q = std::round((features[i] - lo_) * scale_);
    dst[i] = static_cast<std::uint8_t>(std::clamp(q, 0.0f, 255.0f));
  }
  tree_.insert(slot, xy_odom);
  next_ = (next_ + 1) % views_.size();
  return slot;
}

void ViewMemory::features(std::uint32_t slot, float* out) const {
  const std::uint8_t* src = bytes_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(dim_);
  for (int i = 0; i < dim_; ++i) out[i] = lo_ + static_cast<float>(src[i]) * inv_scale_;
}

}  // namespace farsight::appearance::pyramid

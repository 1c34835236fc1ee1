#pragma once
// Spatial label propagation store (N §IV-C, Fig. 5): a point quad-tree over
// odom XY indexing past views (windows) of the ground, so that when a place
// gets a stereo label every earlier view of it can be found in O(log n) and
// trained on. ViewQuadTree is the index (ids at points; the root grows to
// cover new points as the robot travels, leaves split past leaf_capacity and
// merge back when emptied). ViewMemory holds a bounded number of views with
// their feature vectors quantised to bytes; when full, the oldest view is
// dropped. Neither is thread safe.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace farsight::appearance::pyramid {

class ViewQuadTree {
 public:
  explicit ViewQuadTree(int leaf_capacity = 16, int max_depth = 24, float initial_half_extent_m = 32.0f);

  // Adds id at xy (finite). Ids need not be unique; remove() takes the pair.
  void insert(std::uint32_t id, const Eigen::Vector2f& xy);
  // Removes id stored at xy; false if it is not there.
  bool remove(std::uint32_t id, const Eigen::Vector2f& xy);
  // Calls fn(id, xy) for every point within radius_m of centre.
  template <typename Fn>
  void query(const Eigen::Vector2f& centre, float radius_m, Fn&& fn) const;
  void clear();

  std::size_t size() const { return size_; }
  std::size_t nodeCount() const { return nodes_.size() - free_.size(); }
  // Half side of the root square [m] (grows as points fall outside it).
  float rootHalfExtent() const { return nodes_.empty() ? 0.0f : nodes_[static_cast<std::size_t>(root_)].half; }

 private:
  struct Entry {
    std::uint32_t id;
    Eigen::Vector2f xy;
  };
  struct Node {
    Eigen::Vector2f centre = Eigen::Vector2f::Zero();
    float half = 0.0f;
    std::int32_t child[4] = {-1, -1, -1, -1};  // all -1 for a leaf
    std::vector<Entry> entries;
    bool leaf() const { return child[0] < 0; }
  };
  static int quadrant(const Node& n, const Eigen::Vector2f& p) {
    return (p.x() >= n.centre.x() ? 1 : 0) | (p.y() >= n.centre.y() ? 2 : 0);
  }
  // Squares are half-open, [c - h, c + h), matching quadrant().
  static bool contains(const Eigen::Vector2f& c, float h, const Eigen::Vector2f& p) {
    return p.x() >= c.x() - h && p.x() < c.x() + h && p.y() >= c.y() - h && p.y() < c.y() + h;
  }
  std::int32_t newNode(const Eigen::Vector2f& centre, float half);
  void growToContain(const Eigen::Vector2f& p);
  void split(std::int32_t node, int depth);

  int leaf_capacity_;
  int max_depth_;
  float initial_half_;
  std::vector<Node> nodes_;
  std::vector<std::int32_t> free_;
  std::int32_t root_ = -1;
  std::size_t size_ = 0;
};

template <typename Fn>
void ViewQuadTree::query(const Eigen::Vector2f& centre, float radius_m, Fn&& fn) const {
  if (root_ < 0 || size_ == 0) return;
  const float r2 = radius_m * radius_m;
  // Depth is at most max_depth (<= 40) plus the root's growth steps, so the
  // DFS stack (3 siblings per level) stays far below its size.
  std::int32_t stack[512];
  int top = 0;
  stack[top++] = root_;
  while (top > 0) {
    const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
    // Distance from the circle centre to the node's square.
    const float dx = std::max(0.0f, std::abs(centre.x() - n.centre.x()) - n.half);
    const float dy = std::max(0.0f, std::abs(centre.y() - n.centre.y()) - n.half);
    if (dx * dx + dy * dy > r2) continue;
    if (n.leaf()) {
      for (const Entry& e : n.entries) {
        if ((e.xy - centre).squaredNorm() <= r2) fn(e.id, e.xy);
      }
    } else {
      for (std::int32_t c : n.child) stack[top++] = c;
    }
  }
}

// One stored view: where its footline centre lies on the ground, how far
// the camera was, when, and its features (bytes, see ViewMemory).
struct StoredView {
  Eigen::Vector2f xy_odom = Eigen::Vector2f::Zero();
  float range_m = 0.0f;
  std::uint32_t frame = 0;
  std::int8_t label = -1;  // last label propagated to it: -1 none, 0 traversable, 1 obstacle
};

class ViewMemory {
 public:
  // Features are quantised linearly from [value_min, value_max] to 0..255.
  ViewMemory(int feature_dim, int max_views, float value_min, float value_max, int leaf_capacity = 16);

  // Stores a view; when full, the oldest is dropped first. Returns its slot.
  std::uint32_t add(const Eigen::Vector2f& xy_odom, float range_m, std::uint32_t frame, const float* features);
  // Calls fn(slot, view) for every stored view within radius_m of xy.
  template <typename Fn>
  void query(const Eigen::Vector2f& xy_odom, float radius_m, Fn&& fn) {
    tree_.query(xy_odom, radius_m, [&](std::uint32_t slot, const Eigen::Vector2f&) { fn(slot, views_[slot]); });
  }
  StoredView& view(std::uint32_t slot) { return views_[slot]; }
  // Dequantised features of a slot into out[0..dim).
  void features(std::uint32_t slot, float* out) const;
  void clear();

  std::size_t size() const { return count_; }
  std::size_t capacity() const { return views_.size(); }
  std::uint64_t dropped() const { return dropped_; }
  int featureDim() const { return dim_; }
  const ViewQuadTree& tree() const { return tree_; }

 private:
  int dim_;
  float lo_, scale_, inv_scale_;
  std::vector<StoredView> views_;
  std::vector<std::uint8_t> bytes_;
  std::size_t next_ = 0;   // slot the next view goes to (the oldest when full)
  std::size_t count_ = 0;
  std::uint64_t dropped_ = 0;
  ViewQuadTree tree_;
};

}  // namespace farsight::appearance::pyramid

#include "services/map/core/global_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <octomap/OcTree.h>

namespace farsight::map {
namespace detail {

// One bit per voxel in 8x8x8 blocks found through an open-addressing hash
// table: dedups the voxels a frame touches at a few ns per ray step, with
// memory following the frame's extent (a dense box would follow its bounding
// box, OctoMap's KeySet costs a node allocation per voxel).
class VoxelMarks {
 public:
  VoxelMarks() { slots_.resize(kInitialSlots); }

  void reset() {
    if (used_ > 0) {
      for (Slot& s : slots_) s.key = kEmpty;
      used_ = 0;
    }
    cached_key_ = kEmpty;
    cached_bits_ = nullptr;
  }

  // Marks the voxel; true if it was not marked before.
  bool mark(const octomap::OcTreeKey& k) {
    const std::uint64_t block = (static_cast<std::uint64_t>(k[0] >> 3) << 26) |
                                (static_cast<std::uint64_t>(k[1] >> 3) << 13) | static_cast<std::uint64_t>(k[2] >> 3);
    if (block != cached_key_) {
      cached_bits_ = findOrInsert(block);
      cached_key_ = block;
    }
    const unsigned bit = ((k[2] & 7u) << 6) | ((k[1] & 7u) << 3) | (k[0] & 7u);
    std::uint64_t& word = cached_bits_[bit >> 6];
    const std::uint64_t m = std::uint64_t{1} << (bit & 63u);
    if ((word & m) != 0) return false;
    word |= m;
    return true;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::size_t kInitialSlots = 1024;
  struct Slot {
    std::uint64_t key = kEmpty;
    std::array<std::uint64_t, 8> bits{};
  };

  std::uint64_t* findOrInsert(std::uint64_t key) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash(key) & mask;; i = (i + 1) & mask) {
      Slot& s = slots_[i];
      if (s.key == key) return s.bits.data();
      if (s.key == kEmpty) {
        s.key = key;
        s.bits.fill(0);
        ++used_;
        return s.bits.data();
      }
    }
  }

  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.key == kEmpty) continue;
      std::size_t i = hash(s.key) & mask;
      while (slots_[i].key != kEmpty) i = (i + 1) & mask;
      slots_[i] = s;
    }
    cached_key_ = kEmpty;  // pointers into the old table are gone
    cached_bits_ = nullptr;
  }

  static std::size_t hash(std::uint64_t key) { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20); }

  std::vector<Slot> slots_;
  std::size_t used_ = 0;
  std::uint64_t cached_key_ = kEmpty;
  std::uint64_t* cached_bits_ = nullptr;
};

namespace {

// 16 bits spread to every third bit of 48.
std::uint64_t spreadBits3(std::uint32_t v) {
  std::uint64_t x = v & 0xffffu;
  x = (x | (x << 32)) & 0x001f00000000ffffull;
  x = (x | (x << 16)) & 0x001f0000ff0000ffull;
  x = (x | (x << 8)) & 0x100f00f00f00f00full;
  x = (x | (x << 4)) & 0x10c30c30c30c30c3ull;
  x = (x | (x << 2)) & 0x1249249249249249ull;
  return x;
}

// Morton code in OctoMap's child order: at every level the child index is
// x bit + 2 * y bit + 4 * z bit (OcTreeBaseImpl computeChildIdx), so
// ascending codes visit the tree depth first in child order.
std::uint64_t mortonCode(const octomap::OcTreeKey& k) {
  return spreadBits3(k[0]) | (spreadBits3(k[1]) << 1) | (spreadBits3(k[2]) << 2);
}

constexpr std::uint64_t kOccupiedBit = std::uint64_t{1} << 63;
constexpr std::uint64_t kCodeMask = (std::uint64_t{1} << 48) - 1;

// LSD radix sort on the 48 code bits, 8 per pass; passes whose digit is the
// same for every code (the tree's top levels, mostly) are skipped.
void radixSortCodes(std::vector<std::uint64_t>& codes, std::vector<std::uint64_t>& buffer) {
  buffer.resize(codes.size());
  for (unsigned shift = 0; shift < 48; shift += 8) {
    std::array<std::size_t, 257> count{};
    for (std::uint64_t c : codes) ++count[((c >> shift) & 0xffu) + 1];
    if (std::any_of(count.begin() + 1, count.end(), [&](std::size_t n) { return n == codes.size(); })) continue;
    for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
    for (std::uint64_t c : codes) buffer[count[(c >> shift) & 0xffu]++] = c;
    codes.swap(buffer);
  }
}

}  // namespace

// 3-D DDA (Amanatides & Woo) with OcTreeBaseImpl::computeRayKeys' steps
// and stopping rules, so the voxels match it exactly: visit(x, y, z) for
// every voxel from the origin's up to, not including, the end's. Scalar
// state instead of computeRayKeys' per-axis arrays keeps the loop in
// registers. Returns the number of voxels visited.
template <typename Visit>
std::size_t castRay(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::OcTreeKey& key_origin,
                    const octomap::point3d& end, const octomap::OcTreeKey& key_end, double voxel_m, Visit&& visit) {
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  constexpr double kNever = std::numeric_limits<double>::max();
  int step[3];
  double t_max[3], t_delta[3];
  for (unsigned i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0f ? 1 : (direction(i) < 0.0f ? -1 : 0);
    if (step[i] != 0) {
      double border = tree.keyToCoord(key_origin[i]);
      border += static_cast<float>(step[i] * voxel_m * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = voxel_m / std::fabs(direction(i));
    } else {
      t_max[i] = kNever;
      t_delta[i] = kNever;
    }
  }
  int x = key_origin[0], y = key_origin[1], z = key_origin[2];
  const int ex = key_end[0], ey = key_end[1], ez = key_end[2];
  const int sx = step[0], sy = step[1], sz = step[2];
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const double dx = t_delta[0], dy = t_delta[1], dz = t_delta[2];
  visit(x, y, z);
  std::size_t visited = 1;
  for (;;) {
    if (tx < ty) {
      if (tx < tz) {
        x += sx;
        tx += dx;
      } else {
        z += sz;
        tz += dz;
      }
    } else if (ty < tz) {
      y += sy;
      ty += dy;
    } else {
      z += sz;
      tz += dz;
    }
    if (x == ex && y == ey && z == ez) break;
    // Discretisation can step past the end voxel; stop at the ray's length.
    const double t_next = tx < ty ? (tx < tz ? tx : tz) : (ty < tz ? ty : tz);
    if (t_next > length) break;
    visit(x, y, z);
    ++visited;
  }
  return visited;
}

// OcTree with one extra operation: apply a sorted batch of updates in a
// single descent. Its tree type stays "OcTree", so .bt files are plain.
class BatchOcTree : public octomap::OcTree {
 public:
  explicit BatchOcTree(double voxel_m) : octomap::OcTree(voxel_m) {}

  // codes: ascending Morton codes (kCodeMask bits), each at most once,
  // kOccupiedBit set for a hit. Same result as updateNode(key, hit) per code
  // with lazy_eval = false: clamped log-odds, inner nodes = max of children,
  // nodes with eight equal leaf children pruned.
  void applySorted(const std::uint64_t* begin, const std::uint64_t* end) {
    if (begin == end) return;
    bool created_root = false;
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      size_changed = true;
      created_root = true;
    }
    updateRange(root, created_root, begin, end, 0);
  }

 private:
  void updateRange(octomap::OcTreeNode* node, bool just_created, const std::uint64_t* begin,
                   const std::uint64_t* end, unsigned depth) {
    if (depth == tree_depth) {
      // Unique codes: one update per leaf.
      updateNodeLogOdds(node, (*begin & kOccupiedBit) != 0 ? prob_hit_log : prob_miss_log);
      return;
    }
    if (!just_created && !nodeHasChildren(node)) {
      // A pruned leaf. updateNode() leaves it alone when it is already clamped
      // in the direction of the update; otherwise it is expanded.
      const bool all_hits = std::all_of(begin, end, [](std::uint64_t c) { return (c & kOccupiedBit) != 0; });
      const bool all_misses = std::none_of(begin, end, [](std::uint64_t c) { return (c & kOccupiedBit) != 0; });
      if ((all_hits && node->getLogOdds() >= clamping_thres_max) ||
          (all_misses && node->getLogOdds() <= clamping_thres_min)) {
        return;
      }
      expandNode(node);
    }
    const unsigned shift = 3 * (tree_depth - 1 - depth);
    for (const std::uint64_t* it = begin; it != end;) {
      const unsigned pos = static_cast<unsigned>((*it >> shift) & 7u);
      const std::uint64_t* run_end = it + 1;
      while (run_end != end && static_cast<unsigned>((*run_end >> shift) & 7u) == pos) ++run_end;
      bool created = false;
      if (!nodeChildExists(node, pos)) {
        createNodeChild(node, pos);
        created = true;
      }
      updateRange(getNodeChild(node, pos), created, it, run_end, depth + 1);
      it = run_end;
    }
    if (!pruneNode(node)) node->updateOccupancyChildren();
  }
};

}  // namespace detail

using detail::BatchOcTree;
using detail::VoxelMarks;

Status GlobalMapConfig::validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) return makeError("octree.resolution_m: must be > 0");
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m)) return makeError("octree.max_range_m: must be > 0");
  if (!(prob_hit > 0.5 && prob_hit < 1.0)) return makeError("octree.prob_hit: must be within (0.5, 1)");
  if (!(prob_miss > 0.0 && prob_miss < 0.5)) return makeError("octree.prob_miss: must be within (0, 0.5)");
  if (!(clamp_min > 0.0 && clamp_min < 0.5)) return makeError("octree.clamp_min: must be within (0, 0.5)");
  if (!(clamp_max > 0.5 && clamp_max < 1.0)) return makeError("octree.clamp_max: must be within (0.5, 1)");
  return okStatus();
}

namespace {

std::unique_ptr<BatchOcTree> makeTree(const GlobalMapConfig& c) {
  auto tree = std::make_unique<BatchOcTree>(c.resolution_m);
  tree->setProbHit(c.prob_hit);
  tree->setProbMiss(c.prob_miss);
  tree->setClampingThresMin(c.clamp_min);
  tree->setClampingThresMax(c.clamp_max);
  return tree;
}

}  // namespace

GlobalMap::GlobalMap(const GlobalMapConfig& config, std::unique_ptr<BatchOcTree> tree)
    : config_(config),
      tree_(std::move(tree)),
      marks_(std::make_unique<VoxelMarks>()),
      far_targets_(std::make_unique<VoxelMarks>()) {}

GlobalMap::GlobalMap(GlobalMap&&) noexcept = default;
GlobalMap& GlobalMap::operator=(GlobalMap&&) noexcept = default;
GlobalMap::~GlobalMap() = default;

Result<GlobalMap> GlobalMap::create(const GlobalMapConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  return GlobalMap(config, makeTree(config));
}

Result<InsertStats> GlobalMap::insertCloud(std::span<const Eigen::Vector3f> points_map,
                                           const Eigen::Vector3f& sensor_origin_map) {
  InsertStats stats;
  stats.points_in = points_map.size();
  if (!sensor_origin_map.allFinite()) return makeError("global map: sensor origin is not finite");
  const octomap::point3d origin(sensor_origin_map.x(), sensor_origin_map.y(), sensor_origin_map.z());
  octomap::OcTreeKey key_origin;
  if (!tree_->coordToKeyChecked(origin, key_origin)) return makeError("global map: sensor origin outside the map's extent");

  marks_->reset();
  far_targets_->reset();
  updates_.clear();
  targets_.clear();
  const float max_range = static_cast<float>(config_.max_range_m);

  // Endpoints first, so that a voxel holding an endpoint is never also
  // updated as free (computeUpdate: "prefer occupied cells over free ones").
  for (const Eigen::Vector3f& p : points_map) {
    if (!p.allFinite()) {
      ++stats.points_skipped;
      continue;
    }
    // Octomath arithmetic, as computeUpdate, so clipped rays end in the same voxel.
    const octomap::point3d point(p.x(), p.y(), p.z());
    if ((point - origin).norm() > config_.max_range_m) {
      const octomap::point3d end = origin + (point - origin).normalized() * max_range;
      octomap::OcTreeKey k;
      if (!tree_->coordToKeyChecked(end, k)) {
        ++stats.points_skipped;
        continue;
      }
      ++stats.max_range_rays;
      // One ray per voxel the clipped rays end in.
      if (config_.ray_cast_free_space && far_targets_->mark(k)) targets_.emplace_back(end.x(), end.y(), end.z());
      continue;
    }
    octomap::OcTreeKey k;
    if (!tree_->coordToKeyChecked(point, k)) {
      ++stats.points_skipped;
      continue;
    }
    if (marks_->mark(k)) {
      updates_.push_back(detail::mortonCode(k) | detail::kOccupiedBit);
      targets_.push_back(p);
    }
  }
  stats.occupied_voxels = updates_.size();

  if (config_.ray_cast_free_space) {
    const double voxel_m = tree_->getResolution();
    for (const Eigen::Vector3f& t : targets_) {
      const octomap::point3d end(t.x(), t.y(), t.z());
      const octomap::OcTreeKey key_end = tree_->coordToKey(end);
      if (key_end == key_origin) continue;
      stats.ray_steps += detail::castRay(*tree_, origin, key_origin, end, key_end, voxel_m, [&](int x, int y, int z) {
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                   static_cast<octomap::key_type>(z));
        if (marks_->mark(k)) updates_.push_back(detail::mortonCode(k));
      });
    }
  }
  stats.free_voxels = updates_.size() - stats.occupied_voxels;

  // Sort on the code only; the hit flag rides along in bit 63.
  detail::radixSortCodes(updates_, sort_buffer_);
  tree_->applySorted(updates_.data(), updates_.data() + updates_.size());
  return stats;
}

Occupancy GlobalMap::occupancyAt(const Eigen::Vector3d& p_map) const {
  if (!p_map.allFinite()) return Occupancy::kUnknown;
  octomap::OcTreeKey k;
  if (!tree_->coordToKeyChecked(octomap::point3d(static_cast<float>(p_map.x()), static_cast<float>(p_map.y()),
                                                 static_cast<float>(p_map.z())),
                                k)) {
    return Occupancy::kUnknown;
  }
  const octomap::OcTreeNode* node = tree_->search(k);
  if (node == nullptr) return Occupancy::kUnknown;
  return tree_->isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

std::size_t GlobalMap::leafCount() const { return tree_->getNumLeafNodes(); }
std::size_t GlobalMap::nodeCount() const { return tree_->size(); }
std::size_t GlobalMap::memoryBytes() const { return tree_->memoryUsage(); }
void GlobalMap::clear() { tree_->clear(); }
const octomap::OcTree& GlobalMap::octree() const { return *tree_; }

std::string GlobalMap::toBtBytes() const {
  std::ostringstream out(std::ios::binary);
  tree_->writeBinaryConst(out);
  return std::move(out).str();
}

Status GlobalMap::writeBt(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return makeError("global map: cannot open " + path + " for writing");
  if (!tree_->writeBinaryConst(out) || !out.flush()) return makeError("global map: writing " + path + " failed");
  return okStatus();
}

Result<GlobalMap> GlobalMap::fromBtBytes(std::string_view bytes, const GlobalMapConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  auto tree = makeTree(config);
  std::istringstream in(std::string(bytes), std::ios::binary);
  if (!tree->readBinary(in)) return makeError("global map: not a readable OctoMap OcTree binary (.bt) stream");
  // readBinary() stops early without complaint on a short stream; the data
  // must end exactly where the tree does.
  if (in.peek() != std::char_traits<char>::eof()) return makeError("global map: trailing bytes after the .bt tree");
  GlobalMapConfig c = config;
  c.resolution_m = tree->getResolution();
  return GlobalMap(c, std::move(tree));
}

Result<GlobalMap> GlobalMap::readBt(const std::string& path, const GlobalMapConfig& config) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError("global map: cannot open " + path);
  std::ostringstream content;
  content << in.rdbuf();
  auto map = fromBtBytes(content.str(), config);
  if (!map) return makeError(path + ": " + map.error().message);
  return map;
}

std::vector<std::int8_t> GlobalMap::binaryMessageData() const {
  std::ostringstream out(std::ios::binary);
  tree_->writeBinaryData(out);
  const std::string s = std::move(out).str();
  std::vector<std::int8_t> data(s.size());
  std::transform(s.begin(), s.end(), data.begin(), [](char c) { return static_cast<std::int8_t>(c); });
  return data;
}

}  // namespace farsight::map

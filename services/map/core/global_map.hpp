#pragma once
// GlobalMap: the robot's 3-D occupancy map in the `map` frame, an
// octomap::OcTree behind a small interface (STYLE.md §3: OctoMap types stay
// behind this class and out of the IDL).
//
// insertCloud() approximates OcTree::insertPointCloud(cloud, origin,
// max_range) (measured agreement in docs/results.md, "Map"), faster:
//   - one ray per endpoint voxel, to the first point that fell in it (rays
//     clipped at max_range_m: one per voxel they end in), so a cloud with at
//     most one point per voxel gives exactly insertPointCloud's tree;
//   - the voxels a frame touches are deduplicated in a block bitmap instead
//     of OctoMap's std::unordered_set KeySet, and each is updated once,
//     occupied winning over free within a frame (as computeUpdate);
//   - the updates are sorted in the tree's Morton order and applied in one
//     descent that shares path prefixes, refreshing and pruning only the
//     inner nodes it touched (the tree OctoMap's per-key updateNode gives).
// Rays longer than max_range_m mark free space up to max_range_m and no
// occupied endpoint, as insertPointCloud does.
//
// Not thread safe: one writer, no concurrent readers during insertCloud().

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"

namespace octomap {
class OcTree;
}

namespace farsight::map {

struct GlobalMapConfig {
  double resolution_m = 0.1;  // leaf voxel edge [m]
  // Rays longer than this [m] carve free space up to it and mark no endpoint.
  double max_range_m = 12.0;
  bool ray_cast_free_space = true;  // false: endpoints only
  // OctoMap's sensor model (its defaults): hit / miss probabilities and the
  // clamping bounds that keep the map updatable.
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.1192;
  double clamp_max = 0.971;

  Status validate() const;  // errors name the field: "octree.max_range_m: must be > 0"
};

struct InsertStats {
  std::size_t points_in = 0;        // points given
  std::size_t points_skipped = 0;   // non-finite or outside the octree's extent
  std::size_t max_range_rays = 0;   // beyond max_range_m: free space only
  std::size_t occupied_voxels = 0;  // distinct endpoint voxels updated as occupied
  std::size_t free_voxels = 0;      // distinct voxels updated as free
  std::size_t ray_steps = 0;        // voxels visited by all rays (work measure)
};

enum class Occupancy : std::uint8_t { kUnknown, kFree, kOccupied };

namespace detail {
class BatchOcTree;
class VoxelMarks;
}  // namespace detail

class GlobalMap {
 public:
  static Result<GlobalMap> create(const GlobalMapConfig& config = {});
  GlobalMap(GlobalMap&&) noexcept;
  GlobalMap& operator=(GlobalMap&&) noexcept;
  ~GlobalMap();

  // Inserts one cloud seen from sensor_origin_map (both in `map` [m]).
  // Non-finite points and points outside the octree's extent (about +-3.2 km
  // at 0.1 m) are skipped and counted. Errors: a non-finite origin or one
  // outside the extent (the map is unchanged).
  Result<InsertStats> insertCloud(std::span<const Eigen::Vector3f> points_map, const Eigen::Vector3f& sensor_origin_map);

  // Maximum-likelihood state of the voxel holding p_map.
  Occupancy occupancyAt(const Eigen::Vector3d& p_map) const;

  double resolution() const { return config_.resolution_m; }
  const GlobalMapConfig& config() const { return config_; }
  std::size_t leafCount() const;    // leaves, pruned ones counted once
  std::size_t nodeCount() const;    // all nodes
  std::size_t memoryBytes() const;  // OctoMap's estimate of the tree's heap use
  void clear();

  // The OctoMap binary (.bt) file: maximum-likelihood occupancy, readable by
  // octomap-tools and octovis. Errors: the file cannot be written.
  Status writeBt(const std::string& path) const;
  std::string toBtBytes() const;
  // A map from .bt content; its resolution replaces config.resolution_m.
  // Errors: not an OctoMap OcTree binary stream, or truncated.
  static Result<GlobalMap> fromBtBytes(std::string_view bytes, const GlobalMapConfig& config = {});
  static Result<GlobalMap> readBt(const std::string& path, const GlobalMapConfig& config = {});

  // octomap_msgs/Octomap payload for binary = true, id = "OcTree" (what
  // octomap_msgs::binaryMapToMsg puts in `data`).
  std::vector<std::int8_t> binaryMessageData() const;

  // The tree itself, for tools and tests (comparison, conversion); services
  // use the methods above.
  const octomap::OcTree& octree() const;

 private:
  GlobalMap(const GlobalMapConfig& config, std::unique_ptr<detail::BatchOcTree> tree);

  GlobalMapConfig config_;
  std::unique_ptr<detail::BatchOcTree> tree_;
  // Per-frame scratch, kept to avoid reallocating.
  std::unique_ptr<detail::VoxelMarks> marks_;
  std::unique_ptr<detail::VoxelMarks> far_targets_;
  std::vector<std::uint64_t> updates_;
  std::vector<std::uint64_t> sort_buffer_;
  std::vector<Eigen::Vector3f> targets_;
};

}  // namespace farsight::map

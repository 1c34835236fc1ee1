#pragma once
// SnapshotStore: periodic snapshots of the map and their restore on start.
//
// A snapshot with sequence N is two files in the store's directory:
//   snapshot-<N>.bt   the GlobalMap as a plain OctoMap .bt (maximum
//                     likelihood: restored voxels are clamped occupied/free)
//   snapshot-<N>.pb   a framed record: magic "FSMAPSNP", format version
//                     (u32), CRC-32 of the payload (u32), payload length
//                     (u64), all little-endian, then the payload: the
//                     proto::MapSnapshot (cost layers, metadata, and the
//                     .bt's size and CRC-32).
// Each file is written to a temporary name, fsync'ed and renamed, the .bt
// first, so the .pb commits the snapshot: a crash leaves either the old set
// or the complete new one. Restore takes the newest snapshot that passes
// every check (framing, version, checksums, parse, resolution) and reports
// every newer one it skipped and why; a bad snapshot is never loaded.
// The newest `keep` snapshots are kept; older ones are deleted after each
// write.
//
// Not thread safe.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/files/atomic_file.hpp"
#include "services/map/core/global_map.hpp"
#include "services/map/core/layered_map.hpp"

namespace farsight::map {

inline constexpr std::uint32_t kSnapshotFormatVersion = 1;

struct SnapshotConfig {
  std::string directory = "map_snapshots";
  double interval_s = 30.0;  // due() after this much map time since the last write
  int keep = 3;              // newest snapshots kept (>= 1)

  Status validate() const;  // "snapshots.interval_s: must be > 0"
};

struct SnapshotInfo {
  std::uint64_t sequence = 0;
  double stamp_s = 0.0;       // map time it was taken at
  std::string metadata_path;  // the .pb
  std::string octree_path;    // the .bt
};

struct SkippedSnapshot {
  std::string path;
  std::string reason;  // "checksum mismatch", "format version 7, expected 1", ...
};

struct RestoreReport {
  std::optional<SnapshotInfo> restored;  // none: no valid snapshot
  std::vector<SkippedSnapshot> skipped;  // newer than the restored one, or all when none
  // One line for the log: what was restored from where, and what was skipped.
  std::string describe() const;
};

struct RestoredMap {
  LayeredMap layers;
  GlobalMap octree;
  SnapshotInfo info;
};

class SnapshotStore {
 public:
  // Creates the directory if needed; later writes continue after the highest
  // sequence found there (valid or not). Errors: invalid config, the
  // directory cannot be created or listed.
  static Result<SnapshotStore> open(const SnapshotConfig& config);

  // True when nothing was written yet by this store or interval_s has passed
  // since the last write (map time).
  bool due(double now_s) const;
  // Writes the next snapshot and prunes old ones. Errors: I/O failures (the
  // previous snapshots stay intact).
  Result<SnapshotInfo> write(const LayeredMap& layers, const GlobalMap& octree, double stamp_s);

  // The newest valid snapshot, built with these configs (resolution of the
  // cost grid must match; the octree takes the file's resolution).
  struct Restore {
    RestoreReport report;
    std::optional<RestoredMap> map;
  };
  Restore restoreNewest(const LayeredMapConfig& layers_config, const GlobalMapConfig& octree_config) const;

  // One snapshot by its .pb path, with every check restore applies.
  static Result<RestoredMap> load(const std::string& metadata_path, const LayeredMapConfig& layers_config,
                                  const GlobalMapConfig& octree_config);

  // Metadata (.pb) paths present, newest first.
  std::vector<std::string> list() const;
  const SnapshotConfig& config() const { return config_; }

 private:
  explicit SnapshotStore(const SnapshotConfig& config) : config_(config) {}

  SnapshotConfig config_;
  std::uint64_t next_sequence_ = 1;
  std::optional<double> last_write_s_;
};

// CRC-32 (zlib's) of a byte string.
std::uint32_t crc32Of(std::string_view bytes);

// Snapshots and exports are written with files::writeFileAtomic.
using files::writeFileAtomic;

}  // namespace farsight::map

#include "services/map/core/snapshot_store.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "common/core/version.hpp"
#include "services/map/core/proto/map_snapshot.pb.h"

namespace farsight::map {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'F', 'S', 'M', 'A', 'P', 'S', 'N', 'P'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8;

void putLe(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
std::uint64_t getLe(std::string_view in, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + static_cast<std::size_t>(i)])) << (8 * i);
  return v;
}

Result<std::string> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError("cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return makeError("read error");
  return std::move(s).str();
}

// "snapshot-000000000042.pb" -> 42; nullopt for other names.
std::optional<std::uint64_t> sequenceOf(const fs::path& p, const std::string& ext) {
  const std::string name = p.filename().string();
  const std::string prefix = "snapshot-";
  if (name.size() <= prefix.size() + ext.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - ext.size(), ext.size(), ext) != 0) {
    return std::nullopt;
  }
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - ext.size());
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return std::stoull(digits);
}

std::string fileName(std::uint64_t sequence, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "snapshot-%012llu%s", static_cast<unsigned long long>(sequence), ext);
  return buf;
}

// The framed record's payload, checked: header, version, length, checksum.
Result<std::string> unframe(std::string_view file) {
  if (file.size() < kHeaderBytes) return makeError("truncated: " + std::to_string(file.size()) + " bytes, no complete header");
  if (std::memcmp(file.data(), kMagic, sizeof(kMagic)) != 0) return makeError("not a FarSight map snapshot (bad magic)");
  const auto version = static_cast<std::uint32_t>(getLe(file, 8, 4));
  if (version != kSnapshotFormatVersion) {
    return makeError("format version " + std::to_string(version) + ", expected " + std::to_string(kSnapshotFormatVersion));
  }
  const auto crc = static_cast<std::uint32_t>(getLe(file, 12, 4));
  const std::uint64_t length = getLe(file, 16, 8);
  if (length != file.size() - kHeaderBytes) {
    return makeError("truncated or padded: payload of " + std::to_string(file.size() - kHeaderBytes) + " bytes, header says " +
                     std::to_string(length));
  }
  const std::string_view payload = file.substr(kHeaderBytes);
  if (crc32Of(payload) != crc) return makeError("checksum mismatch");
  return std::string(payload);
}

}  // namespace

std::uint32_t crc32Of(std::string_view bytes) {
  uLong crc = crc32_z(0L, Z_NULL, 0);
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size());
  return static_cast<std::uint32_t>(crc);
}

Status SnapshotConfig::validate() const {
  if (directory.empty()) return makeError("snapshots.directory: must not be empty");
  if (!(interval_s > 0.0) || !std::isfinite(interval_s)) return makeError("snapshots.interval_s: must be > 0");
  if (keep < 1) return makeError("snapshots.keep: must be >= 1");
  return okStatus();
}

std::string RestoreReport::describe() const {
  std::ostringstream s;
  if (restored) {
    s << "restored map snapshot " << restored->sequence << " (t=" << restored->stamp_s << " s) from "
      << restored->metadata_path;
  } else {
    s << "no valid map snapshot to restore";
  }
  if (!skipped.empty()) {
    s << "; skipped " << skipped.size() << ":";
    for (const auto& k : skipped) s << " " << k.path << " (" << k.reason << ")";
  }
  return s.str();
}

Result<SnapshotStore> SnapshotStore::open(const SnapshotConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  std::error_code ec;
  fs::create_directories(config.directory, ec);
  if (ec) return makeError("snapshots.directory: cannot create " + config.directory + ": " + ec.message());
  SnapshotStore store(config);
  for (const auto& entry : fs::directory_iterator(config.directory, ec)) {
    for (const char* ext : {".pb", ".bt"}) {
      if (auto seq = sequenceOf(entry.path(), ext)) store.next_sequence_ = std::max(store.next_sequence_, *seq + 1);
    }
  }
  if (ec) return makeError("snapshots.directory: cannot list " + config.directory + ": " + ec.message());
  return store;
}

bool SnapshotStore::due(double now_s) const { return !last_write_s_ || now_s - *last_write_s_ >= config_.interval_s; }

std::vector<std::string> SnapshotStore::list() const {
  std::vector<std::pair<std::uint64_t, std::string>> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(config_.directory, ec)) {
    if (auto seq = sequenceOf(entry.path(), ".pb")) found.emplace_back(*seq, entry.path().string());
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> out;
  out.reserve(found.size());
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

Result<SnapshotInfo> SnapshotStore::write(const LayeredMap& layers, const GlobalMap& octree, double stamp_s) {
  const std::uint64_t sequence = next_sequence_;
  const fs::path dir(config_.directory);
  SnapshotInfo info;
  info.sequence = sequence;
  info.stamp_s = stamp_s;
  info.octree_path = (dir / fileName(sequence, ".bt")).string();
  info.metadata_path = (dir / fileName(sequence, ".pb")).string();

  const std::string bt = octree.toBtBytes();
  if (auto st = writeFileAtomic(info.octree_path, bt); !st) return st.error();

  proto::MapSnapshot snapshot;
  layers.writeSnapshot(snapshot);
  snapshot.set_format_version(kSnapshotFormatVersion);
  snapshot.set_sequence(sequence);
  snapshot.set_stamp_s(stamp_s);
  snapshot.set_octree_file(fileName(sequence, ".bt"));
  snapshot.set_octree_bytes(bt.size());
  snapshot.set_octree_crc32(crc32Of(bt));
  snapshot.set_octree_resolution_m(octree.resolution());
  snapshot.set_created_by(std::string("farsight ") + kGitDescribe);
  std::string payload;
  if (!snapshot.SerializeToString(&payload)) return makeError("map snapshot: cannot serialise the metadata");
  std::string record(kMagic, sizeof(kMagic));
  putLe(record, kSnapshotFormatVersion, 4);
  putLe(record, crc32Of(payload), 4);
  putLe(record, payload.size(), 8);
  record += payload;
  if (auto st = writeFileAtomic(info.metadata_path, record); !st) return st.error();
  next_sequence_ = sequence + 1;
  last_write_s_ = stamp_s;

  // Prune: keep the newest `keep` sequences (the one just written among them).
  std::vector<std::uint64_t> sequences;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(config_.directory, ec)) {
    for (const char* ext : {".pb", ".bt"}) {
      if (auto seq = sequenceOf(entry.path(), ext)) sequences.push_back(*seq);
    }
  }
  std::sort(sequences.begin(), sequences.end(), std::greater<>());
  sequences.erase(std::unique(sequences.begin(), sequences.end()), sequences.end());
  for (std::size_t i = static_cast<std::size_t>(config_.keep); i < sequences.size(); ++i) {
    fs::remove(dir / fileName(sequences[i], ".pb"), ec);
    fs::remove(dir / fileName(sequences[i], ".bt"), ec);
  }
  return info;
}

Result<RestoredMap> SnapshotStore::load(const std::string& metadata_path, const LayeredMapConfig& layers_config,
                                        const GlobalMapConfig& octree_config) {
  auto file = readFile(metadata_path);
  if (!file) return file.error();
  auto payload = unframe(*file);
  if (!payload) return payload.error();
  proto::MapSnapshot snapshot;
  if (!snapshot.ParseFromString(*payload)) return makeError("metadata does not parse");
  if (snapshot.format_version() != kSnapshotFormatVersion) {
    return makeError("metadata format version " + std::to_string(snapshot.format_version()));
  }
  const fs::path bt_path = fs::path(metadata_path).parent_path() / snapshot.octree_file();
  if (snapshot.octree_file().empty() || snapshot.octree_file().find('/') != std::string::npos) {
    return makeError("bad octree file name '" + snapshot.octree_file() + "'");
  }
  auto bt = readFile(bt_path.string());
  if (!bt) return makeError("octree " + bt_path.string() + ": " + bt.error().message);
  if (bt->size() != snapshot.octree_bytes()) {
    return makeError("octree " + bt_path.string() + ": " + std::to_string(bt->size()) + " bytes, expected " +
                     std::to_string(snapshot.octree_bytes()));
  }
  if (crc32Of(*bt) != snapshot.octree_crc32()) return makeError("octree " + bt_path.string() + ": checksum mismatch");
  auto octree = GlobalMap::fromBtBytes(*bt, octree_config);
  if (!octree) return octree.error();
  auto layers = LayeredMap::fromSnapshot(snapshot, layers_config);
  if (!layers) return layers.error();
  SnapshotInfo info;
  info.sequence = snapshot.sequence();
  info.stamp_s = snapshot.stamp_s();
  info.metadata_path = metadata_path;
  info.octree_path = bt_path.string();
  return RestoredMap{std::move(*layers), std::move(*octree), info};
}

SnapshotStore::Restore SnapshotStore::restoreNewest(const LayeredMapConfig& layers_config,
                                                    const GlobalMapConfig& octree_config) const {
  Restore out;
  for (const std::string& path : list()) {
    auto loaded = load(path, layers_config, octree_config);
    if (!loaded) {
      out.report.skipped.push_back({path, loaded.error().message});
      continue;
    }
    out.report.restored = loaded->info;
    out.map.emplace(std::move(*loaded));
    break;
  }
  return out;
}

}  // namespace farsight::map

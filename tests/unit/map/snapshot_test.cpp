// SnapshotStore: atomic two-file snapshots, restore of the newest valid
// one, and every kind of corruption reported and skipped, never loaded.

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "services/map/core/octree_compare.hpp"
#include "services/map/core/snapshot_store.hpp"
#include "tests/unit/map/map_test_util.hpp"

namespace farsight::map {
namespace {
namespace fs = std::filesystem;

using test::geometryCell;
using test::uniformPatch;

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return std::move(s).str();
}
void writeAll(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

class SnapshotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratchDir();
    config_.directory = dir_.string();
    config_.keep = 3;
    auto layers = LayeredMap::create({});
    ASSERT_TRUE(layers.ok());
    layers_ = std::make_unique<LayeredMap>(std::move(*layers));
    auto octree = GlobalMap::create({});
    ASSERT_TRUE(octree.ok());
    octree_ = std::make_unique<GlobalMap>(std::move(*octree));
  }
  // Map content that depends on `generation`, so snapshots differ.
  void fill(int generation) {
    ASSERT_TRUE(layers_->addGeometry({1.0 * generation, {geometryCell(generation, 0, 100, 0.5f, 0.2f)}}).ok());
    ASSERT_TRUE(layers_->addAppearance(uniformPatch({-5, 7}, 2, 2, 150, 1.0 * generation)).ok());
    layers_->update(1.0 * generation);
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 20; ++i) pts.emplace_back(1.0f + 0.3f * i, 0.15f * generation, 0.0f);
    ASSERT_TRUE(octree_->insertCloud(pts, Eigen::Vector3f(0.0f, 0.0f, 1.0f)).ok());
  }
  SnapshotStore open() {
    auto store = SnapshotStore::open(config_);
    EXPECT_TRUE(store.ok()) << store.error().message;
    return std::move(*store);
  }

  fs::path dir_;
  SnapshotConfig config_;
  std::unique_ptr<LayeredMap> layers_;
  std::unique_ptr<GlobalMap> octree_;
};

TEST_F(SnapshotTest, WriteThenRestoreGivesTheSameMap) {
  SnapshotStore store = open();
  EXPECT_TRUE(store.due(0.0));
  fill(1);
  auto info = store.write(*layers_, *octree_, 12.5);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->sequence, 1u);
  EXPECT_TRUE(fs::exists(info->metadata_path));
  EXPECT_TRUE(fs::exists(info->octree_path));
  EXPECT_FALSE(store.due(12.5 + config_.interval_s - 1.0));
  EXPECT_TRUE(store.due(12.5 + config_.interval_s));
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_NE(e.path().extension(), ".tmp");

  auto restore = store.restoreNewest({}, {});
  ASSERT_TRUE(restore.report.restored.has_value()) << restore.report.describe();
  ASSERT_TRUE(restore.map.has_value());
  EXPECT_TRUE(restore.report.skipped.empty());
  EXPECT_EQ(restore.report.restored->sequence, 1u);
  EXPECT_DOUBLE_EQ(restore.report.restored->stamp_s, 12.5);
  EXPECT_NE(restore.report.describe().find("restored map snapshot 1"), std::string::npos);
  const LayeredMap& back = restore.map->layers;
  EXPECT_EQ(back.knownBounds(), layers_->knownBounds());
  EXPECT_EQ(back.cell({1, 0}).cost, 100);
  EXPECT_EQ(back.cell({-4, 8}).cost, 150);
  const LeafAgreement a = compareLeaves(octree_->octree(), restore.map->octree.octree());
  EXPECT_EQ(a.occupiedAgreement(), 1.0);
  EXPECT_EQ(a.freeAgreement(), 1.0);
}

TEST_F(SnapshotTest, RestoresTheNewestAndKeepsOnlyTheConfiguredNumber) {
  SnapshotStore store = open();
  for (int g = 1; g <= 5; ++g) {
    fill(g);
    ASSERT_TRUE(store.write(*layers_, *octree_, 10.0 * g).ok());
  }
  const auto listed = store.list();
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_NE(listed[0].find("snapshot-000000000005.pb"), std::string::npos);
  EXPECT_NE(listed[2].find("snapshot-000000000003.pb"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "snapshot-000000000002.bt"));
  auto restore = store.restoreNewest({}, {});
  ASSERT_TRUE(restore.report.restored.has_value());
  EXPECT_EQ(restore.report.restored->sequence, 5u);
  EXPECT_TRUE(restore.map->layers.cell({5, 0}).known);
  // A store opened later continues the sequence.
  SnapshotStore again = open();
  auto next = again.write(*layers_, *octree_, 60.0);
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->sequence, 6u);
}

// Writes snapshots 1 (valid) and 2, corrupts 2 with `corrupt`, and expects
// restore to report 2 with `reason` and load 1.
class CorruptionTest : public SnapshotTest {
 protected:
  void expectSkipped(const std::function<void(const SnapshotInfo&)>& corrupt, const std::string& reason) {
    SnapshotStore store = open();
    fill(1);
    ASSERT_TRUE(store.write(*layers_, *octree_, 1.0).ok());
    fill(2);
    auto second = store.write(*layers_, *octree_, 2.0);
    ASSERT_TRUE(second.ok());
    corrupt(*second);
    auto restore = store.restoreNewest({}, {});
    ASSERT_EQ(restore.report.skipped.size(), 1u) << restore.report.describe();
    EXPECT_EQ(restore.report.skipped[0].path, second->metadata_path);
    EXPECT_NE(restore.report.skipped[0].reason.find(reason), std::string::npos) << restore.report.skipped[0].reason;
    ASSERT_TRUE(restore.report.restored.has_value());
    EXPECT_EQ(restore.report.restored->sequence, 1u);
    EXPECT_NE(restore.report.describe().find("skipped 1"), std::string::npos);
    // The corrupt one was not loaded: generation 2's cell is absent.
    EXPECT_TRUE(restore.map->layers.cell({1, 0}).known);
    EXPECT_FALSE(restore.map->layers.cell({2, 0}).known);
    // Loading it directly fails the same way.
    EXPECT_FALSE(SnapshotStore::load(second->metadata_path, {}, {}).ok());
  }
};

TEST_F(CorruptionTest, TruncatedMetadata) {
  expectSkipped([](const SnapshotInfo& s) { writeAll(s.metadata_path, readAll(s.metadata_path).substr(0, 40)); },
                "truncated");
}

TEST_F(CorruptionTest, TruncatedToLessThanAHeader) {
  expectSkipped([](const SnapshotInfo& s) { writeAll(s.metadata_path, "FSMAP"); }, "truncated");
}

TEST_F(CorruptionTest, GarbledPayloadFailsTheChecksum) {
  expectSkipped(
      [](const SnapshotInfo& s) {
        std::string b = readAll(s.metadata_path);
        b[b.size() / 2] = static_cast<char>(b[b.size() / 2] ^ 0x5a);
        writeAll(s.metadata_path, b);
      },
      "checksum mismatch");
}

TEST_F(CorruptionTest, UnknownFormatVersion) {
  expectSkipped(
      [](const SnapshotInfo& s) {
        std::string b = readAll(s.metadata_path);
        b[8] = 7;  // version field, little-endian u32 after the magic
        writeAll(s.metadata_path, b);
      },
      "format version 7, expected 1");
}

TEST_F(CorruptionTest, NotASnapshotAtAll) {
  expectSkipped([](const SnapshotInfo& s) { writeAll(s.metadata_path, std::string(200, 'x')); }, "bad magic");
}

TEST_F(CorruptionTest, GarbledOctree) {
  expectSkipped(
      [](const SnapshotInfo& s) {
        std::string b = readAll(s.octree_path);
        b[b.size() - 3] = static_cast<char>(b[b.size() - 3] ^ 0x01);
        writeAll(s.octree_path, b);
      },
      "checksum mismatch");
}

TEST_F(CorruptionTest, TruncatedOctree) {
  expectSkipped([](const SnapshotInfo& s) { writeAll(s.octree_path, readAll(s.octree_path).substr(0, 30)); },
                "bytes, expected");
}

TEST_F(CorruptionTest, MissingOctree) {
  expectSkipped([](const SnapshotInfo& s) { fs::remove(s.octree_path); }, "cannot open");
}

TEST_F(SnapshotTest, NothingValidMeansNothingRestored) {
  SnapshotStore store = open();
  auto none = store.restoreNewest({}, {});
  EXPECT_FALSE(none.report.restored.has_value());
  EXPECT_FALSE(none.map.has_value());
  EXPECT_EQ(none.report.describe(), "no valid map snapshot to restore");
  fill(1);
  auto info = store.write(*layers_, *octree_, 1.0);
  ASSERT_TRUE(info.ok());
  writeAll(info->metadata_path, "");
  auto bad = store.restoreNewest({}, {});
  EXPECT_FALSE(bad.map.has_value());
  EXPECT_EQ(bad.report.skipped.size(), 1u);
  // A snapshot of another cost-grid resolution is not loaded either.
  fill(2);
  ASSERT_TRUE(store.write(*layers_, *octree_, 2.0).ok());
  LayeredMapConfig other;
  other.resolution_m = 0.5;
  auto mismatch = store.restoreNewest(other, {});
  EXPECT_FALSE(mismatch.map.has_value());
  ASSERT_EQ(mismatch.report.skipped.size(), 2u);
  EXPECT_NE(mismatch.report.skipped[0].reason.find("resolution"), std::string::npos);
}

TEST(SnapshotConfigTest, ErrorsNameTheField) {
  SnapshotConfig c;
  c.keep = 0;
  auto st = c.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "snapshots.keep: must be >= 1");
  EXPECT_FALSE(SnapshotStore::open(c).ok());
}

TEST(WriteFileAtomicTest, ReplacesContentAndLeavesNoTemporary) {
  const fs::path dir = test::scratchDir();
  const fs::path f = dir / "x.bin";
  ASSERT_TRUE(writeFileAtomic(f.string(), "first").ok());
  ASSERT_TRUE(writeFileAtomic(f.string(), "second").ok());
  EXPECT_EQ(readAll(f), "second");
  EXPECT_FALSE(fs::exists(dir / "x.bin.tmp"));
  auto st = writeFileAtomic((dir / "missing" / "y.bin").string(), "z");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("missing/y.bin.tmp"), std::string::npos) << st.error().message;
}

}  // namespace
}  // namespace farsight::map

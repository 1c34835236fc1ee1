// farsight-map as a real process over loopback DDS. The test plays the
// geometry service and the robot: it sends frames of cells, one lethal strip
// a frame, and reads the OccupancyGrid the map publishes per frame. Killed
// with SIGKILL mid-run and started again, the map restores its newest
// snapshot and loses at most one snapshot interval of what it held.

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/pose.hpp"
#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"
#include "common/runtime/clock.hpp"
#include "services/geometry/dds/geometry_messages.hpp"
#include "tests/support/binary_path.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr double kResolutionM = 0.2;
constexpr double kSnapshotIntervalS = 2.0;

// Frame k: a lethal strip one cell wide at x = k m, y in [0, 1) m, seen confidently.
std::vector<geometry::ClassifiedCell> strip(int k) {
  std::vector<geometry::ClassifiedCell> cells;
  for (int j = 0; j < 5; ++j) {
    geometry::ClassifiedCell c;
    c.record.cell = grid::cellOf(k + 0.1, 0.1 + j * kResolutionM, kResolutionM);
    c.record.features[geometry::kHeightVariation] = 0.6F;
    c.record.point_count = 20;
    c.record.confidence = 0.9F;
    c.activations = {0.0F, 0.0F, 0.0F, 1.0F};
    c.cost = grid::kCostLethal;
    c.lethal = true;
    cells.push_back(c);
  }
  return cells;
}

struct Grid {
  double origin_x = 0, origin_y = 0, resolution = 0;
  std::uint32_t width = 0, height = 0;
  std::vector<std::int8_t> data;
  double stamp_s = 0;
  // Occupancy at (x, y) in map, -2 outside the grid.
  int at(double x, double y) const {
    const auto i = static_cast<long>(std::floor((x - origin_x) / resolution));
    const auto j = static_cast<long>(std::floor((y - origin_y) / resolution));
    if (i < 0 || j < 0 || i >= static_cast<long>(width) || j >= static_cast<long>(height)) return -2;
    return data[static_cast<std::size_t>(j * static_cast<long>(width) + i)];
  }
};

class MapProcessTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (HasFailure() && map_) std::cerr << "farsight-map log:\n" << map_->log();
  }
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/map_" + std::to_string(domain_.id());
    std::filesystem::remove_all(dir_);  // no snapshots of an earlier run
    std::filesystem::create_directories(dir_);
  }
  void start(const std::string& frame_sources = "[\"geometry:left\"]") {
    const std::string config = dir_ + "/map.yaml";
    std::ofstream(config) << "heads: []\nframe_sources: " << frame_sources << "\noctomap_rate_hz: 0\n"
                          << "snapshots: {directory: " << dir_ << "/snapshots, interval_s: " << kSnapshotIntervalS
                          << ", keep: 3}\nruntime: {health_period_ms: 200}\n";
    map_ = std::make_unique<test::ChildProcess>(test::binaryPath("farsight-map"),
                                                std::vector<std::string>{"--domain", std::to_string(domain_.id()),
                                                                         "--config", config},
                                                std::vector<std::string>{}, dir_ + "/map_" + std::to_string(++starts_) + ".log");
    ASSERT_TRUE(cells_.waitForReaders(1, seconds(30))) << "farsight-map never subscribed to the cells";
    ASSERT_TRUE(map_reader_.waitForWriters(1, seconds(30)));
  }
  // Sends frame k (stamp k s) and returns the map published for it.
  Grid frame(int k) {
    const double stamp_s = k;
    Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
    T_map_base.translation().x() = k - 2.0;
    geometry::CellFeaturesStorage storage;
    const msg::CellFeatures m = geometry::toMsg(strip(k), kResolutionM, T_map_base, runtime::toTime(stamp_s), "geometry:left", storage);
    return frameOf(k, T_map_base, {&m});
  }
  // Sends the pose and `cells` (in this order) for stamp k s until the map
  // publishes for it, and returns that map.
  Grid frameOf(int k, const Eigen::Isometry3d& T_map_base, const std::vector<const msg::CellFeatures*>& cells) {
    const double stamp_s = k;
    msg::PoseStamped pose{};
    pose.header.stamp = runtime::toTime(stamp_s);
    pose.header.frame_id = bus::borrow(map_frame_);
    pose.pose = convert::toMsg(T_map_base);
    EXPECT_TRUE(pose_.write(pose).ok());
    Grid grid;
    // Sent until the map answers: after a SIGKILL the writer may still match the
    // dead reader for a while and the new one miss the first sample. Repeats
    // change nothing (equal confidence, same cost).
    EXPECT_TRUE(test::waitUntil([&] {
      (void)pose_.write(pose);
      for (const msg::CellFeatures* m : cells) (void)cells_.write(*m);
      std::this_thread::sleep_for(milliseconds(50));
      map_reader_.take([&](const msg::OccupancyGrid& g) {
        if (std::abs(runtime::toSeconds(g.header.stamp) - stamp_s) > 1e-6) return;
        grid.origin_x = g.info.origin.position.x;
        grid.origin_y = g.info.origin.position.y;
        grid.resolution = g.info.resolution;
        grid.width = g.info.width;
        grid.height = g.info.height;
        const auto data = bus::view(g.data);
        grid.data.assign(data.begin(), data.end());
        grid.stamp_s = stamp_s;
      });
      return grid.stamp_s == stamp_s && !grid.data.empty();
    }, seconds(20))) << "no map for frame " << k;
    return grid;
  }
  static bool hasStrip(const Grid& g, int k) {
    for (int j = 0; j < 5; ++j) {
      if (g.at(k + 0.1, 0.1 + j * kResolutionM) != 100) return false;
    }
    return true;
  }

  test::TestDomain domain_;
  bus::Participant participant_{bus::ParticipantOptions{domain_.id(), "map_process_test"}};
  bus::Writer<msg::PoseStamped> pose_{participant_, topics::kPose, bus::QosOptions{bus::QosProfile::kSensor, 16}};
  bus::Writer<msg::CellFeatures> cells_{participant_, topics::kGeometryCells, bus::QosOptions{bus::QosProfile::kSensor, 16}};
  bus::Writer<msg::BumperEvent> bumper_{participant_, topics::kBumper, bus::QosOptions{bus::QosProfile::kEvent}};
  bus::Reader<msg::OccupancyGrid> map_reader_{participant_, topics::kMap,
                                              bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState}}};
  const std::string map_frame_ = "map";
  const std::string base_frame_ = "base_link";
  std::string dir_;
  int starts_ = 0;
  std::unique_ptr<test::ChildProcess> map_;
};

// Both heads see the same cells with the same confidence, so the stereo
// layer keeps whichever is applied last: in frame_sources order (right), not
// in the order the messages arrive, so a stepped run repeats.
TEST_F(MapProcessTest, AppliesAFramesInputsInFrameSourcesOrderWhateverTheArrivalOrder) {
  start("[\"geometry:left\", \"geometry:right\"]");
  const auto cellsOf = [](int k, std::uint8_t cost, bool lethal) {
    std::vector<geometry::ClassifiedCell> cells = strip(k);
    for (auto& c : cells) {
      c.record.confidence = 0.5F;
      c.cost = cost;
      c.lethal = lethal;
      c.activations = lethal ? std::array<float, 4>{0, 0, 0, 1} : std::array<float, 4>{0, 1, 0, 0};
    }
    return cells;
  };
  const std::int8_t intermediate = grid::toOccupancy(grid::kCostIntermediate, true, false);
  for (const bool right_first : {true, false}) {
    const int k = right_first ? 1 : 2;
    Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
    geometry::CellFeaturesStorage left_storage, right_storage;
    const msg::CellFeatures left = geometry::toMsg(cellsOf(k, grid::kCostLethal, true), kResolutionM, T_map_base,
                                                   runtime::toTime(k), "geometry:left", left_storage);
    const msg::CellFeatures right = geometry::toMsg(cellsOf(k, grid::kCostIntermediate, false), kResolutionM,
                                                    T_map_base, runtime::toTime(k), "geometry:right", right_storage);
    const Grid g = right_first ? frameOf(k, T_map_base, {&right, &left}) : frameOf(k, T_map_base, {&left, &right});
    for (int j = 0; j < 5; ++j) {
      EXPECT_EQ(g.at(k + 0.1, 0.1 + j * kResolutionM), intermediate) << "right first: " << right_first << ", cell " << j;
    }
  }
}

// What the robot ran into is lethal from the next map on, and stays so
// whatever stereo says of the cell later; a hit that cannot be placed (no
// pose at its stamp) is reported and changes nothing.
TEST_F(MapProcessTest, ABumperHitMarksItsContactLethalForGood) {
  start();
  ASSERT_TRUE(bumper_.waitForReaders(1, seconds(30))) << "farsight-map never subscribed to the bumper";
  ASSERT_TRUE(pose_.waitForReaders(1, seconds(30)));
  const auto hit = [&](double stamp_s) {
    msg::BumperEvent e{};
    e.header.stamp = runtime::toTime(stamp_s);
    e.header.frame_id = bus::borrow(base_frame_);
    e.pressed = true;
    e.contact_point.x = 0.45;  // the bumper's face
    e.contact_point.y = 0.05;
    EXPECT_TRUE(bumper_.write(e).ok());
  };
  // First, a hit the map has no pose for. (The reader's warnings are rate
  // limited per topic, so this must be the first one.)
  hit(100.0);
  EXPECT_TRUE(test::waitUntil([&] { return map_->log().find("no pose estimate at the hit's stamp 100") != std::string::npos; },
                              seconds(10))) << map_->log();
  (void)frame(2);  // the robot at (0, 0) at t = 2 s
  // The pose is best effort and may reach the map after the hit: hit until it is placed.
  EXPECT_TRUE(test::waitUntil([&] {
    msg::PoseStamped pose{};
    pose.header.stamp = runtime::toTime(2.0);
    pose.header.frame_id = bus::borrow(map_frame_);
    pose.pose = convert::toMsg(Eigen::Isometry3d::Identity());
    (void)pose_.write(pose);
    std::this_thread::sleep_for(milliseconds(50));
    hit(2.0);
    std::this_thread::sleep_for(milliseconds(100));
    return map_->log().find("bumper hit at (0.45, 0.05)") != std::string::npos;
  }, seconds(20))) << map_->log();
  const Grid g = frame(3);
  EXPECT_EQ(g.at(0.45, 0.05), 100) << "the contact";
  EXPECT_EQ(g.at(0.65, 0.05), 100) << "0.2 m from the contact";
  EXPECT_EQ(g.at(0.45, 0.45), -1) << "0.4 m from the contact: never seen";
  EXPECT_TRUE(hasStrip(g, 3)) << "frames after the bad hit are applied";

  // Stereo later calls the contact cell free: the mark stays.
  std::vector<geometry::ClassifiedCell> free_cells = strip(4);
  for (auto& c : free_cells) {
    c.record.cell = grid::cellOf(0.45, 0.05, kResolutionM);
    c.record.confidence = 1.0F;
    c.cost = grid::kCostLow;
    c.lethal = false;
    c.activations = {1.0F, 0.0F, 0.0F, 0.0F};
  }
  geometry::CellFeaturesStorage storage;
  const msg::CellFeatures m = geometry::toMsg(free_cells, kResolutionM, Eigen::Isometry3d::Identity(),
                                              runtime::toTime(4.0), "geometry:left", storage);
  const Grid later = frameOf(4, Eigen::Isometry3d::Identity(), {&m});
  EXPECT_EQ(later.at(0.45, 0.05), 100);
}

TEST_F(MapProcessTest, RestoresTheNewestSnapshotAfterSigkill) {
  start();
  constexpr int kFrames = 9;
  Grid before;
  for (int k = 1; k <= kFrames; ++k) before = frame(k);
  for (int k = 1; k <= kFrames; ++k) ASSERT_TRUE(hasStrip(before, k)) << "strip " << k << " before the kill";
  EXPECT_EQ(before.at(3.5, -1.5), -1) << "unknown where nothing was seen";

  map_->signal(SIGKILL);
  ASSERT_TRUE(map_->wait(seconds(10)).has_value());
  ASSERT_TRUE(std::filesystem::exists(dir_ + "/snapshots"));
  map_.reset();

  start();
  // A new frame makes it publish; it comes on top of what was restored.
  const Grid after = frame(kFrames + 1);
  ASSERT_TRUE(hasStrip(after, kFrames + 1));
  int restored = 0;
  for (int k = 1; k <= kFrames; ++k) restored += hasStrip(after, k) ? 1 : 0;
  // Snapshots are due every 2 s of map time: at most the frames of the last interval are lost.
  EXPECT_GE(restored, kFrames - static_cast<int>(kSnapshotIntervalS)) << "strips restored: " << restored;
  for (int k = 1; k <= kFrames - static_cast<int>(kSnapshotIntervalS); ++k) {
    EXPECT_TRUE(hasStrip(after, k)) << "strip " << k << " was older than one snapshot interval";
  }
  const std::string log = map_->log();
  EXPECT_NE(log.find("restored"), std::string::npos) << log;
}

TEST_F(MapProcessTest, CorruptNewestSnapshotIsReportedAndTheOlderOneRestored) {
  start();
  for (int k = 1; k <= 6; ++k) (void)frame(k);
  map_->signal(SIGKILL);
  ASSERT_TRUE(map_->wait(seconds(10)).has_value());
  map_.reset();
  // Damage the newest snapshot's octree file.
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir_ + "/snapshots")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 4u) << "expected at least two snapshots (two files each)";
  std::filesystem::path newest_bt;
  for (const auto& f : files) {
    if (f.extension() == ".bt") newest_bt = f;
  }
  ASSERT_FALSE(newest_bt.empty());
  std::filesystem::resize_file(newest_bt, std::filesystem::file_size(newest_bt) / 2);

  start();
  const Grid after = frame(7);
  EXPECT_TRUE(hasStrip(after, 1)) << "the older snapshot was restored";
  const std::string log = map_->log();
  EXPECT_NE(log.find("skipped"), std::string::npos) << log;
  EXPECT_NE(log.find("restored"), std::string::npos) << log;
}

}  // namespace
}  // namespace farsight

// farsight-geometry as a real process over loopback DDS. The test plays the
// stereo head and the robot: it publishes the camera's transform, the pose
// estimate, a ground plane and clouds of flat ground with a 0.5 m box on it,
// and checks the cells it gets back (and that a ditch's floor is lethal); that a bumper hit on a box the
// classifier under-rates lowers the threshold so the box is lethal in the
// next frame, and that the threshold survives a restart; and, with `farsight
// label`, that the cells on the bus can be captured and labelled by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/convert/pose.hpp"
#include "common/grid/cell_index.hpp"
#include "common/learn/model_io.hpp"
#include "common/runtime/clock.hpp"
#include "services/geometry/dds/geometry_messages.hpp"
#include "tests/support/binary_path.hpp"
#include "tests/support/level_camera.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr double kCameraHeightM = 1.0;
// The box, in base_link of the robot at the origin [m].
constexpr double kBoxX0 = 3.0, kBoxX1 = 3.4, kBoxY0 = -0.2, kBoxY1 = 0.2, kBoxTop = 0.5;

// Flat ground ahead of the robot at 4 cm and a box's faces and top at 2 cm,
// as a camera at the origin 1 m up would see them (the box hides the ground behind it).
std::vector<convert::ColoredPoint> scene() {
  std::vector<convert::ColoredPoint> points;
  const auto add = [&](double x, double y, double z) {
    points.push_back({Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), 90, 110, 60});
  };
  for (double x = 1.0; x < 5.0; x += 0.04) {
    for (double y = -1.5; y < 1.5; y += 0.04) {
      const bool under_or_behind_box = x >= kBoxX0 && y >= kBoxY0 && y <= kBoxY1;
      if (!under_or_behind_box) add(x, y, 0.0);
    }
  }
  for (double y = kBoxY0; y <= kBoxY1; y += 0.02) {
    for (double z = 0.0; z <= kBoxTop; z += 0.02) add(kBoxX0, y, z);                 // front face
    for (double x = kBoxX0; x <= kBoxX1; x += 0.02) add(x, y, kBoxTop);              // top
  }
  return points;
}

// A cell that holds points of the box: its square touches the box's footprint.
bool inBox(const grid::CellIndex& c, double resolution_m) {
  const Eigen::Vector2d p = grid::cellCenter(c, resolution_m);
  const double h = 0.5 * resolution_m + 1e-6;  // points on a cell boundary belong to both
  return p.x() + h >= kBoxX0 && p.x() - h <= kBoxX1 && p.y() + h >= kBoxY0 && p.y() - h <= kBoxY1;
}

// Runs `farsight ARGS...` to its end; its exit code, its stderr in `log`.
int runFarsight(const std::vector<std::string>& args, std::string& log) {
  test::ChildProcess p(test::binaryPath("farsight"), args);
  const auto code = p.wait(seconds(60));
  log = p.log();
  return code.value_or(-1);
}

class GeometryProcessTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (HasFailure() && geometry_) std::cerr << "farsight-geometry log:\n" << geometry_->log();
  }
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/geometry_" + std::to_string(domain_.id());
    std::filesystem::remove_all(dir_);  // no lethal state or captures of an earlier run on this domain
    std::filesystem::create_directories(dir_);
  }
  void start() {
    state_path_ = dir_ + "/lethal_state.yaml";
    const std::string config = dir_ + "/geometry.yaml";
    // Threshold 250 at first: the box, which the shipped model scores below that, is under-rated.
    std::ofstream(config) << "heads: [left]\nstate_path: " << state_path_
                          << "\nlethal: {initial_threshold: 250, floor: 140}\nruntime: {health_period_ms: 200}\n";
    geometry_ = std::make_unique<test::ChildProcess>(test::binaryPath("farsight-geometry"),
                                                     std::vector<std::string>{"--domain", std::to_string(domain_.id()),
                                                                              "--config", config});
    ASSERT_TRUE(points_.waitForReaders(1, seconds(30))) << "farsight-geometry never subscribed to the points";
    ASSERT_TRUE(cells_.waitForWriters(1, seconds(30)));
    // The camera kCameraHeightM above the control point, looking along x, not tilted; flat ground.
    ASSERT_TRUE(test::publishLevelCamera(tf_, plane_, kCameraHeightM, base_link_, optical_frame_));
  }
  // One frame at `stamp_s` with the robot at the origin of map; the cells it gives.
  std::vector<geometry::ClassifiedCell> frame(double stamp_s) { return frameOf(stamp_s, scene()); }
  std::vector<geometry::ClassifiedCell> frameOf(double stamp_s, const std::vector<convert::ColoredPoint>& points) {
    msg::PoseStamped pose{};
    pose.header.stamp = runtime::toTime(stamp_s);
    pose.header.frame_id = bus::borrow(map_);
    pose.pose = convert::toMsg(Eigen::Isometry3d::Identity());
    EXPECT_TRUE(pose_.write(pose).ok());
    convert::OutgoingCloud cloud(points, "base_link", runtime::toTime(stamp_s));
    std::vector<geometry::ClassifiedCell> cells;
    // The pose may reach the service after the cloud: send the cloud until cells come back.
    EXPECT_TRUE(test::waitUntil([&] {
      (void)pose_.write(pose);
      (void)points_.write(cloud.message());
      std::this_thread::sleep_for(milliseconds(50));
      cells_.take([&](const msg::CellFeatures& m) {
        if (std::abs(runtime::toSeconds(m.header.stamp) - stamp_s) < 1e-6) cells = geometry::fromMsg(m);
      });
      return !cells.empty();
    }, seconds(20))) << "no cells for the frame at " << stamp_s << " s";
    return cells;
  }
  struct Threshold {
    float threshold = 0.0F;
    std::uint32_t bumper_hits = 0;
    std::string last_blamed;  // copied: the sample's strings live only during take()
  };
  std::optional<Threshold> latestThreshold() {
    std::optional<Threshold> last;
    threshold_.take([&](const msg::LethalThreshold& m) {
      last = Threshold{m.threshold, m.bumper_hits, std::string(bus::view(m.last_blamed))};
    });
    return last;
  }

  test::TestDomain domain_;
  std::string dir_;
  bus::Participant participant_{bus::ParticipantOptions{domain_.id(), "geometry_process_test"}};
  const bus::QosOptions state_{bus::QosProfile::kState};
  bus::Writer<msg::TFMessage> tf_{participant_, topics::kTfStatic, state_};
  bus::Writer<msg::PoseStamped> pose_{participant_, topics::kPose, bus::QosOptions{bus::QosProfile::kSensor}};
  bus::Writer<msg::GroundPlane> plane_{participant_, topics::stereoGroundPlane("left"), state_};
  bus::Writer<msg::PointCloud2> points_{participant_, topics::stereoPoints("left"), bus::QosOptions{bus::QosProfile::kSensor}};
  bus::Writer<msg::BumperEvent> bumper_{participant_, topics::kBumper, bus::QosOptions{bus::QosProfile::kEvent}};
  bus::Reader<msg::CellFeatures> cells_{participant_, topics::kGeometryCells,
                                        bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 16}}};
  bus::Reader<msg::LethalThreshold> threshold_{participant_, topics::kLethalThreshold, bus::ReaderOptions{state_}};
  const std::string base_link_ = "base_link";
  const std::string map_ = "map";
  const std::string optical_frame_ = topics::opticalFrame("left", "left");
  std::string state_path_;
  std::unique_ptr<test::ChildProcess> geometry_;
};

TEST_F(GeometryProcessTest, ClassifiesTheBoxAndLearnsFromABumperHit) {
  start();
  std::vector<geometry::ClassifiedCell> cells = frame(1.0);
  double ground_max = 0.0, box_max = 0.0;
  int box_cells = 0, ground_cells = 0;
  for (const auto& c : cells) {
    if (inBox(c.record.cell, 0.2)) {
      box_max = std::max(box_max, static_cast<double>(c.cost));
      ++box_cells;
      EXPECT_FALSE(c.lethal) << "below the initial threshold 250";
    } else if (grid::cellCenter(c.record.cell, 0.2).x() < 2.6) {
      ground_max = std::max(ground_max, static_cast<double>(c.cost));
      ++ground_cells;
    }
  }
  ASSERT_GT(box_cells, 0);
  ASSERT_GT(ground_cells, 20);
  EXPECT_LE(ground_max, 60.0) << "flat ground is low cost (25)";
  EXPECT_GT(box_max, 150.0) << "a 0.5 m box costs more than the floor";
  ASSERT_TRUE(test::waitUntil([&] { return latestThreshold().has_value(); }, seconds(10)));

  // The robot drives up to the box and hits it. The pose estimate (map)
  // places the contact; the event's odometry pose has drifted 3 m sideways
  // and must not be used (at its place there is only ground).
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  T_map_base.translation().x() = kBoxX0 - 0.45;
  msg::PoseStamped pose{};
  pose.header.stamp = runtime::toTime(2.0);
  pose.header.frame_id = bus::borrow(map_);
  pose.pose = convert::toMsg(T_map_base);
  msg::BumperEvent hit{};
  hit.header.stamp = runtime::toTime(2.0);
  hit.header.frame_id = bus::borrow(base_link_);
  hit.pressed = true;
  hit.contact_point.x = 0.45;
  Eigen::Isometry3d T_odom_base = T_map_base;
  T_odom_base.translation().y() += 3.0;
  hit.robot_pose = convert::toMsg(T_odom_base);
  std::optional<Threshold> lowered;
  // Sent again only if nothing came back within 2 s (the event may have reached the service before the pose).
  ASSERT_TRUE(test::waitUntil([&] {
    EXPECT_TRUE(pose_.write(pose).ok());
    EXPECT_TRUE(bumper_.write(hit).ok());
    return test::waitUntil([&] {
      if (auto t = latestThreshold(); t && t->bumper_hits >= 1) lowered = t;
      return lowered.has_value();
    }, seconds(2));
  }, seconds(10))) << "no threshold after the bumper hit";
  ASSERT_EQ(lowered->bumper_hits, 1u);
  EXPECT_LT(lowered->threshold, 250.0F);
  EXPECT_GE(lowered->threshold, 140.0F);
  EXPECT_LT(lowered->threshold, box_max) << "the blamed cell is a box cell (the margin is 5)";
  int blamed_ix = 0, blamed_iy = 0, blamed_cost = 0;
  ASSERT_EQ(std::sscanf(lowered->last_blamed.c_str(), "%d,%d cost=%d", &blamed_ix, &blamed_iy, &blamed_cost), 3)
      << lowered->last_blamed;
  EXPECT_TRUE(inBox({blamed_ix, blamed_iy}, 0.2)) << lowered->last_blamed;
  EXPECT_NEAR(lowered->threshold, blamed_cost - 5.0, 0.5);

  // The next approach: the blamed box cell and those like it are lethal, the ground is not.
  int lethal_box = 0, lethal_ground = 0;
  bool blamed_lethal = false;
  for (const auto& c : frame(3.0)) {
    if (c.record.cell.ix == blamed_ix && c.record.cell.iy == blamed_iy) blamed_lethal = c.lethal;
    EXPECT_EQ(c.lethal, c.cost >= lowered->threshold);
    if (inBox(c.record.cell, 0.2)) lethal_box += c.lethal ? 1 : 0;
    else if (grid::cellCenter(c.record.cell, 0.2).x() < 2.6) lethal_ground += c.lethal ? 1 : 0;
  }
  EXPECT_TRUE(blamed_lethal);
  EXPECT_GT(lethal_box, 0);
  EXPECT_EQ(lethal_ground, 0);

  // The threshold is state: a restarted service starts from it.
  geometry_->signal(SIGTERM);
  ASSERT_TRUE(geometry_->wait(seconds(20)).has_value());
  ASSERT_TRUE(std::filesystem::exists(state_path_));
  geometry_.reset();
  start();
  std::optional<Threshold> restored;
  ASSERT_TRUE(test::waitUntil([&] {
    if (auto t = latestThreshold()) restored = t;
    return restored && restored->bumper_hits == 1;
  }, seconds(20)));
  EXPECT_FLOAT_EQ(restored->threshold, lowered->threshold);
}

// A ditch 3 m ahead (the simulator's profile: 1.6 m wide, 0.5 m deep) looks
// like flat ground to the MLP; its floor comes back lethal, at cost 255.
TEST_F(GeometryProcessTest, ADitchsFloorIsLethal) {
  start();
  std::vector<convert::ColoredPoint> points;
  for (double x = 1.0; x < 5.0; x += 0.04) {
    const double d = std::abs(x - 3.0);
    const double z = d < 0.8 ? -0.25 * (1.0 + std::cos(std::numbers::pi * d / 0.8)) : 0.0;
    for (double y = -1.5; y < 1.5; y += 0.04) {
      points.push_back({Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), 90, 110, 60});
    }
  }
  const std::vector<geometry::ClassifiedCell> cells = frameOf(1.0, points);
  int floor_cells = 0, lethal_floor = 0, ground_cells = 0, lethal_ground = 0;
  for (const auto& c : cells) {
    const double x = grid::cellCenter(c.record.cell, 0.2).x();
    if (std::abs(x - 3.0) < 0.2) {
      ++floor_cells;
      if (c.lethal && c.cost == 255) ++lethal_floor;
    } else if (x < 2.0 || x > 4.0) {
      ++ground_cells;
      if (c.lethal) ++lethal_ground;
    }
  }
  ASSERT_GT(floor_cells, 10);
  EXPECT_EQ(lethal_floor, floor_cells);
  ASSERT_GT(ground_cells, 50);
  EXPECT_EQ(lethal_ground, 0);
}

TEST_F(GeometryProcessTest, CellsOnTheBusAreCapturedAndLabelledByHand) {
  start();
  const std::string capture = dir_ + "/capture.pb", hand = dir_ + "/hand.pb", labels = dir_ + "/labels.yaml";
  test::ChildProcess capturer(test::binaryPath("farsight"),
                              {"label", "--capture", "--frames", "2", "--seconds", "60", "--domain",
                               std::to_string(domain_.id()), "--out", capture});
  // Frames until the capturer has its two (it joins the bus a little after start).
  for (double t = 1.0; capturer.running() && t < 40.0; t += 1.0) {
    (void)frame(t);
    std::this_thread::sleep_for(milliseconds(200));
  }
  const auto code = capturer.wait(seconds(30));
  ASSERT_TRUE(code.has_value());
  ASSERT_EQ(*code, 0) << capturer.log();
  auto captured = learn::loadLabelledSet(capture);
  ASSERT_TRUE(captured) << captured.error().message;
  ASSERT_GT(captured->size(), 20);
  for (const auto& s : captured->samples) ASSERT_TRUE(s.origin.has_value());

  // The expert says: the box is lethal (whatever the classifier thought).
  std::ofstream(labels) << "labels:\n  - {class: lethal, x: [" << kBoxX0 << ", " << kBoxX1 << "], y: [" << kBoxY0
                        << ", " << kBoxY1 << "]}\n";
  std::string log;
  ASSERT_EQ(runFarsight({"label", "--relabel", capture, "--labels", labels, "--out", hand}, log), 0) << log;
  auto labelled = learn::loadLabelledSet(hand);
  ASSERT_TRUE(labelled) << labelled.error().message;
  ASSERT_GT(labelled->size(), 0);
  for (const auto& s : labelled->samples) {
    EXPECT_EQ(labelled->class_names[static_cast<std::size_t>(s.label)], "lethal");
    EXPECT_GE(s.origin->x_m, kBoxX0);
    EXPECT_LE(s.origin->x_m, kBoxX1);
    EXPECT_NE(s.source.find("hand:"), std::string::npos);
  }

  // A typo in the labels file is named, and nothing is written.
  std::ofstream(labels) << "labels:\n  - {class: lethl, x: [0, 1], y: [0, 1]}\n";
  EXPECT_NE(runFarsight({"label", "--relabel", capture, "--labels", labels, "--out", dir_ + "/bad.pb"}, log), 0);
  EXPECT_NE(log.find("unknown class 'lethl'"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/bad.pb"));
}

}  // namespace
}  // namespace farsight

// farsight-sim as a real process, lock-stepped by this test over the bus:
// drive the culdesac scenario straight at the bales and check that images,
// camera_info, odom, imu and tf_static arrive at the configured sim-time
// rates and that hitting the back wall fires one bumper event at the bumper.

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <map>
#include <set>

#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/bus/writer.hpp"
#include "common/runtime/clock.hpp"
#include "tests/support/binary_path.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight {
namespace {

using std::chrono::seconds;

class SimProcessTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (HasFailure() && sim_) std::cerr << "farsight-sim log:\n" << sim_->log();
  }
  void start(const std::string& config_yaml, const std::vector<std::string>& extra) {
    const std::string path = ::testing::TempDir() + "/sim_" + std::to_string(domain_.id()) + ".yaml";
    std::ofstream(path) << config_yaml;
    std::vector<std::string> args{"--domain", std::to_string(domain_.id()), "--config", path};
    args.insert(args.end(), extra.begin(), extra.end());
    sim_ = std::make_unique<test::ChildProcess>(test::binaryPath("farsight-sim"), args);
  }

  test::TestDomain domain_;
  bus::Participant participant_{bus::ParticipantOptions{domain_.id(), "sim_process_test"}};
  std::unique_ptr<test::ChildProcess> sim_;
};

// Stamps per topic, in sim seconds.
struct Stamps {
  std::vector<double> t;
  double meanInterval() const { return t.size() < 2 ? 0.0 : (t.back() - t.front()) / static_cast<double>(t.size() - 1); }
};

TEST_F(SimProcessTest, CuldesacStreamsEverySensorAtItsRateAndBumpsTheBales) {
  start("scenario: culdesac\nwidth: 96\nheight: 72\ncamera_rate_hz: 2\nodom_rate_hz: 50\nimu_rate_hz: 100\n"
        "ground_truth_rate_hz: 0.2\n",
        {"--stepped"});
  const bus::QosOptions sensor{bus::QosProfile::kSensor, 64};
  const bus::QosOptions event{bus::QosProfile::kEvent};
  bus::Reader<msg::Image> left_image(participant_, topics::stereoImage("left", "left"), bus::ReaderOptions{sensor});
  bus::Reader<msg::Image> right_image(participant_, topics::stereoImage("right", "right"), bus::ReaderOptions{sensor});
  bus::Reader<msg::CameraInfo> right_info(participant_, topics::stereoCameraInfo("left", "right"), bus::ReaderOptions{sensor});
  bus::Reader<msg::Odometry> odom(participant_, topics::kOdom, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 256}});
  bus::Reader<msg::Imu> imu(participant_, topics::kImu, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 256}});
  bus::Reader<msg::PoseStamped> truth(participant_, topics::kGroundTruthPose, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 256}});
  bus::Reader<msg::BumperEvent> bumper(participant_, topics::kBumper, bus::ReaderOptions{event});
  bus::Reader<msg::TFMessage> tf_static(participant_, topics::kTfStatic, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState}});
  bus::Reader<msg::SimStep> tick(participant_, topics::kSimTick, bus::ReaderOptions{event});
  bus::Writer<msg::SimStep> step(participant_, topics::kSimStep, event);
  ASSERT_TRUE(step.waitForReaders(1, seconds(30))) << "farsight-sim never subscribed to " << topics::kSimStep;

  std::map<std::string, Stamps> stamps;
  std::vector<msg::BumperEvent> hits;
  std::set<std::string> tf_children;
  std::map<double, double> truth_x;  // sim time -> true x [m]
  double fx = 0, baseline_px = 0;
  auto drain = [&] {
    left_image.take([&](const msg::Image& m) {
      EXPECT_EQ(m.width, 96u);
      EXPECT_STREQ(m.encoding, "rgb8");
      stamps["image"].t.push_back(runtime::toSeconds(m.header.stamp));
    });
    right_image.take([&](const msg::Image& m) { stamps["image_right_head"].t.push_back(runtime::toSeconds(m.header.stamp)); });
    right_info.take([&](const msg::CameraInfo& m) {
      fx = m.p[0];
      baseline_px = -m.p[3];
      stamps["camera_info"].t.push_back(runtime::toSeconds(m.header.stamp));
    });
    odom.take([&](const msg::Odometry& m) { stamps["odom"].t.push_back(runtime::toSeconds(m.header.stamp)); });
    imu.take([&](const msg::Imu& m) { stamps["imu"].t.push_back(runtime::toSeconds(m.header.stamp)); });
    bumper.take([&](const msg::BumperEvent& m) { hits.push_back(m); });
    truth.take([&](const msg::PoseStamped& m) { truth_x[runtime::toSeconds(m.header.stamp)] = m.pose.position.x; });
    tf_static.take([&](const msg::TFMessage& m) {
      for (const auto& t : bus::view(m.transforms)) tf_children.insert(std::string(bus::view(t.child_frame_id)));
    });
  };

  // Drive at full speed towards the goal; the U of bales is in the way. Stop
  // a few frames after the first hit. Small images at 2 Hz keep this quick
  // even in the sanitizer build.
  int frames = 0, frames_after_hit = 0;
  const auto deadline = std::chrono::steady_clock::now() + seconds(270);
  while (frames < 250 && frames_after_hit < 5 && std::chrono::steady_clock::now() < deadline) {
    std::optional<std::uint64_t> last_tick;
    test::waitUntil([&] {
      tick.take([&](const msg::SimStep& s) { last_tick = s.step; });
      return last_tick.has_value();
    }, seconds(30));
    ASSERT_TRUE(last_tick.has_value()) << "no tick after frame " << frames;
    drain();
    msg::SimStep reply{};
    reply.step = *last_tick;
    reply.cmd_vel.linear.x = 1.3;
    ASSERT_TRUE(step.write(reply).ok());
    ++frames;
    if (!hits.empty()) ++frames_after_hit;
  }
  test::waitUntil([&] { drain(); return false; }, std::chrono::milliseconds(300));

  // Rates in sim time.
  ASSERT_GE(stamps["image"].t.size(), 20u);
  EXPECT_NEAR(stamps["image"].meanInterval(), 0.5, 0.01);
  EXPECT_EQ(stamps["image"].t.size(), stamps["image_right_head"].t.size());
  EXPECT_NEAR(stamps["camera_info"].meanInterval(), 0.5, 0.01);
  EXPECT_NEAR(stamps["odom"].meanInterval(), 0.02, 0.002);
  EXPECT_NEAR(stamps["imu"].meanInterval(), 0.01, 0.001);
  // Rectified right camera: P[3] = -fx * 0.11 m.
  EXPECT_NEAR(baseline_px / fx, 0.11, 1e-6);
  EXPECT_EQ(tf_children, (std::set<std::string>{"stereo_left_left_optical_frame", "stereo_left_right_optical_frame",
                                                "stereo_right_left_optical_frame", "stereo_right_right_optical_frame"}));

  // One collision, one event, at the front bumper (0.45 m ahead of
  // base_link), at the back wall: bales of radius 0.6 m centred on x = 31 m.
  ASSERT_EQ(hits.size(), 1u) << "frames driven: " << frames;
  EXPECT_NEAR(hits[0].contact_point.x, 0.45, 0.1);
  const double hit_s = runtime::toSeconds(hits[0].header.stamp);
  const auto at_hit = truth_x.lower_bound(hit_s - 0.011);
  ASSERT_NE(at_hit, truth_x.end());
  EXPECT_NEAR(at_hit->second + 0.45, 30.4, 0.15);
  // The pose in the event is wheel odometry, which over-reads under slip (J):
  // ahead of the truth, but by no more than a tenth.
  EXPECT_GT(hits[0].robot_pose.position.x, at_hit->second);
  EXPECT_LT(hits[0].robot_pose.position.x, at_hit->second * 1.1);

  sim_->signal(SIGTERM);
  EXPECT_EQ(sim_->wait(seconds(10)), 0);
}

TEST_F(SimProcessTest, UnknownScenarioFailsNamingIt) {
  start("scenario: no_such_place\n", {});
  const auto code = sim_->wait(seconds(20));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1);
  EXPECT_NE(sim_->log().find("no_such_place"), std::string::npos) << sim_->log();
}

TEST_F(SimProcessTest, BadConfigurationNamesTheKey) {
  start("camera_rate_hz: -1\nhead_names: [a]\n", {});
  const auto code = sim_->wait(seconds(20));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
  EXPECT_NE(sim_->log().find("camera_rate_hz: must be within"), std::string::npos) << sim_->log();
  EXPECT_NE(sim_->log().find("head_names: must be two different names"), std::string::npos) << sim_->log();
}

}  // namespace
}  // namespace farsight

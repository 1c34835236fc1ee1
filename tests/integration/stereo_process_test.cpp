// farsight-stereo as real processes: both heads of the simulated robot in
// lock-step with farsight-sim must produce base_link clouds that agree where
// their views overlap; and a head fed bad frames rejects each with its reason,
// counts it in health, and keeps serving good ones.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <limits>
#include <map>
#include <unordered_map>

#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/image.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/runtime/clock.hpp"
#include "common/runtime/health.hpp"
#include "tests/support/binary_path.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/simulator.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight {
namespace {

using std::chrono::seconds;

std::string writeConfig(const std::string& name, const std::string& yaml) {
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  std::ofstream(path) << yaml;
  return path;
}

class StereoProcessTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (!HasFailure()) return;
    for (auto& [name, p] : processes_) std::cerr << name << " log:\n" << p->log();
  }
  test::ChildProcess& start(const std::string& name, const std::string& binary, std::vector<std::string> args) {
    args.insert(args.begin(), {"--domain", std::to_string(domain_.id())});
    processes_[name] = std::make_unique<test::ChildProcess>(test::binaryPath(binary), args);
    return *processes_[name];
  }

  test::TestDomain domain_;
  bus::Participant participant_{bus::ParticipantOptions{domain_.id(), "stereo_process_test"}};
  std::map<std::string, std::unique_ptr<test::ChildProcess>> processes_;
};

// Median distance from each point of `a` (between 2.5 and 3.5 m from the
// control point) to its nearest neighbour in `b`, over the points that have
// a neighbour within 0.3 m (the overlap of the two views).
struct Agreement {
  double median_m = std::numeric_limits<double>::infinity();
  std::size_t overlap = 0;
};
Agreement agreementAt3m(const std::vector<convert::ColoredPoint>& a, const std::vector<convert::ColoredPoint>& b) {
  const float cell = 0.3F;
  auto key = [cell](const Eigen::Vector3f& p) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() / cell));
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() / cell));
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() / cell));
    return (ix * 73856093) ^ (iy * 19349663) ^ (iz * 83492791);
  };
  std::unordered_multimap<std::int64_t, Eigen::Vector3f> grid;
  for (const auto& p : b) grid.emplace(key(p.position), p.position);
  std::vector<double> distances;
  for (const auto& p : a) {
    const double range = p.position.head<2>().norm();
    if (range < 2.5 || range > 3.5) continue;
    double best = 0.3;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const Eigen::Vector3f q = p.position + cell * Eigen::Vector3f(dx, dy, dz);
          auto [lo, hi] = grid.equal_range(key(q));
          for (auto it = lo; it != hi; ++it) best = std::min(best, static_cast<double>((it->second - p.position).norm()));
        }
    if (best < 0.3) distances.push_back(best);
  }
  Agreement out;
  out.overlap = distances.size();
  if (distances.empty()) return out;
  std::nth_element(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(distances.size() / 2), distances.end());
  out.median_m = distances[distances.size() / 2];
  return out;
}

TEST_F(StereoProcessTest, BothHeadsCloudsAgreeWhereTheirViewsOverlap) {
  start("farsight-stereo left", "farsight-stereo", {"--head", "left"});
  start("farsight-stereo right", "farsight-stereo", {"--head", "right"});
  start("farsight-sim", "farsight-sim",
        {"--stepped", "--config", writeConfig("sim_open_field", "scenario: open_field\nground_truth_rate_hz: 0\n")});

  const bus::ReaderOptions clouds{bus::QosOptions{bus::QosProfile::kSensor, 16}};
  bus::Reader<msg::PointCloud2> left_points(participant_, topics::stereoPoints("left"), clouds);
  bus::Reader<msg::PointCloud2> right_points(participant_, topics::stereoPoints("right"), clouds);
  bus::Reader<msg::GroundPlane> left_plane(participant_, topics::stereoGroundPlane("left"),
                                           bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState}});
  bus::Reader<msg::SimStep> tick(participant_, topics::kSimTick, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kEvent}});
  bus::Writer<msg::SimStep> step(participant_, topics::kSimStep, bus::QosOptions{bus::QosProfile::kEvent});
  ASSERT_TRUE(step.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(left_points.waitForWriters(1, seconds(30)));
  ASSERT_TRUE(right_points.waitForWriters(1, seconds(30)));

  std::map<double, std::vector<convert::ColoredPoint>> left_by_stamp, right_by_stamp;
  auto keep = [](std::map<double, std::vector<convert::ColoredPoint>>& into) {
    return [&into](const msg::PointCloud2& m) {
      EXPECT_STREQ(m.header.frame_id, "base_link");
      auto points = convert::readCloud(m);
      ASSERT_TRUE(points.ok()) << points.error().message;
      into[runtime::toSeconds(m.header.stamp)] = std::move(*points);
    };
  };
  std::optional<msg::GroundPlane> plane;
  // Standing still, frame by frame, until both heads delivered the clouds of
  // one frame (a head may miss the very first frames while discovery settles).
  std::optional<double> both_at;
  for (int frame = 0; frame < 10 && !both_at; ++frame) {
    std::optional<msg::SimStep> last;
    ASSERT_TRUE(test::waitUntil([&] {
      tick.take([&](const msg::SimStep& s) { last = s; });
      return last.has_value();
    }, seconds(30)));
    auto find = [&](const auto& by_stamp) {
      const auto it = by_stamp.lower_bound(last->sim_time_s - 1e-3);
      return it != by_stamp.end() && it->first < last->sim_time_s + 1e-3 ? it : by_stamp.end();
    };
    test::waitUntil([&] {
      left_points.take(keep(left_by_stamp));
      right_points.take(keep(right_by_stamp));
      left_plane.take([&](const msg::GroundPlane& g) { plane = g; });
      return find(left_by_stamp) != left_by_stamp.end() && find(right_by_stamp) != right_by_stamp.end();
    }, seconds(20));
    if (find(left_by_stamp) != left_by_stamp.end() && find(right_by_stamp) != right_by_stamp.end()) {
      both_at = find(left_by_stamp)->first;
    }
    msg::SimStep reply{};
    reply.step = last->step;
    ASSERT_TRUE(step.write(reply).ok());
  }
  ASSERT_TRUE(both_at.has_value()) << "no frame got clouds from both heads";
  const auto& a = left_by_stamp.at(*both_at);
  const auto& b = right_by_stamp.lower_bound(*both_at - 1e-3)->second;
  ASSERT_GT(a.size(), 1000u);
  ASSERT_GT(b.size(), 1000u);
  const Agreement agreement = agreementAt3m(a, b);
  std::cout << "overlap_points_at_3m=" << agreement.overlap << " median_disagreement_m=" << agreement.median_m << "\n";
  EXPECT_GT(agreement.overlap, 100u);
  EXPECT_LT(agreement.median_m, 0.05);

  // Ground truth: the least-squares plane through the simulator's true
  // terrain under the same points, in base_link at the robot's true pose.
  // open_field's ground undulates (12 cm), so no plane fits it to the
  // issue's 1 deg / 2 cm; measured here 1.7 deg, 4.3 cm, guarded loosely.
  // The 1 deg / 2 cm bound is checked where the true ground is a plane:
  // tests/unit/stereo/ground_plane_sim_test.cpp.
  ASSERT_TRUE(plane.has_value());
  EXPECT_TRUE(plane->valid);
  auto scenario = sim::loadBundledScenario("open_field");
  ASSERT_TRUE(scenario.ok());
  auto world_sim = sim::Simulator::create(*scenario);
  ASSERT_TRUE(world_sim.ok());
  const Eigen::Isometry3d T_map_base = world_sim->truePose().T_map_base;  // standing at the start
  Eigen::MatrixXd A(static_cast<Eigen::Index>(a.size()), 3);
  Eigen::VectorXd z(static_cast<Eigen::Index>(a.size()));
  Eigen::Index n = 0;
  for (const auto& p : a) {
    Eigen::Vector3d m = T_map_base * p.position.cast<double>();
    m.z() = world_sim->world().groundHeight(m.x(), m.y());
    const Eigen::Vector3d g = T_map_base.inverse() * m;  // true ground point under p, in base_link
    A.row(n) << g.x(), g.y(), 1.0;
    z(n++) = g.z();
  }
  const Eigen::Vector3d abc = A.topRows(n).colPivHouseholderQr().solve(z.head(n));  // z = a x + b y + c
  Eigen::Vector3d true_normal(-abc.x(), -abc.y(), 1.0);
  const double norm = true_normal.norm();
  true_normal /= norm;
  const double true_offset = -abc.z() / norm;
  const Eigen::Vector3d normal(plane->normal[0], plane->normal[1], plane->normal[2]);
  const double angle_deg = std::acos(std::min(1.0, normal.dot(true_normal))) * 180.0 / M_PI;
  std::cout << "ground_plane_error_deg=" << angle_deg << " ground_plane_offset_error_m=" << plane->offset_m - true_offset
            << "\n";
  EXPECT_LT(angle_deg, 2.5);
  EXPECT_NEAR(plane->offset_m, true_offset, 0.06);

  for (auto& [name, p] : processes_) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(seconds(10)), 0) << name;
  }
}

// A textured pair with a constant disparity of `shift` px, and its camera_info.
struct SyntheticHead {
  cv::Mat left, right;
  msg::CameraInfo left_info{}, right_info{};
  std::string frame = "test_optical", model = "plumb_bob";
  SyntheticHead(int width, int height, int shift, double baseline_m = 0.11) {
    cv::RNG rng(7);
    cv::Mat texture(height, width + shift, CV_8UC3);
    rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
    // x_right = x_left - shift (shared/data/README.md convention).
    left = texture(cv::Rect(0, 0, width, height)).clone();
    right = texture(cv::Rect(shift, 0, width, height)).clone();
    for (msg::CameraInfo* info : {&left_info, &right_info}) {
      info->width = static_cast<std::uint32_t>(width);
      info->height = static_cast<std::uint32_t>(height);
      info->header.frame_id = bus::borrow(frame);
      info->distortion_model = bus::borrow(model);
      const double fx = 200, cx = width / 2.0, cy = height / 2.0;
      const double P[12] = {fx, 0, cx, 0, 0, fx, cy, 0, 0, 0, 1, 0};
      std::copy(std::begin(P), std::end(P), info->p);
    }
    right_info.p[3] = -200 * baseline_m;
  }
};

TEST_F(StereoProcessTest, BadFramesAreRejectedWithReasonsAndTheHeadKeepsServing) {
  // The head's pose is configured, so no tf_static is needed.
  auto& stereo = start("farsight-stereo", "farsight-stereo",
                       {"--head", "test", "--config",
                        writeConfig("stereo_bad_input", "T_base_camera: [0.2, 0, 1.0, -1.5708, 0, -1.5708]\n")});
  const bus::QosOptions qos{bus::QosProfile::kSensor, 8};
  bus::Writer<msg::Image> left_out(participant_, topics::stereoImage("test", "left"), qos);
  bus::Writer<msg::Image> right_out(participant_, topics::stereoImage("test", "right"), qos);
  bus::Writer<msg::CameraInfo> left_info_out(participant_, topics::stereoCameraInfo("test", "left"), qos);
  bus::Writer<msg::CameraInfo> right_info_out(participant_, topics::stereoCameraInfo("test", "right"), qos);
  bus::Reader<msg::DisparityImage> disparity(participant_, topics::stereoDisparity("test"), bus::ReaderOptions{qos});
  ASSERT_TRUE(left_out.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(right_out.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(right_info_out.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(disparity.waitForWriters(1, seconds(30)));

  SyntheticHead head(160, 120, 8);
  double t = 1.0;
  auto sendPair = [&](const cv::Mat& l, const cv::Mat& r, const std::string& encoding, msg::CameraInfo* rinfo) {
    const msg::Time stamp = runtime::toTime(t);
    t += 0.1;
    head.left_info.header.stamp = stamp;
    (rinfo != nullptr ? *rinfo : head.right_info).header.stamp = stamp;
    ASSERT_TRUE(left_info_out.write(head.left_info).ok());
    ASSERT_TRUE(right_info_out.write(rinfo != nullptr ? *rinfo : head.right_info).ok());
    auto lm = convert::OutgoingImage::create(l, encoding == "rgb16" ? "mono16" : encoding, head.frame, stamp);
    auto rm = convert::OutgoingImage::create(r, encoding == "rgb16" ? "mono16" : encoding, head.frame, stamp);
    ASSERT_TRUE(lm.ok() && rm.ok());
    ASSERT_TRUE(left_info_out.waitForAcks(seconds(5)).ok());
    ASSERT_TRUE(right_info_out.waitForAcks(seconds(5)).ok());
    ASSERT_TRUE(left_out.write(lm->message()).ok());
    ASSERT_TRUE(right_out.write(rm->message()).ok());
    ASSERT_TRUE(left_out.waitForAcks(seconds(5)).ok());
    ASSERT_TRUE(right_out.waitForAcks(seconds(5)).ok());
  };

  // 1. sizes differ; 2. 16-bit images; 3. zero baseline; 4. NaN calibration.
  cv::Mat small;
  cv::resize(head.right, small, cv::Size(80, 60));
  // Rejections are logged at most once a second per topic: space them so
  // each reason shows in the log.
  const auto pause = std::chrono::milliseconds(1100);
  sendPair(head.left, small, "bgr8", nullptr);
  std::this_thread::sleep_for(pause);
  cv::Mat grey16(120, 160, CV_16UC1, cv::Scalar(1000));
  sendPair(grey16, grey16, "rgb16", nullptr);
  std::this_thread::sleep_for(pause);
  msg::CameraInfo zero_baseline = head.right_info;
  zero_baseline.p[3] = 0.0;
  sendPair(head.left, head.right, "bgr8", &zero_baseline);
  msg::CameraInfo nan_info = head.right_info;
  nan_info.p[0] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(right_info_out.write(nan_info).ok());
  std::this_thread::sleep_for(pause);
  // 5. and then a good pair is served.
  sendPair(head.left, head.right, "bgr8", nullptr);
  float median_disparity = 0;
  ASSERT_EQ(test::takeAtLeast(disparity, 1, [&](const msg::DisparityImage& d) {
    auto view = convert::imageView(d.image);
    ASSERT_TRUE(view.ok());
    std::vector<float> valid;
    for (int r = 0; r < view->rows; ++r)
      for (int c = 40; c < view->cols; ++c) {
        const float v = view->at<float>(r, c);
        if (std::isfinite(v)) valid.push_back(v);
      }
    ASSERT_FALSE(valid.empty());
    std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(valid.size() / 2), valid.end());
    median_disparity = valid[valid.size() / 2];
  }, seconds(30)), 1u) << "the good pair after the bad ones produced no disparity";
  EXPECT_NEAR(median_disparity, 8.0F, 0.25F);

  // Health counts every rejection on the topic it came in on.
  bus::Reader<msg::Health> health(participant_, runtime::kHealthTopic,
                                  bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState, 16}});
  std::map<std::string, std::uint64_t> rejected;
  test::waitUntil([&] {
    health.take([&](const msg::Health& h) {
      if (std::string_view(h.service) != "farsight-stereo") return;
      for (const auto& tp : bus::view(h.topics)) rejected[std::string(bus::view(tp.topic))] = tp.rejected;
    });
    return rejected["rt/stereo/test/right/image_rect_color"] >= 3 && rejected["rt/stereo/test/right/camera_info"] >= 1;
  }, seconds(10));
  EXPECT_EQ(rejected["rt/stereo/test/right/image_rect_color"], 3u);  // size, encoding, baseline
  EXPECT_EQ(rejected["rt/stereo/test/right/camera_info"], 1u);       // NaN
  const std::string log = stereo.log();
  EXPECT_NE(log.find("differ in size"), std::string::npos) << log;
  EXPECT_NE(log.find("stereo needs 8-bit images"), std::string::npos) << log;
  EXPECT_NE(log.find("baseline"), std::string::npos) << log;
  EXPECT_NE(log.find("non-finite"), std::string::npos) << log;
  EXPECT_TRUE(stereo.running());
}

}  // namespace
}  // namespace farsight

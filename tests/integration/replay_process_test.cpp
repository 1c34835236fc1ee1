// farsight-replay as a real process on the real data of shared/data: the
// Middlebury scenes reach farsight-stereo as stereo pairs and come back as
// disparities; ORFD frames arrive as image, depth, camera_info and cloud; a
// broken file is reported with its path and replay goes on.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/point_cloud.hpp"
#include "tests/support/binary_path.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight {
namespace {

using std::chrono::seconds;
namespace fs = std::filesystem;

using test::dataDir;

class ReplayProcessTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (!HasFailure()) return;
    for (auto* p : {replay_.get(), stereo_.get()}) {
      if (p != nullptr) std::cerr << "log:\n" << p->log();
    }
  }
  std::vector<std::string> domainArgs() const { return {"--domain", std::to_string(domain_.id())}; }

  test::TestDomain domain_;
  bus::Participant participant_{bus::ParticipantOptions{domain_.id(), "replay_process_test"}};
  std::unique_ptr<test::ChildProcess> replay_, stereo_;
};

TEST_F(ReplayProcessTest, MiddleburyScenesBecomeDisparitiesDownstream) {
  const std::string dataset = dataDir() + "/middlebury2003";
  if (!fs::is_directory(dataset)) GTEST_SKIP() << "no " << dataset << " (shared/data absent)";
  auto args = domainArgs();
  args.insert(args.end(), {"--head", "dataset"});
  stereo_ = std::make_unique<test::ChildProcess>(test::binaryPath("farsight-stereo"), args);
  bus::Reader<msg::DisparityImage> disparity(participant_, topics::stereoDisparity("dataset"),
                                             bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 8}});
  ASSERT_TRUE(disparity.waitForWriters(1, seconds(30)));
  args = domainArgs();
  args.insert(args.end(), {"--dataset", dataset, "--rate", "2"});
  replay_ = std::make_unique<test::ChildProcess>(test::binaryPath("farsight-replay"), args);

  std::vector<std::uint32_t> widths;
  test::takeAtLeast(disparity, 4, [&](const msg::DisparityImage& d) { widths.push_back(d.image.width); }, seconds(60));
  // cones, teddy, tsukuba, venus in name order.
  EXPECT_EQ(widths, (std::vector<std::uint32_t>{450, 450, 384, 434}));
  EXPECT_EQ(replay_->wait(seconds(20)), 0);  // ends by itself after the last frame
}

TEST_F(ReplayProcessTest, OrfdFramesArriveAsImageDepthAndCloud) {
  const std::string dataset = dataDir() + "/orfd";
  if (!fs::is_directory(dataset)) GTEST_SKIP() << "no " << dataset << " (shared/data absent)";
  const bus::ReaderOptions qos{bus::QosOptions{bus::QosProfile::kSensor, 8}};
  bus::Reader<msg::PointCloud2> points(participant_, "rgbd/points", qos);
  bus::Reader<msg::CameraInfo> info(participant_, "rgbd/camera_info", qos);
  bus::Reader<msg::Image> depth(participant_, "rgbd/depth", qos);
  auto args = domainArgs();
  args.insert(args.end(), {"--dataset", dataset, "--rate", "10"});
  replay_ = std::make_unique<test::ChildProcess>(test::binaryPath("farsight-replay"), args);
  ASSERT_TRUE(points.waitForWriters(1, seconds(30)));
  std::size_t clouds = 0;
  double fx = 0;
  std::string depth_encoding;
  test::takeAtLeast(points, 3, [&](const msg::PointCloud2& m) {
    auto cloud = convert::readCloud(m);
    ASSERT_TRUE(cloud.ok());
    EXPECT_GT(cloud->size(), 10000u);  // ~83 % of 1280x720 has depth, every 2nd pixel
    ++clouds;
  }, seconds(30));
  info.take([&](const msg::CameraInfo& m) { fx = m.k[0]; });
  depth.take([&](const msg::Image& m) { depth_encoding = m.encoding; });
  EXPECT_GE(clouds, 3u);
  EXPECT_NEAR(fx, 1487.752825, 1e-6);
  EXPECT_EQ(depth_encoding, "32FC1");
  EXPECT_EQ(replay_->wait(seconds(20)), 0);
}

TEST_F(ReplayProcessTest, BrokenFilesAreReportedAndReplayGoesOn) {
  const fs::path root = fs::path(::testing::TempDir()) / ("replay_broken_" + std::to_string(domain_.id()));
  fs::remove_all(root);
  fs::create_directories(root / "a_broken");
  fs::create_directories(root / "b_missing_right");
  fs::create_directories(root / "c_good");
  std::ofstream(root / "a_broken" / "imL.png") << "not a png";
  std::ofstream(root / "a_broken" / "imR.png") << "not a png";
  cv::Mat image(60, 80, CV_8UC3, cv::Scalar(10, 200, 30));
  cv::imwrite((root / "b_missing_right" / "imL.png").string(), image);
  cv::imwrite((root / "c_good" / "imL.png").string(), image);
  cv::imwrite((root / "c_good" / "imR.png").string(), image);

  bus::Reader<msg::Image> left(participant_, topics::stereoImage("dataset", "left"),
                               bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 8}});
  auto args = domainArgs();
  args.insert(args.end(), {"--dataset", root.string(), "--rate", "5"});
  replay_ = std::make_unique<test::ChildProcess>(test::binaryPath("farsight-replay"), args);
  ASSERT_TRUE(left.waitForWriters(1, seconds(30)));
  EXPECT_EQ(test::takeAtLeast(left, 1, [](const msg::Image& m) { EXPECT_EQ(m.width, 80u); }, seconds(20)), 1u);
  EXPECT_EQ(replay_->wait(seconds(20)), 0);
  const std::string log = replay_->log();
  EXPECT_NE(log.find((root / "a_broken" / "imL.png").string() + ": not a readable image"), std::string::npos) << log;
  EXPECT_NE(log.find((root / "b_missing_right" / "imR.png").string() + ": file not found"), std::string::npos) << log;
  EXPECT_NE(log.find("1 frames published, 2 unreadable"), std::string::npos) << log;
}

TEST_F(ReplayProcessTest, MissingDatasetFolderFailsNamingIt) {
  auto args = domainArgs();
  args.insert(args.end(), {"--dataset", "/nonexistent/dataset"});
  replay_ = std::make_unique<test::ChildProcess>(test::binaryPath("farsight-replay"), args);
  EXPECT_EQ(replay_->wait(seconds(20)), 1);
  EXPECT_NE(replay_->log().find("/nonexistent/dataset: not a folder"), std::string::npos);
}

}  // namespace
}  // namespace farsight

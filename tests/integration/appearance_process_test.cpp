// farsight-appearance (learner h, its default) as a real process over
// loopback DDS. The test plays the stereo head, the geometry service and the
// robot: for a synthetic scene - flat ground of one colour with a box of
// another colour at 6 m, and the same two colours again far beyond stereo
// range (ground out to 40 m, a wall at 25 m) - it publishes the camera's
// transform, the pose estimate, camera_info, the ground plane, rgb8 images,
// 32FC1 disparity within 12 m only and the geometry cells under the near
// points (ground cells low cost, the box's lethal). It checks the cost image
// (far pixels of the box's colour >= 128, far ground < 128, the sky above
// the horizon's margin 255) and the
// appearance CostGrid (the far wall's cells beyond 15 m high, the far
// ground's low), and that malformed input (an image of an unsupported
// encoding, a disparity image of the wrong size) is reported in the log while
// later good frames are still answered.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/camera_info.hpp"
#include "common/convert/image.hpp"
#include "common/convert/pose.hpp"
#include "common/convert/transforms.hpp"
#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"
#include "common/learn/model_io.hpp"
#include "common/runtime/clock.hpp"
#include "services/appearance/core/frame_assembly.hpp"
#include "services/appearance/dds/appearance_messages.hpp"
#include "services/geometry/core/cell_classifier.hpp"
#include "services/geometry/dds/geometry_messages.hpp"
#include "tests/support/binary_path.hpp"
#include "tests/support/shell_command.hpp"
#include "tests/support/level_camera.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// The camera: 320 x 240, f = 400 px, 1 m above base_link, looking along x,
// level; the robot stands at the origin of map. Stereo baseline 0.2 m.
constexpr int kWidth = 320, kHeight = 240;
constexpr double kFocalPx = 400.0, kCx = 160.0, kCy = 120.0;
constexpr double kCameraHeightM = 1.0, kBaselineM = 0.2;
constexpr double kNearRangeM = 12.0;  // disparity only this far (the service's near_range_m)
constexpr double kResolutionM = 0.2;  // geometry cells
// The near box (base_link / map [m]): front face x = 6.1, side face y = -0.7,
// 1.2 m tall. Its faces are inside its cells, so no ground point shares a box cell
// except a sliver in front of the face.
constexpr double kBoxX0 = 6.1, kBoxX1 = 6.5, kBoxY0 = -1.9, kBoxY1 = -0.7, kBoxTop = 1.2;
// The far wall: face x = 25 m, y in [3, 8] m, 2 m tall (left of the box, not hidden by it).
constexpr double kWallX = 25.0, kWallY0 = 3.0, kWallY1 = 8.0, kWallTop = 2.0;
constexpr double kObstacleDepthM = 1.0;  // placement.obstacle_depth_m: a high cell also marks this far behind it
// Colours (RGB).
const cv::Vec3b kGroundRgb(100, 120, 70), kObstacleRgb(170, 50, 40), kSkyRgb(140, 180, 230);

enum class Surface : std::uint8_t { kSky, kGround, kBox, kWall };

struct Scene {
  cv::Mat rgb;        // CV_8UC3
  cv::Mat depth_m;    // CV_64F optical depth (= forward distance), NaN for sky
  cv::Mat surface;    // CV_8U Surface
};

// Ray-casts every pixel (u, v) as the service reads them back: the optical
// ray (u - cx, v - cy, f) / f; in base_link x = depth, y = -depth (u - cx) / f,
// z = h - depth (v - cy) / f.
Scene renderScene() {
  Scene s{cv::Mat(kHeight, kWidth, CV_8UC3), cv::Mat(kHeight, kWidth, CV_64F), cv::Mat(kHeight, kWidth, CV_8U)};
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double a = -(u - kCx) / kFocalPx, b = -(v - kCy) / kFocalPx;  // y and z per metre of depth
      double best = std::numeric_limits<double>::infinity();
      Surface hit = Surface::kSky;
      const auto consider = [&](double t, Surface what) {
        if (t > 0.0 && t < best) {
          best = t;
          hit = what;
        }
      };
      if (b < 0.0) consider(kCameraHeightM / -b, Surface::kGround);
      const auto onBox = [&](double t) {
        const double y = a * t, z = kCameraHeightM + b * t;
        return t >= kBoxX0 - 1e-9 && t <= kBoxX1 && y >= kBoxY0 && y <= kBoxY1 + 1e-9 && z >= 0.0 && z <= kBoxTop;
      };
      if (onBox(kBoxX0)) consider(kBoxX0, Surface::kBox);
      if (a < 0.0 && onBox(kBoxY1 / a)) consider(kBoxY1 / a, Surface::kBox);
      const double wy = a * kWallX, wz = kCameraHeightM + b * kWallX;
      if (wy >= kWallY0 && wy <= kWallY1 && wz >= 0.0 && wz <= kWallTop) consider(kWallX, Surface::kWall);
      s.surface.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(hit);
      s.depth_m.at<double>(v, u) = hit == Surface::kSky ? std::numeric_limits<double>::quiet_NaN() : best;
      s.rgb.at<cv::Vec3b>(v, u) = hit == Surface::kSky ? kSkyRgb : hit == Surface::kGround ? kGroundRgb : kObstacleRgb;
    }
  }
  return s;
}

// Disparity f b / Z where the depth is within the near range, 0 (none) beyond.
cv::Mat disparityOf(const Scene& s) {
  cv::Mat d(kHeight, kWidth, CV_32F, cv::Scalar(0.0F));
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double z = s.depth_m.at<double>(v, u);
      if (std::isfinite(z) && z <= kNearRangeM) d.at<float>(v, u) = static_cast<float>(kFocalPx * kBaselineM / z);
    }
  }
  return d;
}

// H's 8 cell features (kCellFeatureNames order) of flat ground (no point
// above it) and of a 1.2 m obstacle (55 of its 60 points above the ground);
// the shipped geometry MLP rates them low and lethal (checked).
geometry::CellFeatures groundFeatures() { return {0.02F, 1.0F, 40.0F, 0.0F, 0.9F, 0.0F, 0.01F, 0.0F}; }
geometry::CellFeatures obstacleFeatures() { return {1.2F, 80.0F, 60.0F, 55.0F, 0.95F, 0.6F, 0.35F, 92.0F}; }

// How far pixel (u, v)'s ray rises above the level camera's horizon [deg].
double elevationDeg(int u, int v) {
  return std::atan2(kCy - v, std::hypot(kFocalPx, u - kCx)) * 180.0 / M_PI;
}

bool inBoxCell(const grid::CellIndex& c) {
  const Eigen::Vector2d p = grid::cellCenter(c, kResolutionM);
  const double h = 0.5 * kResolutionM;
  return p.x() + h > kBoxX0 && p.x() - h < kBoxX1 && p.y() + h > kBoxY0 && p.y() - h < kBoxY1;
}

// The geometry service's cells for the frame: every cell of the near range
// in view, box cells lethal.
std::vector<geometry::ClassifiedCell> nearCells() {
  std::vector<geometry::ClassifiedCell> cells;
  for (int ix = 0; ix <= static_cast<int>(kNearRangeM / kResolutionM) + 1; ++ix) {
    for (int iy = -40; iy <= 40; ++iy) {
      geometry::ClassifiedCell c;
      c.record.cell = {ix, iy};
      const bool box = inBoxCell(c.record.cell);
      c.record.features = box ? obstacleFeatures() : groundFeatures();
      c.record.point_count = 20;
      c.record.confidence = 0.9F;
      c.activations = box ? std::array<float, 4>{0, 0, 0, 1} : std::array<float, 4>{1, 0, 0, 0};
      c.cost = box ? grid::kCostLethal : grid::kCostLow;
      c.lethal = box;
      cells.push_back(c);
    }
  }
  return cells;
}

struct Grid {
  std::map<std::pair<int, int>, std::uint8_t> cost;  // known cells only
};

class AppearanceProcessTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (HasFailure() && appearance_) std::cerr << "farsight-appearance log:\n" << appearance_->log();
    // A clean stop, so the service's readers leave the bus at once: after a
    // SIGKILL this test's reliable writers would linger on their unacknowledged samples.
    if (appearance_ && appearance_->running()) {
      appearance_->signal(SIGTERM);
      (void)appearance_->wait(seconds(10));
    }
  }
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/appearance_" + std::to_string(domain_.id());
    std::filesystem::remove_all(dir_);  // nothing of an earlier run on this domain
    std::filesystem::create_directories(dir_);
    scene_ = renderScene();
    disparity_ = disparityOf(scene_);
  }
  // learner: the service's `learner`; empty: its default.
  void start(const std::string& learner = "h") {
    const std::string config = dir_ + "/appearance.yaml";
    std::ofstream(config) << "heads: [left]\n" << (learner.empty() ? "" : "learner: " + learner + "\n")
                          << "near_range_m: " << kNearRangeM
                          << "\nplacement: {max_range_m: 40, obstacle_depth_m: " << kObstacleDepthM
                          << "}\nruntime: {health_period_ms: 200}\nrecord_frames_dir: " << dir_ << "/recorded\n";
    appearance_ = std::make_unique<test::ChildProcess>(
        test::binaryPath("farsight-appearance"),
        std::vector<std::string>{"--domain", std::to_string(domain_.id()), "--config", config},
        std::vector<std::string>{}, dir_ + "/appearance.log");
    ASSERT_TRUE(cells_.waitForReaders(1, seconds(30))) << "farsight-appearance never subscribed to the cells";
    ASSERT_TRUE(image_.waitForReaders(1, seconds(30)));
    ASSERT_TRUE(disparity_writer_.waitForReaders(1, seconds(30)));
    ASSERT_TRUE(info_.waitForReaders(1, seconds(30)));
    ASSERT_TRUE(pose_.waitForReaders(1, seconds(30)));
    ASSERT_TRUE(cost_image_.waitForWriters(1, seconds(30)));
    ASSERT_TRUE(grid_reader_.waitForWriters(1, seconds(30)));
    // The camera kCameraHeightM above the control point, looking along x, not tilted; flat ground.
    ASSERT_TRUE(test::publishLevelCamera(tf_, plane_, kCameraHeightM, base_link_, optical_frame_));
    // Both reached the service before any frame: a first frame without the
    // plane would be learnt without it (the frame-file test needs it in every frame).
    ASSERT_TRUE(tf_.waitForAcks(seconds(10)).ok());
    ASSERT_TRUE(plane_.waitForAcks(seconds(10)).ok());
  }

  // Sends the frame at stamp_s: pose and camera_info first, then the image
  // (`encoding` of `rgb`), the disparity and the cells.
  void send(double stamp_s, const cv::Mat& rgb, const std::string& encoding, const cv::Mat& disparity) {
    const msg::Time stamp = runtime::toTime(stamp_s);
    msg::PoseStamped pose{};
    pose.header.stamp = stamp;
    pose.header.frame_id = bus::borrow(map_);
    pose.pose = convert::toMsg(Eigen::Isometry3d::Identity());
    EXPECT_TRUE(pose_.write(pose).ok());
    std::vector<double> distortion;
    const convert::RectifiedCamera camera{kWidth, kHeight, kFocalPx, kFocalPx, kCx, kCy, 0.0};
    EXPECT_TRUE(info_.write(convert::toCameraInfoMsg(camera, optical_frame_, stamp, distortion)).ok());
    auto image = convert::OutgoingImage::create(rgb, encoding, optical_frame_, stamp);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_TRUE(image_.write(image->message()).ok());
    auto disparity_image = convert::OutgoingImage::create(disparity, "32FC1", optical_frame_, stamp);
    ASSERT_TRUE(disparity_image.ok()) << disparity_image.error().message;
    msg::DisparityImage d{};
    d.header = disparity_image->message().header;
    d.image = disparity_image->message();
    d.f = static_cast<float>(kFocalPx);
    d.t = static_cast<float>(kBaselineM);
    EXPECT_TRUE(disparity_writer_.write(d).ok());
    geometry::CellFeaturesStorage storage;
    EXPECT_TRUE(cells_.write(geometry::toMsg(nearCells(), kResolutionM, Eigen::Isometry3d::Identity(), stamp,
                                             "geometry:left", storage)).ok());
  }
  void sendGood(double stamp_s) { send(stamp_s, scene_.rgb, "rgb8", disparity_); }

  // What the service assembles from the messages send() writes at stamp_s,
  // as a frame file's content: every field through the same message
  // conversions the service applies.
  appearance::StereoFrameInput frameFileInput(double stamp_s) const {
    appearance::StereoFrameInput in;
    in.stamp_s = runtime::toSeconds(runtime::toTime(stamp_s));
    cv::cvtColor(scene_.rgb, in.image_bgr, cv::COLOR_RGB2BGR);
    in.disparity_px = disparity_.clone();
    in.focal_px = static_cast<float>(kFocalPx);
    in.baseline_m = static_cast<float>(kBaselineM);
    std::vector<double> distortion;
    const convert::RectifiedCamera rectified{kWidth, kHeight, kFocalPx, kFocalPx, kCx, kCy, 0.0};
    const auto cam = convert::fromCameraInfoMsg(convert::toCameraInfoMsg(rectified, optical_frame_, runtime::toTime(stamp_s), distortion));
    in.camera = appearance::PinholeCamera{cam.fx, cam.fy, cam.cx, cam.cy, static_cast<int>(cam.width), static_cast<int>(cam.height)};
    in.T_odom_base = *convert::fromMsg(convert::toMsg(Eigen::Isometry3d::Identity()));
    // publishLevelCamera's tf_static, looked up as the service does.
    msg::TransformStamped transform =
        convert::toTransformMsg(test::levelCameraPose(kCameraHeightM), base_link_, optical_frame_, runtime::toTime(0.0));
    msg::TFMessage tf{};
    bus::borrow(tf.transforms, &transform, 1);
    convert::StaticTransforms transforms;
    EXPECT_TRUE(transforms.update(tf).ok());
    in.T_base_camera = *transforms.lookup(base_link_, optical_frame_);
    msg::GroundPlane plane{};
    plane.normal[2] = 1.0;
    plane.valid = true;
    in.ground_base = appearance::groundPlaneFromMsg(plane);
    geometry::CellFeaturesStorage storage;
    const msg::CellFeatures cells = geometry::toMsg(nearCells(), kResolutionM, Eigen::Isometry3d::Identity(),
                                                    runtime::toTime(stamp_s), "geometry:left", storage);
    in.cells = appearance::supervisionCellsFromMsg(cells);
    in.cell_resolution_m = cells.resolution_m;
    return in;
  }

  // Takes what the service published; true once the cost image and the grid of stamp_s are in.
  bool collect(double stamp_s) {
    cost_image_.take([&](const msg::Image& m) {
      EXPECT_EQ(bus::view(m.encoding), "mono8");
      auto view = convert::imageView(m);
      if (view) costs_[runtime::toSeconds(m.header.stamp)] = view->clone();
    });
    grid_reader_.take([&](const msg::CostGrid& m) {
      Grid g;
      const auto cost = bus::view(m.cost);
      const auto flags = bus::view(m.flags);
      for (std::uint32_t j = 0; j < m.height; ++j) {
        for (std::uint32_t i = 0; i < m.width; ++i) {
          const std::size_t k = static_cast<std::size_t>(j) * m.width + i;
          if (k < flags.size() && (flags[k] & farsight_msg_CostGrid_Constants_FLAG_KNOWN) != 0) {
            g.cost[{m.origin_ix + static_cast<int>(i), m.origin_iy + static_cast<int>(j)}] = cost[k];
          }
        }
      }
      EXPECT_FLOAT_EQ(m.resolution_m, 0.2F);
      EXPECT_EQ(bus::view(m.layer), "appearance");
      EXPECT_EQ(bus::view(m.header.frame_id), "map");
      grids_[runtime::toSeconds(m.header.stamp)] = std::move(g);
    });
    return costs_.count(stamp_s) != 0 && grids_.count(stamp_s) != 0;
  }
  // A good frame at stamp_s, sent again if nothing came back within 2 s
  // (the first may have reached the service before its pose did).
  ::testing::AssertionResult answered(double stamp_s) {
    const bool ok = test::waitUntil([&] {
      sendGood(stamp_s);
      return test::waitUntil([&] { return collect(stamp_s); }, seconds(2));
    }, seconds(10));
    if (!ok) return ::testing::AssertionFailure() << "no cost image and grid for the frame at " << stamp_s << " s";
    return ::testing::AssertionSuccess();
  }
  // Until the service's log holds `text` (sending `resend` again every 300 ms:
  // the rejection log is rate-limited per topic).
  bool logged(const std::string& text, const std::function<void()>& resend) {
    return test::waitUntil([&] {
      resend();
      return test::waitUntil([&] { return appearance_->log().find(text) != std::string::npos; }, milliseconds(300));
    }, seconds(10));
  }

  test::TestDomain domain_;
  std::string dir_;
  Scene scene_;
  cv::Mat disparity_;
  bus::Participant participant_{bus::ParticipantOptions{domain_.id(), "appearance_process_test"}};
  const bus::QosOptions state_{bus::QosProfile::kState};
  const bus::QosOptions sensor_{bus::QosProfile::kSensor, 16};
  bus::Writer<msg::TFMessage> tf_{participant_, topics::kTfStatic, state_};
  bus::Writer<msg::PoseStamped> pose_{participant_, topics::kPose, sensor_};
  bus::Writer<msg::GroundPlane> plane_{participant_, topics::stereoGroundPlane("left"), state_};
  bus::Writer<msg::CameraInfo> info_{participant_, topics::stereoCameraInfo("left", "left"), sensor_};
  bus::Writer<msg::Image> image_{participant_, topics::stereoImage("left", "left"), sensor_};
  bus::Writer<msg::DisparityImage> disparity_writer_{participant_, topics::stereoDisparity("left"), sensor_};
  bus::Writer<msg::CellFeatures> cells_{participant_, topics::kGeometryCells, sensor_};
  bus::Reader<msg::Image> cost_image_{participant_, topics::appearanceCostImage("left"),
                                      bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 16}}};
  bus::Reader<msg::CostGrid> grid_reader_{participant_, topics::kAppearanceGrid,
                                          bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 16}}};
  const std::string base_link_ = "base_link";
  const std::string map_ = "map";
  const std::string optical_frame_ = topics::opticalFrame("left", "left");
  std::map<double, cv::Mat> costs_;
  std::map<double, Grid> grids_;
  std::unique_ptr<test::ChildProcess> appearance_;
};

TEST_F(AppearanceProcessTest, NearLabelsPredictTheFarWallAndGround) {
  // The premise: the shipped geometry MLP (which h runs on its bins' mean
  // features) rates the two feature vectors as ground and obstacle.
  auto mlp = learn::loadMlpModel(geometry::defaultGeometryModelPath());
  ASSERT_TRUE(mlp.ok()) << mlp.error().message;
  const auto costOf = [&](const geometry::CellFeatures& f) {
    auto c = mlp->cost(Eigen::Map<const Eigen::VectorXf>(f.data(), 8).cast<double>());
    return c.ok() ? *c : -1.0;
  };
  ASSERT_LT(costOf(groundFeatures()), 60.0) << costOf(groundFeatures());
  ASSERT_GE(costOf(obstacleFeatures()), 200.0) << costOf(obstacleFeatures());

  start();
  for (double t = 1.0; t <= 3.0; t += 1.0) ASSERT_TRUE(answered(t));
  const cv::Mat& cost = costs_.at(3.0);
  ASSERT_EQ(cost.type(), CV_8UC1);
  ASSERT_EQ(cost.rows, kHeight);
  ASSERT_EQ(cost.cols, kWidth);

  // Pixels beyond 15 m: the wall high, the ground low (and predicted).
  int wall = 0, wall_high = 0, ground = 0, ground_low = 0, near_box = 0, near_box_high = 0, sky = 0, sky_high = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const auto s = static_cast<Surface>(scene_.surface.at<std::uint8_t>(v, u));
      const double depth = scene_.depth_m.at<double>(v, u);
      const std::uint8_t c = cost.at<std::uint8_t>(v, u);
      if (s == Surface::kWall) {
        ++wall;
        wall_high += c >= 128;
      } else if (s == Surface::kGround && depth > 15.0) {
        ++ground;
        ground_low += c > 0 && c < 128;
      } else if (s == Surface::kBox) {
        ++near_box;
        near_box_high += c >= 128;
      } else if (s == Surface::kSky && elevationDeg(u, v) > 1.05) {
        ++sky;
        sky_high += c == 255;
      }
    }
  }
  ASSERT_GT(wall, 500);
  ASSERT_GT(ground, 2000);
  EXPECT_GE(wall_high, 0.95 * wall) << wall_high << " of " << wall << " far wall pixels >= 128";
  EXPECT_GE(ground_low, 0.95 * ground) << ground_low << " of " << ground << " far ground pixels in 1..127";
  EXPECT_GE(near_box_high, 0.95 * near_box);
  // The sky more than the prior's default degree above the level camera's
  // horizon, a colour no label taught: not traversable in the image by the
  // horizon prior, and nowhere in the grid (far_ground_high below).
  ASSERT_GT(sky, 10000);
  EXPECT_EQ(sky_high, sky) << sky_high << " of " << sky << " sky pixels above the horizon at 255";

  // The grid: cells beyond 15 m; the wall's high, the ground's low. The wall
  // stands upright on its foot: its lowest pixel row, whose ray meets the
  // ground up to one row's footprint behind the face (25 m); its cells go
  // kObstacleDepthM further back.
  int foot_row = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      if (static_cast<Surface>(scene_.surface.at<std::uint8_t>(v, u)) == Surface::kWall) foot_row = std::max(foot_row, v);
    }
  }
  const double foot_m = kCameraHeightM * kFocalPx / (foot_row - kCy);
  ASSERT_GE(foot_m, kWallX);
  ASSERT_LT(foot_m, kWallX + 2.0);
  const Grid& published = grids_.at(3.0);
  int far_cells = 0, wall_cells_high = 0, far_ground_low = 0, far_ground_high = 0;
  for (const auto& [index, c] : published.cost) {
    const Eigen::Vector2d p = grid::cellCenter({index.first, index.second}, kResolutionM);
    if (p.x() <= 15.0) continue;
    ++far_cells;
    // Placed at the foot's distance along their rays, the wall's pixels spread
    // out laterally by foot_m / kWallX, and their depth behind by as much again.
    const double back_m = foot_m + kObstacleDepthM;
    const bool at_wall = p.x() >= kWallX - 0.4 && p.x() <= back_m + 0.4 && p.y() >= kWallY0 - 0.4 &&
                         p.y() <= kWallY1 * back_m / kWallX + 0.4;
    if (at_wall) {
      wall_cells_high += c >= 128;
    } else {
      far_ground_low += c < 128;
      far_ground_high += c >= 128;
    }
  }
  EXPECT_GT(far_cells, 500);
  // The wall is 5 m wide: 25 cells across.
  EXPECT_GE(wall_cells_high, 20) << "high cells at the far wall";
  EXPECT_GT(far_ground_low, 400);
  EXPECT_EQ(far_ground_high, 0) << "high cells beyond 15 m away from the wall";
}

TEST_F(AppearanceProcessTest, MalformedInputIsLoggedAndLaterFramesAreAnswered) {
  start("");  // the default learner, h+n-cnn: bad input must not reach either member
  EXPECT_TRUE(logged("appearance learner 'h+n-cnn'", [] {}));
  ASSERT_TRUE(answered(1.0));

  // A disparity image of half the size: the frame is refused, named in the log.
  const cv::Mat small(kHeight / 2, kWidth / 2, CV_32F, cv::Scalar(4.0F));
  EXPECT_TRUE(logged("disparity 160x120 and image 320x240 sizes differ", [&] { send(2.0, scene_.rgb, "rgb8", small); }));
  ASSERT_TRUE(appearance_->running());
  ASSERT_TRUE(answered(3.0));

  // An image in an encoding the service does not take.
  cv::Mat grey(kHeight, kWidth, CV_8U, cv::Scalar(90));
  EXPECT_TRUE(logged("appearance needs rgb8 or bgr8 images, got 'mono8'", [&] { send(4.0, grey, "mono8", disparity_); }));
  ASSERT_TRUE(appearance_->running());
  ASSERT_TRUE(answered(5.0));
  (void)collect(5.0);
  EXPECT_EQ(costs_.count(2.0), 0u) << "no cost image for the refused frames";
  EXPECT_EQ(costs_.count(4.0), 0u);
  appearance_->signal(SIGTERM);
  const auto code = appearance_->wait(seconds(10));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << "a clean stop after the bad input";
}

// Issue #37: the evaluation measures what ships. The same three frames go to
// the service over DDS and, as frame files, to `farsight predict appearance`
// with the service's own config file; the last frame's cost images must be
// identical, byte for byte (the default learner, h+n-cnn, learns online from
// all three, so the learners' state must match too).
TEST_F(AppearanceProcessTest, PredictAppearanceGivesTheServicesCostImage) {
  start("");
  const std::string farsight = test::binaryPath("farsight") + " predict appearance --config " + dir_ + "/appearance.yaml";
  std::string frames;
  for (double t = 1.0; t <= 3.0; t += 1.0) {
    ASSERT_TRUE(answered(t));
    const std::string path = dir_ + "/frame_" + std::to_string(static_cast<int>(t)) + ".yml.gz";
    ASSERT_TRUE(appearance::saveStereoFrameInput(frameFileInput(t), path).ok());
    frames += " --frame " + path;
  }
  const std::string out = dir_ + "/predicted.png";
  const test::CommandResult run = test::runShellCommand(farsight + frames + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("learner=h+n-cnn frames=3 ground_plane=valid"), std::string::npos) << run.output;

  const cv::Mat predicted = cv::imread(out, cv::IMREAD_UNCHANGED);
  const cv::Mat& published = costs_.at(3.0);
  ASSERT_EQ(predicted.type(), CV_8UC1);
  ASSERT_EQ(predicted.size(), published.size());
  EXPECT_EQ(cv::countNonZero(predicted != published), 0) << "pixels that differ between the service and the tool";
  // Not vacuous: the image holds both verdicts (far ground low, wall and sky high).
  EXPECT_GT(cv::countNonZero((published > 0) & (published < 128)), 2000);
  EXPECT_GT(cv::countNonZero(published >= 128), 2000);
  // The service's own recording of what it received gives the same image again.
  std::string recorded;
  for (const char* name : {"left_1000.yml.gz", "left_2000.yml.gz", "left_3000.yml.gz"}) {
    ASSERT_TRUE(std::filesystem::exists(dir_ + "/recorded/" + name)) << name;
    recorded += " --frame " + dir_ + "/recorded/" + name;
  }
  const test::CommandResult replayed = test::runShellCommand(farsight + recorded + " --out " + dir_ + "/replayed.png");
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  EXPECT_EQ(cv::countNonZero(cv::imread(dir_ + "/replayed.png", cv::IMREAD_UNCHANGED) != published), 0);

  // And a different frame sequence gives a different image (the test can fail).
  const test::CommandResult once = test::runShellCommand(farsight + " --frame " + dir_ + "/frame_1.yml.gz --out " + dir_ + "/once.png");
  ASSERT_EQ(once.exit_code, 0) << once.output;
  EXPECT_GT(cv::countNonZero(cv::imread(dir_ + "/once.png", cv::IMREAD_UNCHANGED) != published), 0);
}

}  // namespace
}  // namespace farsight

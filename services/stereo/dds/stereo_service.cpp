#include "services/stereo/dds/stereo_service.hpp"

#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/image.hpp"
#include "common/runtime/clock.hpp"
#include "services/stereo/dds/stereo_messages.hpp"

namespace farsight::stereo {
namespace {

// The received image as an owned BGR (or grey) Mat, the core's convention.
cv::Mat toOwnedBgr(const msg::Image& image) {
  auto view = convert::imageView(image);
  if (!view) throw std::runtime_error(view.error().message);
  const std::string_view encoding = bus::view(image.encoding);
  cv::Mat out;
  if (encoding == "rgb8") cv::cvtColor(*view, out, cv::COLOR_RGB2BGR);
  else if (encoding == "rgba8") cv::cvtColor(*view, out, cv::COLOR_RGBA2BGR);
  else if (encoding == "bgra8") cv::cvtColor(*view, out, cv::COLOR_BGRA2BGR);
  else if (encoding == "bgr8" || encoding == "mono8") out = view->clone();
  else throw std::runtime_error("stereo needs 8-bit images (mono8, rgb8, bgr8, rgba8, bgra8), got '" +
                                std::string(encoding) + "'");
  return out;
}

}  // namespace

void StereoServiceConfig::read(const runtime::ConfigReader& c) {
  c.read("head", head);
  c.readInRange("pair_tolerance_s", pair_tolerance_s, 0.0, 1.0);
  c.readInRange("min_depth_m", min_depth_m, 0.05, 100.0);
  c.read("T_base_camera", T_base_camera);
  // A `core:` section starts from the core's own defaults (see defaultCore()).
  if (c.has("core")) core = StereoCoreConfig{};
  readStereoCoreConfig(c.section("core"), core);  // errors name "core.disparity.sgbm.block_size"
  if (head.empty()) c.fail("head", "must not be empty");
  if (!T_base_camera.empty() && T_base_camera.size() != 6) c.fail("T_base_camera", "must be [x, y, z, roll, pitch, yaw]");
}

void StereoService::addOptions(CLI::App& app) {
  app.add_option("--head", head_override_, "Stereo head to serve (topics stereo/<head>/...)");
}

void StereoService::configure(const runtime::ConfigReader& config) {
  config_.read(config);
  if (head_override_) config_.head = *head_override_;
}

Status StereoService::activate(runtime::ServiceContext& context) {
  auto head = StereoHead::create(config_.core);
  if (!head) return head.error();
  head_.emplace(std::move(*head));

  auto& p = context.participant();
  const std::string& h = config_.head;
  const bus::ReaderOptions sensor{bus::QosOptions{bus::QosProfile::kSensor}};
  left_reader_ = std::make_unique<bus::Reader<msg::Image>>(p, topics::stereoImage(h, "left"), sensor);
  right_reader_ = std::make_unique<bus::Reader<msg::Image>>(p, topics::stereoImage(h, "right"), sensor);
  left_info_reader_ = std::make_unique<bus::Reader<msg::CameraInfo>>(p, topics::stereoCameraInfo(h, "left"), sensor);
  right_info_reader_ = std::make_unique<bus::Reader<msg::CameraInfo>>(p, topics::stereoCameraInfo(h, "right"), sensor);
  tf_reader_ = std::make_unique<bus::Reader<msg::TFMessage>>(p, topics::kTfStatic,
                                                             bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState, 16}});
  disparity_writer_ = std::make_unique<bus::Writer<msg::DisparityImage>>(p, topics::stereoDisparity(h));
  points_writer_ = std::make_unique<bus::Writer<msg::PointCloud2>>(p, topics::stereoPoints(h));
  points_full_writer_ = std::make_unique<bus::Writer<msg::PointCloud2>>(p, topics::stereoPointsFull(h));
  ground_writer_ = std::make_unique<bus::Writer<msg::GroundPlane>>(p, topics::stereoGroundPlane(h),
                                                                   bus::QosOptions{bus::QosProfile::kState});

  auto& d = context.dispatcher();
  // Camera info before images within one wake-up: subscription order is drain order.
  auto keep_info = [](std::optional<convert::RectifiedCamera>& slot) {
    return [&slot](const msg::CameraInfo& info) { slot = convert::fromCameraInfoMsg(info); };
  };
  d.subscribe(*tf_reader_, [this](const msg::TFMessage& m) {
    if (Status s = tf_.update(m); !s) throw std::runtime_error(s.error().message);
  });
  d.subscribe(*left_info_reader_, keep_info(left_info_));
  d.subscribe(*right_info_reader_, keep_info(right_info_));
  d.subscribe(*left_reader_, [this](const msg::Image& m) { onImage(m, false); });
  d.subscribe(*right_reader_, [this](const msg::Image& m) { onImage(m, true); });
  spdlog::info("serving head '{}' ({} ground plane)", h,
               config_.core.ground_plane.method == GroundPlaneMethod::kHough ? "Hough + least squares" : "RANSAC wedge");
  return okStatus();
}

void StereoService::onImage(const msg::Image& image, bool right) {
  PendingImage pending;
  pending.bgr = toOwnedBgr(image);
  pending.stamp = image.header.stamp;
  pending.stamp_s = runtime::toSeconds(image.header.stamp);
  pending.frame_id = std::string(bus::view(image.header.frame_id));

  auto& mine = right ? right_ : left_;
  auto& other = right ? left_ : right_;
  const auto partner = std::find_if(other.begin(), other.end(), [&](const PendingImage& p) {
    return std::abs(p.stamp_s - pending.stamp_s) <= config_.pair_tolerance_s;
  });
  if (partner == other.end()) {
    mine.push_back(std::move(pending));
    if (mine.size() <= kMaxPending) return;
    const double dropped = mine.front().stamp_s;
    mine.pop_front();
    throw std::runtime_error("dropped unpaired " + std::string(right ? "right" : "left") + " frame at t=" +
                             std::to_string(dropped) + " s: no partner within " +
                             std::to_string(config_.pair_tolerance_s) + " s");
  }
  PendingImage match = std::move(*partner);
  // Frames older than the pair will not be paired any more.
  const std::size_t stale = static_cast<std::size_t>(partner - other.begin());
  other.erase(other.begin(), partner + 1);
  std::size_t stale_mine = 0;
  while (!mine.empty() && mine.front().stamp_s < pending.stamp_s) {
    mine.pop_front();
    ++stale_mine;
  }
  if (right) processPair(std::move(match), std::move(pending));
  else processPair(std::move(pending), std::move(match));
  if (stale + stale_mine > 0) {
    throw std::runtime_error("dropped " + std::to_string(stale + stale_mine) + " unpaired frame(s) older than t=" +
                             std::to_string(runtime::toSeconds(image.header.stamp)) + " s");
  }
}

void StereoService::processPair(PendingImage left, PendingImage right) {
  if (!left_info_ || !right_info_) throw std::runtime_error("no camera_info for this head yet");
  if (left.bgr.size() != right.bgr.size() || left.bgr.type() != right.bgr.type()) {
    throw std::runtime_error("left and right images differ in size or encoding");
  }
  if (static_cast<std::uint32_t>(left.bgr.cols) != left_info_->width ||
      static_cast<std::uint32_t>(left.bgr.rows) != left_info_->height) {
    throw std::runtime_error("image size " + std::to_string(left.bgr.cols) + "x" + std::to_string(left.bgr.rows) +
                             " differs from camera_info " + std::to_string(left_info_->width) + "x" +
                             std::to_string(left_info_->height));
  }
  auto calibration = calibrationFromCameras(*left_info_, *right_info_, config_.min_depth_m);
  if (!calibration) throw std::runtime_error(calibration.error().message);

  Eigen::Isometry3f T_base_camera;
  if (config_.T_base_camera.size() == 6) {
    const auto& v = config_.T_base_camera;
    T_base_camera = headPoseFromRpy(Eigen::Vector3f(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])),
                                    static_cast<float>(v[3]), static_cast<float>(v[4]), static_cast<float>(v[5]));
  } else {
    const auto T = tf_.lookup("base_link", left.frame_id);
    if (!T) throw std::runtime_error("no transform base_link -> " + left.frame_id + " on tf_static yet");
    T_base_camera = T->cast<float>();
  }

  auto frame = head_->process(left.bgr, right.bgr, *calibration, T_base_camera, left.stamp_s);
  if (!frame) throw std::runtime_error(frame.error().message);
  const StereoPointClouds& clouds = *frame->clouds;

  const std::string base = "base_link";
  msg::Header camera_header{left.stamp, bus::borrow(left.frame_id)};
  msg::Header base_header{left.stamp, bus::borrow(base)};
  // The plane before the cloud: farsight-geometry classifies a cloud with
  // the plane of the same frame, and waits for it otherwise.
  ground_writer_->publish(toMsg(frame->ground_plane, config_.core.ground_plane.method, base_header));
  disparity_writer_->publish(toMsg(frame->disparity.disparity_px, *calibration, camera_header));
  toCloud(clouds.in_range_base, base, left.stamp, near_cloud_);
  points_writer_->publish(near_cloud_.message());
  if (config_.core.point_cloud.build_full) {
    toCloud(clouds.full_base, base, left.stamp, full_cloud_);
    points_full_writer_->publish(full_cloud_.message());
  }
}

}  // namespace farsight::stereo

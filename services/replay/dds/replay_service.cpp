#include "services/replay/dds/replay_service.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/camera_info.hpp"
#include "common/convert/image.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/convert/pose.hpp"
#include "common/runtime/clock.hpp"

namespace farsight::replay {
namespace {

constexpr const char* kRgbdFrame = "rgbd_camera_optical_frame";

msg::CameraInfo cameraInfo(const Intrinsics& k, int width, int height, double tx, const std::string& frame,
                           double stamp_s, std::vector<double>& d) {
  const convert::RectifiedCamera camera{static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height),
                                        k.fx, k.fy, k.cx, k.cy, tx};
  return convert::toCameraInfoMsg(camera, frame, runtime::toTime(stamp_s), d);
}

}  // namespace

void ReplayConfig::read(const runtime::ConfigReader& c) {
  c.read("dataset", dataset);
  c.readInRange("rate_hz", rate_hz, 0.001, 1000.0);
  c.read("loop", loop);
  c.read("head", head);
  c.readInRange("max_depth_m", max_depth_m, 0.1, 1000.0);
  c.readInRange("cloud_stride_px", cloud_stride_px, 1, 64);
  if (head.empty()) c.fail("head", "must not be empty");
}

void ReplayService::addOptions(CLI::App& app) {
  app.add_option("--dataset", dataset_override_, "Dataset folder: Middlebury scene(s) or ORFD sequence(s)");
  app.add_option("--rate", rate_override_, "Frames per second")->check(CLI::Range(0.001, 1000.0));
  app.add_flag("--loop", loop_flag_, "Start over after the last frame");
}

void ReplayService::configure(const runtime::ConfigReader& config) {
  config_.read(config);
  if (dataset_override_) config_.dataset = *dataset_override_;
  if (rate_override_) config_.rate_hz = *rate_override_;
  if (loop_flag_) config_.loop = true;
  if (config_.dataset.empty()) config.fail("dataset", "is required (or --dataset DIR)");
}

Status ReplayService::activate(runtime::ServiceContext& context) {
  context_ = &context;
  auto frames = scanDataset(config_.dataset);
  if (!frames) return frames.error();
  frames_ = std::move(*frames);
  spdlog::info("replaying {} frames from {} at {} Hz", frames_.size(), config_.dataset, config_.rate_hz);

  auto& p = context.participant();
  const auto& h = config_.head;
  left_image_ = std::make_unique<bus::Writer<msg::Image>>(p, topics::stereoImage(h, "left"));
  right_image_ = std::make_unique<bus::Writer<msg::Image>>(p, topics::stereoImage(h, "right"));
  left_info_ = std::make_unique<bus::Writer<msg::CameraInfo>>(p, topics::stereoCameraInfo(h, "left"));
  right_info_ = std::make_unique<bus::Writer<msg::CameraInfo>>(p, topics::stereoCameraInfo(h, "right"));
  rgbd_image_ = std::make_unique<bus::Writer<msg::Image>>(p, "rgbd/image");
  rgbd_depth_ = std::make_unique<bus::Writer<msg::Image>>(p, "rgbd/depth");
  rgbd_info_ = std::make_unique<bus::Writer<msg::CameraInfo>>(p, "rgbd/camera_info");
  rgbd_points_ = std::make_unique<bus::Writer<msg::PointCloud2>>(p, "rgbd/points");
  tf_static_ = std::make_unique<bus::Writer<msg::TFMessage>>(p, topics::kTfStatic,
                                                              bus::QosOptions{bus::QosProfile::kState});

  // The dataset head looks straight ahead from 1 m up: optical z = base x,
  // optical x = -base y, optical y = -base z.
  Eigen::Isometry3d T_base_optical = Eigen::Isometry3d::Identity();
  T_base_optical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_base_optical.translation() = Eigen::Vector3d(0, 0, 1.0);
  static const std::string base = "base_link";
  static std::vector<std::string> children;
  children = {topics::opticalFrame(h, "left"), topics::opticalFrame(h, "right")};
  std::vector<msg::TransformStamped> transforms;
  for (const auto& child : children) transforms.push_back(convert::toTransformMsg(T_base_optical, base, child, msg::Time{}));
  msg::TFMessage tf{};
  bus::borrow(tf.transforms, transforms);
  tf_static_->publish(tf);

  const auto period = std::chrono::milliseconds(std::max<long>(1, std::lround(1000.0 / config_.rate_hz)));
  context.dispatcher().every(period, "replay", [this] { publishNext(); });
  return okStatus();
}

void ReplayService::publishNext() {
  if (next_ >= frames_.size()) {
    if (!config_.loop) {
      spdlog::info("replay finished: {} frames published, {} unreadable", published_, failed_);
      context_->requestShutdown(0);
      frames_.clear();
      next_ = 1;  // nothing more to do until the shutdown lands
      return;
    }
    next_ = 0;
    stamp_offset_s_ += static_cast<double>(frames_.size()) / config_.rate_hz;
  }
  const FrameSource& source = frames_[next_];
  const double stamp = source.kind == FrameKind::kRgbd
                           ? source.stamp_s + stamp_offset_s_
                           : stamp_offset_s_ + static_cast<double>(next_) / config_.rate_hz;
  ++next_;
  if (source.kind == FrameKind::kStereoPair) {
    auto frame = loadStereoPair(source);
    if (!frame) {
      ++failed_;
      spdlog::warn("skipping frame '{}': {}", source.name, frame.error().message);
      return;
    }
    if (frame->nominal_calibration && next_ == 1) {
      spdlog::info("{}: no calibration in the dataset; nominal fx = image width, baseline 0.16 m", source.name);
    }
    publishStereo(*frame, stamp);
  } else {
    auto frame = loadRgbd(source);
    if (!frame) {
      ++failed_;
      spdlog::warn("skipping frame '{}': {}", source.name, frame.error().message);
      return;
    }
    publishRgbd(*frame, stamp);
  }
  ++published_;
}

void ReplayService::publishStereo(const StereoPairFrame& frame, double stamp_s) {
  const std::string left_frame = topics::opticalFrame(config_.head, "left");
  const int w = frame.left_bgr.cols, h = frame.left_bgr.rows;
  std::vector<double> d1, d2;
  Intrinsics right_k = frame.intrinsics;
  right_k.cx += frame.doffs_px;
  left_info_->publish(cameraInfo(frame.intrinsics, w, h, 0.0, left_frame, stamp_s, d1));
  right_info_->publish(cameraInfo(right_k, w, h, -frame.intrinsics.fx * frame.baseline_m, left_frame, stamp_s, d2));
  auto left = convert::OutgoingImage::create(frame.left_bgr, "bgr8", left_frame, runtime::toTime(stamp_s));
  auto right = convert::OutgoingImage::create(frame.right_bgr, "bgr8", left_frame, runtime::toTime(stamp_s));
  if (left && right) {
    left_image_->publish(left->message());
    right_image_->publish(right->message());
  }
}

void ReplayService::publishRgbd(const RgbdFrame& frame, double stamp_s) {
  const std::string optical = kRgbdFrame;
  std::vector<double> d;
  rgbd_info_->publish(cameraInfo(frame.intrinsics, frame.image_bgr.cols, frame.image_bgr.rows, 0.0, optical, stamp_s, d));
  if (auto image = convert::OutgoingImage::create(frame.image_bgr, "bgr8", optical, runtime::toTime(stamp_s))) {
    rgbd_image_->publish(image->message());
  }
  if (auto depth = convert::OutgoingImage::create(frame.depth_m, "32FC1", optical, runtime::toTime(stamp_s))) {
    rgbd_depth_->publish(depth->message());
  }
  const ColouredPoints points = depthToPoints(frame, config_.max_depth_m, config_.cloud_stride_px);
  convert::OutgoingCloud cloud(points.points_camera.size(), points.points_camera.data(), points.rgb.data(), optical,
                               runtime::toTime(stamp_s));
  rgbd_points_->publish(cloud.message());
}

}  // namespace farsight::replay

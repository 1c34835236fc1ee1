#include "services/appearance/dds/appearance_service.hpp"

#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/camera_info.hpp"
#include "common/convert/image.hpp"
#include "common/runtime/clock.hpp"
#include "services/appearance/dds/appearance_messages.hpp"

namespace farsight::appearance {

void AppearanceService::configure(const runtime::ConfigReader& config) {
  config_.read(config);
  auto pipeline = AppearancePipeline::create(config_.pipeline, config.section(config_.pipeline.learner));
  if (!pipeline) {
    config.fail("learner", pipeline.error().message);
    return;
  }
  pipeline_.emplace(std::move(*pipeline));
}

Status AppearanceService::activate(runtime::ServiceContext& context) {
  instance_ = context.instance();
  if (!config_.record_frames_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(config_.record_frames_dir, ec);
    if (ec) return makeError("record_frames_dir " + config_.record_frames_dir + ": " + ec.message());
  }
  auto& p = context.participant();
  const bus::ReaderOptions sensor{bus::QosOptions{bus::QosProfile::kSensor, 8}};
  const bus::QosOptions state{bus::QosProfile::kState};
  cells_reader_ = std::make_unique<bus::Reader<msg::CellFeatures>>(p, topics::kGeometryCells,
                                                                   bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 16}});
  if (config_.pipeline.lethal_from_geometry) {
    threshold_reader_ = std::make_unique<bus::Reader<msg::LethalThreshold>>(p, topics::kLethalThreshold, bus::ReaderOptions{state});
  }
  grid_writer_ = std::make_unique<bus::Writer<msg::CostGrid>>(p, topics::kAppearanceGrid, bus::QosOptions{bus::QosProfile::kSensor, 8});

  auto& d = context.dispatcher();
  frames_ = std::make_unique<frames::RobotFrames>(p, d, spatial::PoseHistory{});
  for (const auto& name : config_.heads) {
    auto head = std::make_unique<Head>();
    head->name = name;
    head->image = std::make_unique<bus::Reader<msg::Image>>(p, topics::stereoImage(name, "left"), sensor);
    head->info = std::make_unique<bus::Reader<msg::CameraInfo>>(p, topics::stereoCameraInfo(name, "left"), sensor);
    head->disparity = std::make_unique<bus::Reader<msg::DisparityImage>>(p, topics::stereoDisparity(name), sensor);
    head->plane = std::make_unique<bus::Reader<msg::GroundPlane>>(p, topics::stereoGroundPlane(name), bus::ReaderOptions{state});
    head->cost_image = std::make_unique<bus::Writer<msg::Image>>(p, topics::appearanceCostImage(name));
    Head& h = *head;
    d.subscribe(*h.info, [&h](const msg::CameraInfo& m) {
      const auto cam = convert::fromCameraInfoMsg(m);
      h.camera = PinholeCamera{cam.fx, cam.fy, cam.cx, cam.cy, static_cast<int>(cam.width), static_cast<int>(cam.height)};
    });
    d.subscribe(*h.plane, [&h](const msg::GroundPlane& m) { h.ground_base = groundPlaneFromMsg(m); });
    d.subscribe(*h.image, [this, &h](const msg::Image& m) {
      auto view = convert::imageView(m);
      if (!view) throw std::runtime_error(view.error().message);
      const std::string_view enc = bus::view(m.encoding);
      cv::Mat bgr;
      if (enc == "rgb8") cv::cvtColor(*view, bgr, cv::COLOR_RGB2BGR);
      else if (enc == "bgr8") bgr = view->clone();
      else throw std::runtime_error("appearance needs rgb8 or bgr8 images, got '" + std::string(enc) + "'");
      input(runtime::toSeconds(m.header.stamp), h.name).bgr = std::move(bgr);
      tryProcess();
    });
    d.subscribe(*h.disparity, [this, &h](const msg::DisparityImage& m) {
      auto view = convert::imageView(m.image);
      if (!view || view->type() != CV_32FC1) throw std::runtime_error("disparity: expected a 32FC1 image");
      HeadInput& in = input(runtime::toSeconds(m.header.stamp), h.name);
      in.disparity = view->clone();
      in.focal_px = m.f;
      in.baseline_m = m.t;
      tryProcess();
    });
    heads_.push_back(std::move(head));
  }
  if (threshold_reader_) {
    d.subscribe(*threshold_reader_, [this](const msg::LethalThreshold& m) {
      const double before = pipeline_->lethalThreshold();
      if (!pipeline_->setLethalThreshold(m.threshold)) {
        throw std::runtime_error("lethal threshold " + std::to_string(m.threshold) + " outside 1-255 ignored");
      }
      if (m.threshold != before) spdlog::info("appearance cells lethal from cost {:.1f} (geometry's threshold)", m.threshold);
    });
  }
  d.subscribe(*cells_reader_, [this](const msg::CellFeatures& m) {
    HeadInput& in = input(runtime::toSeconds(m.header.stamp), headOfCellSource(std::string(bus::view(m.source))));
    in.cells = supervisionCellsFromMsg(m);
    in.cell_resolution_m = m.resolution_m;
    tryProcess();
  });
  spdlog::info("appearance learner '{}' on {} head(s), labels within {} m, predictions to {} m", pipeline_->learner().name(),
               config_.heads.size(), config_.pipeline.near_range_m, config_.pipeline.placement.max_range_m);
  return okStatus();
}

AppearanceService::HeadInput& AppearanceService::input(double stamp_s, const std::string& head) {
  if (pending_.count(stamp_s) == 0 && static_cast<int>(pending_.size()) >= config_.max_pending_frames) {
    const double dropped = pending_.begin()->first;
    pending_.erase(pending_.begin());
    spdlog::warn("dropped the incomplete frame at t={:.3f} s (more than {} pending)", dropped, config_.max_pending_frames);
  }
  return pending_[stamp_s][head];
}

void AppearanceService::tryProcess() {
  // The oldest frame with every head complete is processed, heads in config order.
  for (auto it = pending_.begin(); it != pending_.end(); ++it) {
    bool complete = true;
    for (const auto& h : heads_) {
      const auto in = it->second.find(h->name);
      complete = complete && in != it->second.end() && in->second.complete();
    }
    if (!complete) continue;
    const double stamp_s = it->first;
    auto frame = std::move(it->second);
    pending_.erase(pending_.begin(), std::next(it));
    for (const auto& h : heads_) processHead(*h, frame.at(h->name), stamp_s);
    return;
  }
}

StereoFrameInput AppearanceService::frameInput(const Head& head, HeadInput& in, double stamp_s) const {
  if (!head.camera) throw std::runtime_error("no camera_info for head " + head.name + " yet");
  const auto T_odom_base = frames_->poses().at(stamp_s);
  if (!T_odom_base) throw std::runtime_error("no pose at t=" + std::to_string(stamp_s) + " s");
  const auto T_base_camera = frames_->transforms().lookup("base_link", topics::opticalFrame(head.name, "left"));
  if (!T_base_camera) throw std::runtime_error("no tf_static for head " + head.name + " yet");
  StereoFrameInput frame;
  frame.stamp_s = stamp_s;
  frame.image_bgr = std::move(*in.bgr);
  frame.disparity_px = std::move(*in.disparity);
  frame.focal_px = in.focal_px;
  frame.baseline_m = in.baseline_m;
  frame.camera = *head.camera;
  frame.T_odom_base = *T_odom_base;
  frame.T_base_camera = *T_base_camera;
  frame.ground_base = head.ground_base;
  frame.cells = std::move(*in.cells);
  frame.cell_resolution_m = in.cell_resolution_m;
  return frame;
}

void AppearanceService::processHead(Head& head, HeadInput& in, double stamp_s) {
  const StereoFrameInput input = frameInput(head, in, stamp_s);
  if (!config_.record_frames_dir.empty()) {
    const std::string path = config_.record_frames_dir + "/" + head.name + "_" +
                             std::to_string(std::llround(stamp_s * 1000.0)) + ".yml.gz";
    // A frame that cannot be saved is still processed: recording is for debugging.
    if (Status s = saveStereoFrameInput(input, path); !s) spdlog::warn("record_frames_dir: {}", s.error().message);
  }
  auto frame = assembleStereoFrame(input, config_.pipeline.near_range_m);
  if (!frame) throw std::runtime_error("head " + head.name + ": " + frame.error().message);
  auto result = pipeline_->process(head.name, *frame);
  if (!result) throw std::runtime_error("head " + head.name + ": " + result.error().message);
  if (result->trust_changed) logTrustChange(head, *result);

  auto image = convert::OutgoingImage::create(result->cost_image, "mono8", topics::opticalFrame(head.name, "left"),
                                              runtime::toTime(stamp_s));
  if (!image) throw std::runtime_error(image.error().message);
  head.cost_image->publish(image->message());

  std::vector<convert::GridCell> grid_cells;
  grid_cells.reserve(result->cells.size());
  for (const PlacedCell& c : result->cells) grid_cells.push_back({c.index, c.cost, 0, c.lethal});
  const msg::CostGrid m = convert::toCostGridMsg(grid_cells, config_.pipeline.placement.cell_size_m, runtime::toTime(stamp_s),
                                                 "map", "appearance", instance_ + ":" + head.name, false, grid_storage_);
  grid_writer_->publish(m);
}

void AppearanceService::logTrustChange(const Head& head, const AppearanceResult& result) const {
  const double false_alarm_pct = 100.0 * result.near_check.traversableError();
  if (!result.far_field_trusted) {
    spdlog::info("withholding the far field: head {} calls {:.0f} % of {} near pixels stereo found traversable "
                 "not traversable (> {:.0f} %)",
                 head.name, false_alarm_pct, result.near_check.traversable_predicted,
                 config_.pipeline.max_near_false_alarm_pct);
  } else {
    spdlog::info("publishing the far field again: head {} calls {:.0f} % of {} traversable near pixels not traversable "
                 "({} frames withheld, {} published so far)",
                 head.name, std::isnan(false_alarm_pct) ? 0.0 : false_alarm_pct, result.near_check.traversable_predicted,
                 pipeline_->framesWithheld(), pipeline_->framesPublished());
  }
}

}  // namespace farsight::appearance

#include "services/appearance/dds/appearance_service.hpp"

#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/camera_info.hpp"
#include "common/convert/cost_grid.hpp"
#include "common/convert/image.hpp"
#include "common/convert/pose.hpp"
#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"
#include "common/runtime/clock.hpp"
#include "services/appearance/core/evaluation.hpp"
#include "services/appearance/core/horizon_prior.hpp"
#include "services/appearance/core/learner_factory.hpp"

namespace farsight::appearance {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

void AppearanceServiceConfig::read(const runtime::ConfigReader& c) {
  c.read("heads", heads);
  c.read("learner", learner);
  c.readInRange("near_range_m", near_range_m, 1.0, 100.0);
  c.readInRange("max_pending_frames", max_pending_frames, 1, 1000);
  c.read("lethal_from_geometry", lethal_from_geometry);
  c.readInRange("lethal_from_cost", lethal_from_cost, 0, 255);
  c.readInRange("max_near_false_alarm_pct", max_near_false_alarm_pct, 0.0, 100.0);
  c.readInRange("near_min_pixels", near_min_pixels, 1, 10'000'000);
  horizon_prior.read(c.section("horizon_prior"));
  placement.read(c.section("placement"));
  fusion.read(c.section("fusion"));
  if (heads.empty()) c.fail("heads", "at least one head is needed");
  if (Status s = placement.validate(); !s) c.fail("placement", s.error().message);
  if (Status s = fusion.validate(); !s) c.fail("fusion", s.error().message);
  if (Status s = horizon_prior.validate(); !s) c.fail("horizon_prior", s.error().message);
}

void AppearanceService::configure(const runtime::ConfigReader& config) {
  config_.read(config);
  // The N learners' stereo labels end where the cells' supervision does, unless their section says otherwise.
  auto learner = makeAppearanceLearner(config_.learner, config.section(config_.learner), LearnerContext{config_.near_range_m});
  if (!learner) {
    config.fail("learner", learner.error().message);
    return;
  }
  learner_ = std::move(*learner);
  fusion_ = CellFusion(config_.fusion);
}

Status AppearanceService::activate(runtime::ServiceContext& context) {
  instance_ = context.instance();
  auto& p = context.participant();
  const bus::ReaderOptions sensor{bus::QosOptions{bus::QosProfile::kSensor, 8}};
  const bus::QosOptions state{bus::QosProfile::kState};
  cells_reader_ = std::make_unique<bus::Reader<msg::CellFeatures>>(p, topics::kGeometryCells,
                                                                   bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 16}});
  lethal_threshold_ = config_.lethal_from_cost;
  if (config_.lethal_from_geometry) {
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
    d.subscribe(*h.plane, [&h](const msg::GroundPlane& m) { h.ground_base = m; });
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
      if (!(m.threshold >= 1.0f && m.threshold <= 255.0f)) {
        throw std::runtime_error("lethal threshold " + std::to_string(m.threshold) + " outside 1-255 ignored");
      }
      if (m.threshold != lethal_threshold_) spdlog::info("appearance cells lethal from cost {:.1f} (geometry's threshold)", m.threshold);
      lethal_threshold_ = m.threshold;
    });
  }
  d.subscribe(*cells_reader_, [this](const msg::CellFeatures& m) {
    const std::string source(bus::view(m.source));
    const auto colon = source.rfind(':');
    const std::string head = colon == std::string::npos ? source : source.substr(colon + 1);
    HeadInput& in = input(runtime::toSeconds(m.header.stamp), head);
    const auto cells = bus::view(m.cells);
    in.cells = std::vector<msg::Cell>(cells.begin(), cells.end());
    in.cell_resolution_m = m.resolution_m;
    tryProcess();
  });
  spdlog::info("appearance learner '{}' on {} head(s), labels within {} m, predictions to {} m", learner_->name(),
               config_.heads.size(), config_.near_range_m, config_.placement.max_range_m);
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

bool AppearanceService::farFieldTrusted(Head& head, const AppearanceFrame& frame, const cv::Mat& cost) {
  auto near = scoreAgainstLabels(frame.label_cost, cost);
  if (!near) throw std::runtime_error(near.error().message);
  const double false_alarm_pct = 100.0 * near->traversableError();
  // Too few traversable labels (or none predicted): no evidence, publish.
  const bool withhold = near->traversable_predicted >= config_.near_min_pixels &&
                        false_alarm_pct > config_.max_near_false_alarm_pct;
  if (withhold != head.withholding) {
    if (withhold) {
      spdlog::info("withholding the far field: head {} calls {:.0f} % of {} near pixels stereo found traversable "
                   "not traversable (> {:.0f} %)",
                   head.name, false_alarm_pct, near->traversable_predicted, config_.max_near_false_alarm_pct);
    } else {
      spdlog::info("publishing the far field again: head {} calls {:.0f} % of {} traversable near pixels not traversable "
                   "({} frames withheld, {} published so far)",
                   head.name, std::isnan(false_alarm_pct) ? 0.0 : false_alarm_pct, near->traversable_predicted, frames_withheld_,
                   frames_published_);
    }
    head.withholding = withhold;
  }
  ++(withhold ? frames_withheld_ : frames_published_);
  return !withhold;
}

void AppearanceService::processHead(Head& head, HeadInput& in, double stamp_s) {
  if (!head.camera) throw std::runtime_error("no camera_info for head " + head.name + " yet");
  const auto T_odom_base = frames_->poses().at(stamp_s);
  if (!T_odom_base) throw std::runtime_error("no pose at t=" + std::to_string(stamp_s) + " s");
  const auto T_base_camera = frames_->transforms().lookup("base_link", topics::opticalFrame(head.name, "left"));
  if (!T_base_camera) throw std::runtime_error("no tf_static for head " + head.name + " yet");
  const cv::Mat& bgr = *in.bgr;
  const cv::Mat& disparity = *in.disparity;
  if (disparity.size() != bgr.size()) throw std::runtime_error("disparity and image sizes differ on head " + head.name);

  AppearanceFrame frame;
  frame.stamp_s = stamp_s;
  frame.image_bgr = bgr;
  frame.camera = *head.camera;
  frame.T_odom_camera = *T_odom_base * *T_base_camera;
  frame.stereo_baseline_m = in.baseline_m;
  if (head.ground_base && head.ground_base->valid) {
    // n_b . (R p_c + t) + d = (R^T n_b) . p_c + (n_b . t + d)
    const Eigen::Vector3d n_b(head.ground_base->normal[0], head.ground_base->normal[1], head.ground_base->normal[2]);
    frame.ground.normal = T_base_camera->linear().transpose() * n_b;
    frame.ground.offset_m = head.ground_base->offset_m + n_b.dot(T_base_camera->translation());
    frame.ground.valid = frame.ground.normal.allFinite() && std::isfinite(frame.ground.offset_m);
  }

  // Per-pixel 3-D from the disparity; labels and features from the geometry
  // cell under each point within the near range.
  std::unordered_map<grid::CellIndex, const msg::Cell*, grid::CellIndexHash> geometry_cells;
  for (const auto& c : *in.cells) geometry_cells.emplace(grid::CellIndex{c.ix, c.iy}, &c);
  frame.points_camera.create(bgr.size(), CV_32FC3);
  frame.label_cost = cv::Mat::zeros(bgr.size(), CV_8U);
  frame.cell_features.create(bgr.size(), CV_32FC(8));  // continuous; cv::Scalar has only 4 channels for setTo
  std::fill_n(frame.cell_features.ptr<float>(), frame.cell_features.total() * 8, kNaN);
  const PinholeCamera& cam = frame.camera;
  const double fb = in.focal_px * in.baseline_m;
  const double near_sq = config_.near_range_m * config_.near_range_m;
  for (int v = 0; v < bgr.rows; ++v) {
    const auto* d_row = disparity.ptr<float>(v);
    auto* p_row = frame.points_camera.ptr<cv::Vec3f>(v);
    auto* l_row = frame.label_cost.ptr<std::uint8_t>(v);
    auto* f_row = frame.cell_features.ptr<float>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      const float d = d_row[u];
      if (!(d > 0.0f) || !std::isfinite(d)) {
        p_row[u] = cv::Vec3f(kNaN, kNaN, kNaN);
        continue;
      }
      const double z = fb / d;
      const Eigen::Vector3d p((u - cam.cx) * z / cam.fx, (v - cam.cy) * z / cam.fy, z);
      p_row[u] = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      if (p.squaredNorm() > near_sq) continue;
      const Eigen::Vector3d p_odom = frame.T_odom_camera * p;
      const auto it = geometry_cells.find(grid::cellOf(p_odom.x(), p_odom.y(), in.cell_resolution_m));
      if (it == geometry_cells.end()) continue;
      l_row[u] = std::max<std::uint8_t>(1, it->second->cost);
      std::copy(std::begin(it->second->features), std::end(it->second->features), f_row + 8 * u);
    }
  }

  learner_->learn(frame);
  const cv::Mat cost = learner_->predict(frame);

  convert::OutgoingImage image = [&] {
    const cv::Mat shown = withHorizonPrior(frame, cost, config_.horizon_prior);
    auto out = convert::OutgoingImage::create(shown, "mono8", topics::opticalFrame(head.name, "left"),
                                              runtime::toTime(stamp_s));
    if (!out) throw std::runtime_error(out.error().message);
    return std::move(*out);
  }();
  (void)head.cost_image->write(image.message());

  // A withheld frame still gets its CostGrid, empty: lock-step consumers
  // (the map's frame_sources) count one grid per head frame.
  std::vector<CostCell> placed_cells;
  if (farFieldTrusted(head, frame, cost)) {
    auto placed = rasteriseCosts(frame, cost, config_.placement);
    if (!placed) throw std::runtime_error(placed.error().message);
    placed_cells =
        fusion_.fuse(std::move(*placed), frame.T_odom_camera.translation().head<2>(), config_.placement.cell_size_m, stamp_s);
  }
  std::vector<convert::GridCell> grid_cells;
  grid_cells.reserve(placed_cells.size());
  for (const auto& c : placed_cells) {
    const bool lethal = lethal_threshold_ > 0.0 && c.cost >= lethal_threshold_;
    // Cost 255 is lethal on H's scale wherever it is read (the map does): a
    // cell not flagged lethal tops out at 254.
    const std::uint8_t published = lethal ? c.cost : std::min<std::uint8_t>(c.cost, grid::kCostLethal - 1);
    grid_cells.push_back({c.index, published, 0, lethal});
  }
  const msg::CostGrid m = convert::toCostGridMsg(grid_cells, config_.placement.cell_size_m, runtime::toTime(stamp_s), "map",
                                                 "appearance", instance_ + ":" + head.name, false, grid_storage_);
  (void)grid_writer_->write(m);
}

}  // namespace farsight::appearance

#include "services/geometry/dds/geometry_service.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/convert/pose.hpp"
#include "common/files/atomic_file.hpp"
#include "common/runtime/clock.hpp"

namespace farsight::geometry {


void GeometryServiceConfig::read(const runtime::ConfigReader& c) {
  c.read("heads", heads);
  c.read("model_path", model_path);
  c.read("state_path", state_path);
  c.readInRange("max_pose_gap_s", max_pose_gap_s, 0.001, 5.0);
  core.read(c.section("core"));
  const auto l = c.section("lethal");
  l.readInRange("initial_threshold", lethal.initial_threshold, 0.0, 255.0);
  l.readInRange("floor", lethal.floor, 0.0, 255.0);
  l.readInRange("margin", lethal.margin, 0.0, 255.0);
  l.readInRange("bumper_front_m", lethal.bumper_front_m, -5.0, 5.0);
  l.readInRange("reach_ahead_m", lethal.reach_ahead_m, 0.0, 5.0);
  l.readInRange("depth_behind_m", lethal.depth_behind_m, 0.0, 5.0);
  l.readInRange("half_width_m", lethal.half_width_m, 0.0, 5.0);
  l.readInRange("contact_radius_m", lethal.contact_radius_m, 0.0, 5.0);
  l.readInRange("history_s", lethal.history_s, 0.0, 3600.0);
  lethal.resolution_m = core.resolution_m;
  if (heads.empty()) c.fail("heads", "at least one head is needed");
  if (Status s = lethal.validate(); !s) c.fail("lethal", s.error().message);
}

void GeometryService::configure(const runtime::ConfigReader& config) { config_.read(config); }

Status GeometryService::activate(runtime::ServiceContext& context) {
  instance_ = context.instance();
  auto processor = GeometryFrameProcessor::create(config_.core);
  if (!processor) return processor.error();
  processor_.emplace(std::move(*processor));

  const std::string model_path = config_.model_path.empty() ? defaultGeometryModelPath() : config_.model_path;
  auto classifier = CellClassifier::load(model_path);
  if (!classifier) return makeError("model_path: " + classifier.error().message);
  classifier_.emplace(std::move(*classifier));

  std::optional<LethalThresholdState> restored;
  if (!config_.state_path.empty() && std::filesystem::exists(config_.state_path)) {
    std::ifstream in(config_.state_path);
    std::stringstream text;
    text << in.rdbuf();
    if (auto s = LethalThresholdState::fromYaml(text.str())) {
      restored = *s;
      spdlog::info("restored the lethal threshold {:.1f} from {}", s->threshold, config_.state_path);
    } else {
      spdlog::warn("ignoring {}: {}", config_.state_path, s.error().message);
    }
  }
  auto lethal = LethalThreshold::create(config_.lethal, restored);
  if (!lethal) return lethal.error();
  lethal_.emplace(std::move(*lethal));

  auto& p = context.participant();
  const bus::ReaderOptions sensor{bus::QosOptions{bus::QosProfile::kSensor, 4}};
  const bus::QosOptions state{bus::QosProfile::kState};
  bumper_reader_ = std::make_unique<bus::Reader<msg::BumperEvent>>(p, topics::kBumper,
                                                                   bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kEvent}});
  cells_writer_ = std::make_unique<bus::Writer<msg::CellFeatures>>(p, topics::kGeometryCells, bus::QosOptions{bus::QosProfile::kSensor, 8});
  grid_writer_ = std::make_unique<bus::Writer<msg::CostGrid>>(p, topics::kGeometryLocalCostmap);
  threshold_writer_ = std::make_unique<bus::Writer<msg::LethalThreshold>>(p, topics::kLethalThreshold, state);

  auto& d = context.dispatcher();
  // Poses and transforms before clouds within one wake-up (subscription order is drain order).
  frames_ = std::make_unique<frames::RobotFrames>(p, d, spatial::PoseHistory(10.0, config_.max_pose_gap_s));
  for (const auto& name : config_.heads) {
    auto head = std::make_unique<Head>();
    head->name = name;
    head->optical_frame = topics::opticalFrame(name, "left");
    head->points = std::make_unique<bus::Reader<msg::PointCloud2>>(p, topics::stereoPoints(name), sensor);
    head->plane_reader = std::make_unique<bus::Reader<msg::GroundPlane>>(p, topics::stereoGroundPlane(name),
                                                                         bus::ReaderOptions{state});
    Head& h = *head;
    d.subscribe(*h.plane_reader, [this, &h](const msg::GroundPlane& m) { onPlane(h, m); });
    d.subscribe(*h.points, [this, &h](const msg::PointCloud2& m) { onPoints(h, m); });
    heads_.push_back(std::move(head));
  }
  d.subscribe(*bumper_reader_, [this](const msg::BumperEvent& m) { onBumper(m); });
  publishThreshold(0.0);
  spdlog::info("classifying cells of {} head(s) with {} ({} inputs, {} hidden); lethal threshold {:.1f} (floor {:.1f})",
               config_.heads.size(), model_path, classifier_->model().input_names.size(),
               classifier_->model().mlp.hiddenCount(),
               lethal_->threshold(), config_.lethal.floor);
  return okStatus();
}

void GeometryService::onPoints(Head& head, const msg::PointCloud2& cloud) {
  const double stamp_s = runtime::toSeconds(cloud.header.stamp);
  const std::string_view frame = bus::view(cloud.header.frame_id);
  if (frame != "base_link") throw std::runtime_error("points in '" + std::string(frame) + "', expected base_link");
  const auto T_odom_base = frames_->poses().at(stamp_s);
  if (!T_odom_base) throw std::runtime_error("no pose at the cloud's stamp " + std::to_string(stamp_s) + " s");
  const auto T_base_camera = frames_->transforms().lookup("base_link", head.optical_frame);
  if (!T_base_camera) throw std::runtime_error("no transform base_link -> " + head.optical_frame + " on tf_static yet");

  std::size_t skipped = 0;
  auto points = convert::readCloud(cloud, &skipped);
  if (!points) throw std::runtime_error(points.error().message);
  // An earlier cloud still waiting for its plane goes with the latest one
  // (what it reports must not cost this cloud).
  if (head.pending) {
    try {
      classifyPending(head);
    } catch (const std::exception& e) {
      spdlog::warn("stereo/{}/points: {}", head.name, e.what());
    }
  }
  Head::PendingCloud& pending = head.pending.emplace();
  pending.stamp = cloud.header.stamp;
  pending.T_odom_base = *T_odom_base;
  pending.T_base_camera = *T_base_camera;
  pending.skipped = skipped;
  const Eigen::Isometry3f T = T_odom_base->cast<float>();
  pending.points_odom.reserve(points->size());
  for (const auto& q : *points) pending.points_odom.push_back(T * q.position);
  if (head.plane && runtime::toSeconds(head.plane->header.stamp) == stamp_s) classifyPending(head);
}

void GeometryService::onPlane(Head& head, const msg::GroundPlane& plane) {
  head.plane = plane;
  if (head.pending && runtime::toSeconds(head.pending->stamp) == runtime::toSeconds(plane.header.stamp)) {
    classifyPending(head);
  }
}

void GeometryService::classifyPending(Head& head) {
  Head::PendingCloud cloud = std::move(*head.pending);
  head.pending.reset();
  const double stamp_s = runtime::toSeconds(cloud.stamp);
  GeometryFrameInput input;
  input.points_odom = cloud.points_odom;
  input.T_odom_base = cloud.T_odom_base.cast<float>();
  input.T_odom_camera = (cloud.T_odom_base * cloud.T_base_camera).cast<float>();
  input.stamp_s = stamp_s;
  if (head.plane) input.ground_plane_odom = planeInOdom(*head.plane, cloud.T_odom_base);
  if (Status s = processor_->process(input, frame_); !s) throw std::runtime_error(s.error().message);

  if (Status s = classifyCells(frame_.cells, stamp_s, *classifier_, *lethal_, classes_, classified_); !s) {
    throw std::runtime_error("classifier: " + s.error().message);
  }
  // One message per head frame, even with no cells: the map counts frames.
  const std::string source = instance_ + ":" + head.name;
  cells_writer_->publish(toMsg(classified_, config_.core.resolution_m, cloud.T_odom_base, cloud.stamp,
                                   source, cells_storage_));
  grid_writer_->publish(toCostGrid(classified_, config_.core.resolution_m, cloud.stamp, source, grid_storage_));
  if (cloud.skipped > 0 || frame_.counters.non_finite > 0) {
    throw std::runtime_error(std::to_string(cloud.skipped + frame_.counters.non_finite) +
                             " non-finite point(s) dropped from stereo/" + head.name + "/points");
  }
}

void GeometryService::onBumper(const msg::BumperEvent& event) {
  if (!event.pressed) return;
  // The cells live in map, placed with the pose estimate; the event's own
  // robot_pose is odometry (odom), which drifts from it. So the contact is
  // placed with the pose estimate at the event's stamp, like the cells were.
  const double stamp_s = runtime::toSeconds(event.header.stamp);
  const auto T_odom_base = frames_->poses().at(stamp_s);
  if (!T_odom_base) throw std::runtime_error("bumper: no pose estimate at the event's stamp " + std::to_string(stamp_s) + " s");
  BumperContact contact;
  contact.stamp_s = stamp_s;
  contact.T_odom_base = *T_odom_base;
  contact.contact_odom = *T_odom_base * Eigen::Vector3d(event.contact_point.x, event.contact_point.y, event.contact_point.z);
  const BlameResult blame = lethal_->onBumper(contact);
  if (blame.found) {
    last_blamed_ = std::to_string(blame.culprit.ix) + "," + std::to_string(blame.culprit.iy) +
                   " cost=" + std::to_string(static_cast<int>(std::lround(blame.culprit_cost)));
  }
  spdlog::info("bumper hit at t={:.2f} s: {} of {} candidate cell(s); threshold {:.1f} -> {:.1f}", contact.stamp_s,
               blame.found ? "blamed " + last_blamed_ : std::string("no remembered cell"), blame.candidates,
               blame.threshold_before, blame.threshold_after);
  publishThreshold(contact.stamp_s);
  persistThreshold();
}

void GeometryService::publishThreshold(double stamp_s) {
  msg::LethalThreshold m{};
  m.header.stamp = runtime::toTime(stamp_s);
  static const std::string odom = "map";
  m.header.frame_id = bus::borrow(odom);
  m.source = bus::borrow(instance_);
  m.threshold = static_cast<float>(lethal_->threshold());
  m.floor = static_cast<float>(config_.lethal.floor);
  m.bumper_hits = static_cast<std::uint32_t>(lethal_->state().bumper_events);
  m.last_blamed = bus::borrow(last_blamed_);
  threshold_writer_->publish(m);
}

void GeometryService::persistThreshold() const {
  if (config_.state_path.empty()) return;
  if (Status s = files::writeFileAtomic(config_.state_path, lethal_->state().toYaml()); !s) {
    spdlog::warn("lethal threshold not persisted: {}", s.error().message);
  }
}

}  // namespace farsight::geometry

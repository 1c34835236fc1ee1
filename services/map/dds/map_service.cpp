#include "services/map/dds/map_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/convert/pose.hpp"
#include "common/runtime/clock.hpp"
#include "services/map/core/publish_window.hpp"

namespace farsight::map {
namespace {

const std::string kMapFrame = "map";

GeometryFrame toGeometryFrame(const msg::CellFeatures& m) {
  GeometryFrame frame;
  frame.stamp_s = runtime::toSeconds(m.header.stamp);
  const auto cells = bus::view(m.cells);
  frame.cells.reserve(cells.size());
  for (const msg::Cell& c : cells) {
    frame.cells.push_back({CellIndex{c.ix, c.iy}, c.cost, c.lethal, c.features[0], c.confidence});
  }
  return frame;
}

CostPatch toPatch(const msg::CostGrid& m) {
  CostPatch patch;
  patch.stamp_s = runtime::toSeconds(m.header.stamp);
  patch.origin = {m.origin_ix, m.origin_iy};
  patch.width = static_cast<std::int32_t>(m.width);
  patch.height = static_cast<std::int32_t>(m.height);
  const auto cost = bus::view(m.cost);
  const auto flags = bus::view(m.flags);
  patch.cost.assign(cost.begin(), cost.end());
  patch.flags.assign(flags.begin(), flags.end());
  return patch;
}

msg::Pose originPose(const Eigen::Vector2d& xy) {
  msg::Pose p{};
  p.position.x = xy.x();
  p.position.y = xy.y();
  p.orientation.w = 1.0;
  return p;
}

}  // namespace

void MapServiceConfig::read(const runtime::ConfigReader& c) {
  readMapCoreConfig(c, core);
  c.read("heads", heads);
  c.read("layers_enabled", layers_enabled);
  c.read("frame_sources", frame_sources);
  c.readInRange("publish_rate_hz", publish_rate_hz, 0.01, 100.0);
  c.readInRange("octomap_rate_hz", octomap_rate_hz, 0.0, 100.0);
  c.readInRange("window_m", window_m, 0.0, 10000.0);
  c.readInRange("bumper_radius_m", bumper_radius_m, 0.0, 5.0);
  for (const auto& l : layers_enabled) {
    if (l != "stereo" && l != "appearance" && l != "bumper") {
      c.fail("layers_enabled", "unknown layer '" + l + "' (stereo, appearance, bumper)");
    }
  }
}

bool MapServiceConfig::uses(const std::string& layer) const {
  return std::find(layers_enabled.begin(), layers_enabled.end(), layer) != layers_enabled.end();
}

void MapService::configure(const runtime::ConfigReader& config) { config_.read(config); }

Status MapService::activate(runtime::ServiceContext& context) {
  auto store = SnapshotStore::open(config_.core.snapshots);
  if (!store) return store.error();
  snapshots_.emplace(std::move(*store));
  auto restore = snapshots_->restoreNewest(config_.core.layers, config_.core.octree);
  if (restore.map) {
    layers_.emplace(std::move(restore.map->layers));
    octree_.emplace(std::move(restore.map->octree));
    latest_stamp_s_ = restore.map->info.stamp_s;
    spdlog::info("{}", restore.report.describe());
  } else {
    if (!restore.report.skipped.empty()) spdlog::warn("{}", restore.report.describe());
    auto layers = LayeredMap::create(config_.core.layers);
    if (!layers) return layers.error();
    layers_.emplace(std::move(*layers));
    auto octree = GlobalMap::create(config_.core.octree);
    if (!octree) return octree.error();
    octree_.emplace(std::move(*octree));
    spdlog::info("starting with an empty map (no snapshot in {})", config_.core.snapshots.directory);
  }

  barrier_ = FrameBarrier(config_.frame_sources);

  auto& p = context.participant();
  const bus::QosOptions state{bus::QosProfile::kState};
  const bus::ReaderOptions inputs{bus::QosOptions{bus::QosProfile::kSensor, 16}};
  cells_reader_ = std::make_unique<bus::Reader<msg::CellFeatures>>(p, topics::kGeometryCells, inputs);
  appearance_reader_ = std::make_unique<bus::Reader<msg::CostGrid>>(p, topics::kAppearanceGrid, inputs);
  bumper_reader_ = std::make_unique<bus::Reader<msg::BumperEvent>>(
      p, topics::kBumper, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kEvent}});
  map_writer_ = std::make_unique<bus::Writer<msg::OccupancyGrid>>(p, topics::kMap, state);
  costmap_writer_ = std::make_unique<bus::Writer<msg::Costmap>>(p, topics::kGlobalCostmap, state);
  octomap_writer_ = std::make_unique<bus::Writer<msg::Octomap>>(p, topics::kOctomap, state);
  tiles_writer_ = std::make_unique<bus::Writer<msg::CostGrid>>(p, topics::kMapTiles, bus::QosOptions{bus::QosProfile::kSensor, 64});

  auto& d = context.dispatcher();
  frames_ = std::make_unique<frames::RobotFrames>(
      p, d, spatial::PoseHistory{},
      [this](double, const Eigen::Isometry3d& T_map_base) { robot_xy_ = T_map_base.translation().head<2>(); });
  for (const auto& head : config_.heads) {
    points_readers_.push_back(std::make_unique<bus::Reader<msg::PointCloud2>>(p, topics::stereoPoints(head), inputs));
    d.subscribe(*points_readers_.back(), [this, head](const msg::PointCloud2& m) { onPoints(head, m); });
  }
  d.subscribe(*cells_reader_, [this](const msg::CellFeatures& m) { onCells(m); });
  if (config_.uses("appearance")) {
    d.subscribe(*appearance_reader_, [this](const msg::CostGrid& m) { onAppearance(m); });
  }
  if (config_.uses("bumper")) d.subscribe(*bumper_reader_, [this](const msg::BumperEvent& m) { onBumper(m); });
  if (config_.frame_sources.empty()) {
    d.every(std::chrono::milliseconds(static_cast<long>(1000.0 / config_.publish_rate_hz)), "publish", [this] { publish(latest_stamp_s_); });
  }
  if (config_.octomap_rate_hz > 0.0) {
    d.every(std::chrono::milliseconds(static_cast<long>(1000.0 / config_.octomap_rate_hz)), "octomap",
            [this] { publishOctomap(latest_stamp_s_); });
  }
  spdlog::info("map: layers [{}], {}", fmt::join(config_.layers_enabled, ", "),
               config_.frame_sources.empty() ? fmt::format("publishing at {} Hz", config_.publish_rate_hz)
                                             : fmt::format("publishing once per frame of [{}]",
                                                           fmt::join(config_.frame_sources, ", ")));
  return okStatus();
}

void MapService::onCells(const msg::CellFeatures& m) {
  const double stamp_s = runtime::toSeconds(m.header.stamp);
  const std::string source(bus::view(m.source));
  if (std::abs(m.resolution_m - config_.core.layers.resolution_m) > 1e-6) {
    frameInput(source, stamp_s);  // the frame still counts as delivered
    throw std::runtime_error("cells from " + source + " at resolution " + std::to_string(m.resolution_m) +
                             " m, the map's is " + std::to_string(config_.core.layers.resolution_m) + " m");
  }
  latest_stamp_s_ = std::max(latest_stamp_s_, stamp_s);
  if (config_.uses("stereo")) frameInput(source, stamp_s, toGeometryFrame(m));
  else frameInput(source, stamp_s);
}

void MapService::onAppearance(const msg::CostGrid& m) {
  const double stamp_s = runtime::toSeconds(m.header.stamp);
  const std::string source(bus::view(m.source));
  const bool resolution_ok = std::abs(m.resolution_m - config_.core.layers.resolution_m) <= 1e-6;
  const bool size_ok = m.cost._length == static_cast<std::size_t>(m.width) * m.height && m.flags._length == m.cost._length;
  latest_stamp_s_ = std::max(latest_stamp_s_, stamp_s);
  if (resolution_ok && size_ok) frameInput(source, stamp_s, toPatch(m));
  else frameInput(source, stamp_s);
  if (!resolution_ok) throw std::runtime_error("appearance grid from " + source + " at another resolution");
  if (!size_ok) throw std::runtime_error("appearance grid from " + source + ": cost/flags sizes do not match width x height");
}

void MapService::apply(const std::string& source, const LayerInput& input) {
  if (const auto* frame = std::get_if<GeometryFrame>(&input)) {
    auto stats = layers_->addGeometry(*frame);
    if (!stats) {
      spdlog::warn("cells from {} not applied: {}", source, stats.error().message);
    } else if (stats->rejected > 0) {
      spdlog::debug("{} cell(s) from {} rejected (non-finite or confidence outside 0-1)", stats->rejected, source);
    }
  } else if (const auto* patch = std::get_if<CostPatch>(&input)) {
    auto written = layers_->addAppearance(*patch);
    if (!written) spdlog::warn("appearance grid from {} not applied: {}", source, written.error().message);
  }
}

void MapService::onPoints(const std::string& head, const msg::PointCloud2& m) {
  const double stamp_s = runtime::toSeconds(m.header.stamp);
  const auto T_odom_base = frames_->poses().at(stamp_s);
  if (!T_odom_base) throw std::runtime_error("no pose at the stamp of stereo/" + head + "/points");
  const auto T_base_camera = frames_->transforms().lookup("base_link", topics::opticalFrame(head, "left"));
  if (!T_base_camera) throw std::runtime_error("no tf_static for head " + head + " yet");
  auto points = convert::readCloud(m);
  if (!points) throw std::runtime_error(points.error().message);
  points_map_.clear();
  const Eigen::Isometry3f T = T_odom_base->cast<float>();
  for (const auto& q : *points) points_map_.push_back(T * q.position);
  const Eigen::Vector3f origin = (*T_odom_base * *T_base_camera).translation().cast<float>();
  auto stats = octree_->insertCloud(points_map_, origin);
  if (!stats) throw std::runtime_error(stats.error().message);
}

void MapService::onBumper(const msg::BumperEvent& m) {
  if (!m.pressed) return;
  // Placed with the pose estimate at the hit, like the cells (the event's
  // robot_pose is odometry, which drifts from it). Applied at once, in
  // lock-step too: the LiP layer's cells only ever become lethal, so the
  // order of inputs does not change the result.
  const double stamp_s = runtime::toSeconds(m.header.stamp);
  const auto T_map_base = frames_->poses().at(stamp_s);
  if (!T_map_base) throw std::runtime_error("bumper: no pose estimate at the hit's stamp " + std::to_string(stamp_s) + " s");
  const Eigen::Vector3d contact = *T_map_base * Eigen::Vector3d(m.contact_point.x, m.contact_point.y, m.contact_point.z);
  if (!contact.allFinite()) throw std::runtime_error("bumper: contact point is not finite");
  const CostPatch patch = lethalDisc(contact.head<2>(), config_.bumper_radius_m, config_.core.layers.resolution_m, stamp_s);
  auto written = layers_->addLip(patch);
  if (!written) throw std::runtime_error("bumper: " + written.error().message);
  spdlog::info("bumper hit at ({:.2f}, {:.2f}): {} cell(s) marked lethal", contact.x(), contact.y(), *written);
}

void MapService::frameInput(const std::string& source, double stamp_s, std::optional<LayerInput> input) {
  FrameBarrier::Released released = barrier_.deliver(source, stamp_s, std::move(input));
  if (released.given_up) {
    spdlog::warn("frame {:.3f} s never completed (no input from {}); applying what it has", released.given_up->first,
                 fmt::join(released.given_up->second, ", "));
  }
  for (const auto& [from, layer_input] : released.inputs) apply(from, layer_input);
  if (released.completed) publish(stamp_s);
}

void MapService::publish(double stamp_s) {
  layers_->update(stamp_s);
  const CellBounds window = publishWindow(*layers_, robot_xy_, config_.window_m);
  const msg::Time stamp = runtime::toTime(stamp_s);
  const Eigen::Vector2d origin = window.empty() ? robot_xy_ : layers_->windowOrigin(window);
  const auto res = static_cast<float>(config_.core.layers.resolution_m);

  std::vector<std::int8_t> occupancy = window.empty() ? std::vector<std::int8_t>{} : layers_->occupancyGrid(window);
  msg::OccupancyGrid grid{};
  grid.header.stamp = stamp;
  grid.header.frame_id = bus::borrow(kMapFrame);
  grid.info.map_load_time = stamp;
  grid.info.resolution = res;
  grid.info.width = static_cast<std::uint32_t>(window.width());
  grid.info.height = static_cast<std::uint32_t>(window.height());
  grid.info.origin = originPose(origin);
  bus::borrow(grid.data, occupancy);
  map_writer_->publish(grid);

  std::vector<std::uint8_t> costs = window.empty() ? std::vector<std::uint8_t>{} : layers_->nav2Costmap(window);
  static const std::string kLayer = "master";
  msg::Costmap costmap{};
  costmap.header = grid.header;
  costmap.metadata.map_load_time = stamp;
  costmap.metadata.update_time = stamp;
  costmap.metadata.layer = bus::borrow(kLayer);
  costmap.metadata.resolution = res;
  costmap.metadata.size_x = grid.info.width;
  costmap.metadata.size_y = grid.info.height;
  costmap.metadata.origin = grid.info.origin;
  bus::borrow(costmap.data, costs);
  costmap_writer_->publish(costmap);

  static const std::string kMerged = "merged", kSource = "map";
  for (const CostTile& tile : layers_->takeChangedTiles()) {
    msg::CostGrid m{};
    m.header = grid.header;
    m.layer = bus::borrow(kMerged);
    m.source = bus::borrow(kSource);
    m.resolution_m = res;
    m.origin_ix = tile.origin.ix;
    m.origin_iy = tile.origin.iy;
    m.width = static_cast<std::uint32_t>(tile.width);
    m.height = static_cast<std::uint32_t>(tile.height);
    bus::borrow(m.cost, tile.cost);
    bus::borrow(m.flags, tile.flags);
    tiles_writer_->publish(m);
  }
  snapshotIfDue(stamp_s);
}

void MapService::publishOctomap(double stamp_s) {
  const std::vector<std::int8_t> data = octree_->binaryMessageData();
  static const std::string kId = "OcTree";
  msg::Octomap m{};
  m.header.stamp = runtime::toTime(stamp_s);
  m.header.frame_id = bus::borrow(kMapFrame);
  m.binary = true;
  m.id = bus::borrow(kId);
  m.resolution = octree_->resolution();
  bus::borrow(m.data, data);
  octomap_writer_->publish(m);
}

void MapService::snapshotIfDue(double stamp_s) {
  if (!snapshots_->due(stamp_s)) return;
  auto info = snapshots_->write(*layers_, *octree_, stamp_s);
  if (!info) {
    spdlog::warn("snapshot not written: {}", info.error().message);
    return;
  }
  spdlog::debug("snapshot {} at t={:.1f} s", info->metadata_path, stamp_s);
}

void MapService::shutdown() {
  if (!layers_ || !octree_ || !snapshots_) return;
  if (auto info = snapshots_->write(*layers_, *octree_, latest_stamp_s_); info) {
    spdlog::info("final snapshot {}", info->metadata_path);
  } else {
    spdlog::warn("final snapshot not written: {}", info.error().message);
  }
}

}  // namespace farsight::map

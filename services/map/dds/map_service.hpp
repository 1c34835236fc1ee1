#pragma once
// farsight-map: the robot's world model, what planners subscribe to.
// Inputs: geometry cells (stereo layer, H's confidence rule), appearance cost
// grids, stereo clouds (into the OctoMap), bumper hits (the LiP layer: what
// the robot felt is lethal there, kept). Outputs: rt/map (OccupancyGrid),
// rt/global_costmap/costmap (Nav2 Costmap), rt/octomap_binary, and CostGrid
// tiles of what changed. Periodic snapshots; the newest valid one is
// restored on start.
//
// Everything is in `map`, placed with the robot's pose estimate (rt/pose:
// GPS/INS on a LAGR robot, the simulator's estimate here), not with wheel
// odometry: odometry drifts without bound and carries no pitch or roll,
// which would misplace every stereo point on a slope.
//
// Config (YAML, every key optional): the map core's sections (layers, octree,
// snapshots, export; services/map/core/map_config.hpp) and
//   heads: [left, right]         clouds inserted into the OctoMap
//   layers_enabled: [stereo, appearance, bumper]   inputs used (the stereo-only baseline drops appearance).
//                                bumper: a hit marks the cells within bumper_radius_m of the
//                                contact lethal in the LiP layer, for good. Stereo often
//                                cannot see what the robot ran into (too close, or too low for
//                                the classifier), and a planner that is not told drives into
//                                it again. J's LiP learns from these hits; until farsight-slip
//                                publishes a LiP grid, the hits themselves are its content.
//   bumper_radius_m: 0.3         cells whose centre is this close to the contact point
//   frame_sources: []            publish once every listed source ("geometry:left", ...)
//                                delivered a frame's stamp (lock-step runs); empty: at publish_rate_hz.
//                                A frame's inputs are held until then and applied in this
//                                order, whatever order they arrive in: the stereo layer's
//                                confidence ties and the appearance layer's overwrites of
//                                cells both heads see then do not depend on which head's
//                                message came first, so a stepped run repeats.
//   publish_rate_hz: 2           costmap / map / tiles rate when frame_sources is empty
//   octomap_rate_hz: 0.5         rt/octomap_binary rate
//   window_m: 0                  publish a window this wide around the robot (0: all known cells)
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/bus/reader.hpp"
#include "common/bus/writer.hpp"
#include "common/robot_frames/robot_frames.hpp"
#include "common/runtime/service.hpp"
#include "services/map/core/frame_barrier.hpp"
#include "services/map/core/global_map.hpp"
#include "services/map/core/layered_map.hpp"
#include "services/map/core/map_config.hpp"
#include "services/map/core/snapshot_store.hpp"

namespace farsight::map {

struct MapServiceConfig {
  MapCoreConfig core;
  std::vector<std::string> heads{"left", "right"};
  std::vector<std::string> layers_enabled{"stereo", "appearance", "bumper"};
  double bumper_radius_m = 0.3;
  std::vector<std::string> frame_sources;
  double publish_rate_hz = 2.0;
  double octomap_rate_hz = 0.5;
  double window_m = 0.0;

  void read(const runtime::ConfigReader& reader);
  bool uses(const std::string& layer) const;
};

class MapService final : public runtime::Service {
 public:
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;
  void shutdown() override;

 private:
  void onCells(const msg::CellFeatures& m);
  void onAppearance(const msg::CostGrid& m);
  void onPoints(const std::string& head, const msg::PointCloud2& m);
  void onBumper(const msg::BumperEvent& m);
  // Counts `source` as delivered for stamp_s, with its input if any, and
  // applies what the frame barrier releases (at once without frame_sources);
  // publishes when a frame completed.
  void frameInput(const std::string& source, double stamp_s, std::optional<LayerInput> input = std::nullopt);
  void apply(const std::string& source, const LayerInput& input);  // errors are logged with the source
  void publish(double stamp_s);
  void publishOctomap(double stamp_s);
  void snapshotIfDue(double stamp_s);

  MapServiceConfig config_;
  std::optional<LayeredMap> layers_;
  std::optional<GlobalMap> octree_;
  std::optional<SnapshotStore> snapshots_;
  double latest_stamp_s_ = 0.0;
  Eigen::Vector2d robot_xy_ = Eigen::Vector2d::Zero();
  FrameBarrier barrier_;  // over frame_sources

  std::unique_ptr<bus::Reader<msg::CellFeatures>> cells_reader_;
  std::unique_ptr<bus::Reader<msg::CostGrid>> appearance_reader_;
  std::unique_ptr<bus::Reader<msg::BumperEvent>> bumper_reader_;
  std::unique_ptr<frames::RobotFrames> frames_;  // the robot's pose estimate (map), tf_static
  std::vector<std::unique_ptr<bus::Reader<msg::PointCloud2>>> points_readers_;
  std::unique_ptr<bus::Writer<msg::OccupancyGrid>> map_writer_;
  std::unique_ptr<bus::Writer<msg::Costmap>> costmap_writer_;
  std::unique_ptr<bus::Writer<msg::Octomap>> octomap_writer_;
  std::unique_ptr<bus::Writer<msg::CostGrid>> tiles_writer_;
  std::vector<Eigen::Vector3f> points_map_;
};

}  // namespace farsight::map

#pragma once
// farsight-geometry: stereo points -> per-cell features, class activations,
// cost, lethal flag and confidence (H §II.A, J Lf3D), published as
// CellFeatures batches (one per head frame) and a local CostGrid.
//
// Config (YAML, every key optional):
//   heads: [left, right]          stereo heads whose points/ground plane it reads
//   model_path: <file>            geometry MLP (farsight train geometry); default: the shipped model
//   state_path: <file>            lethal threshold persisted here across restarts ("" = not persisted)
//   core: {...}                   GeometryConfig (services/geometry/core/geometry_config.hpp)
//   lethal: {initial_threshold, floor, margin, ...}   LethalThresholdConfig
//   max_pose_gap_s: 0.25          the pose estimate (rt/pose, map) must cover a frame's stamp within this
// Cells are indexed in `map` (the frame of the pose estimate; see farsight-map).
// Each cloud is classified with the ground plane of its own frame (same
// stamp), which farsight-stereo sends just before it; a cloud that arrives
// first waits for it. A source that sends no planes gets each cloud
// classified with the last plane when the next cloud arrives: one frame late.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/bus/reader.hpp"
#include "common/bus/writer.hpp"
#include "common/robot_frames/robot_frames.hpp"
#include "common/runtime/service.hpp"
#include "services/geometry/core/cell_classifier.hpp"
#include "services/geometry/core/geometry_frame_processor.hpp"
#include "services/geometry/core/lethal_threshold.hpp"
#include "services/geometry/dds/geometry_messages.hpp"

namespace farsight::geometry {

struct GeometryServiceConfig {
  std::vector<std::string> heads{"left", "right"};
  std::string model_path;  // empty: defaultGeometryModelPath()
  std::string state_path;
  GeometryConfig core;
  LethalThresholdConfig lethal;
  double max_pose_gap_s = 0.25;

  void read(const runtime::ConfigReader& reader);
};

class GeometryService final : public runtime::Service {
 public:
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;

 private:
  struct Head {
    std::string name;
    std::string optical_frame;
    std::unique_ptr<bus::Reader<msg::PointCloud2>> points;
    std::unique_ptr<bus::Reader<msg::GroundPlane>> plane_reader;
    std::optional<msg::GroundPlane> plane;  // the latest
    // A cloud whose frame's plane has not arrived yet (the two topics'
    // samples may arrive in either order). Classified when that plane
    // arrives, or, with the latest plane, when the next cloud does: so each
    // cloud is classified with its own frame's plane whatever the arrival
    // order, and a stepped run repeats.
    struct PendingCloud {
      msg::Time stamp{};
      Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
      Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
      std::vector<Eigen::Vector3f> points_odom;
      std::size_t skipped = 0;  // non-finite points the reader dropped
    };
    std::optional<PendingCloud> pending;
  };
  void onPoints(Head& head, const msg::PointCloud2& cloud);
  void onPlane(Head& head, const msg::GroundPlane& plane);
  // Classifies head.pending (with head.plane if any) and publishes its cells.
  void classifyPending(Head& head);
  void onBumper(const msg::BumperEvent& event);
  void publishThreshold(double stamp_s);
  void persistThreshold() const;

  GeometryServiceConfig config_;
  std::optional<GeometryFrameProcessor> processor_;
  std::optional<CellClassifier> classifier_;
  std::optional<LethalThreshold> lethal_;
  std::vector<std::unique_ptr<Head>> heads_;
  std::unique_ptr<frames::RobotFrames> frames_;  // the robot's pose estimate (map), tf_static
  std::unique_ptr<bus::Reader<msg::BumperEvent>> bumper_reader_;
  std::unique_ptr<bus::Writer<msg::CellFeatures>> cells_writer_;
  std::unique_ptr<bus::Writer<msg::CostGrid>> grid_writer_;
  std::unique_ptr<bus::Writer<msg::LethalThreshold>> threshold_writer_;
  std::string instance_;

  // Per-frame buffers, reused.
  GeometryFrameOutput frame_;
  std::vector<CellClass> classes_;
  std::vector<ClassifiedCell> classified_;
  CellFeaturesStorage cells_storage_;
  convert::CostGridStorage grid_storage_;
  std::string last_blamed_;
};

}  // namespace farsight::geometry

#pragma once
// farsight-appearance: the DDS adapter around AppearancePipeline
// (services/appearance/core/appearance_pipeline.hpp, which holds the
// algorithm and documents its keys). It gathers each stamp's inputs per head
// - the left image, disparity, camera_info, ground plane, the geometry
// classifier's cells, the pose estimate and tf_static - converts them to a
// StereoFrameInput, runs the pipeline on every head of the oldest complete
// stamp in head order (so runs repeat exactly), and publishes each head's
// cost image and CostGrid. A withheld frame still gets its CostGrid, empty:
// lock-step consumers (the map's frame_sources) count one grid per head frame.
//
// Config: AppearanceServiceConfig (appearance_service_config.hpp).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/bus/reader.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/cost_grid.hpp"
#include "common/robot_frames/robot_frames.hpp"
#include "common/runtime/service.hpp"
#include "services/appearance/core/appearance_pipeline.hpp"
#include "services/appearance/core/appearance_service_config.hpp"
#include "services/appearance/core/frame_assembly.hpp"

namespace farsight::appearance {

class AppearanceService final : public runtime::Service {
 public:
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;

 private:
  // One head's messages of one stamp, until all have arrived.
  struct HeadInput {
    std::optional<cv::Mat> bgr;
    std::optional<cv::Mat> disparity;  // CV_32F
    double focal_px = 0.0, baseline_m = 0.0;  // the disparity's f and t
    std::optional<std::vector<SupervisionCell>> cells;
    double cell_resolution_m = 0.2;
    bool complete() const { return bgr && disparity && cells; }
  };
  struct Head {
    std::string name;
    std::unique_ptr<bus::Reader<msg::Image>> image;
    std::unique_ptr<bus::Reader<msg::CameraInfo>> info;
    std::unique_ptr<bus::Reader<msg::DisparityImage>> disparity;
    std::unique_ptr<bus::Reader<msg::GroundPlane>> plane;
    std::unique_ptr<bus::Writer<msg::Image>> cost_image;
    std::optional<PinholeCamera> camera;
    std::optional<BaseGroundPlane> ground_base;  // the latest valid plane
  };
  HeadInput& input(double stamp_s, const std::string& head);
  void tryProcess();
  // The head's inputs as the pipeline's frame input; throws naming what is missing.
  StereoFrameInput frameInput(const Head& head, HeadInput& in, double stamp_s) const;
  void processHead(Head& head, HeadInput& in, double stamp_s);
  void logTrustChange(const Head& head, const AppearanceResult& result) const;

  AppearanceServiceConfig config_;
  std::optional<AppearancePipeline> pipeline_;
  std::vector<std::unique_ptr<Head>> heads_;
  std::map<double, std::map<std::string, HeadInput>> pending_;  // stamp -> head -> input
  std::unique_ptr<bus::Reader<msg::CellFeatures>> cells_reader_;
  std::unique_ptr<bus::Reader<msg::LethalThreshold>> threshold_reader_;
  std::unique_ptr<frames::RobotFrames> frames_;  // the robot's pose estimate, tf_static
  std::unique_ptr<bus::Writer<msg::CostGrid>> grid_writer_;
  convert::CostGridStorage grid_storage_;  // reused per frame
  std::string instance_;
};

}  // namespace farsight::appearance

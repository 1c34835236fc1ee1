#pragma once
// farsight-replay --dataset DIR: publishes real recorded data on the same
// topics the simulator uses, so every downstream service runs on it
// unchanged:
//  - a Middlebury pair as one stereo head `head` (default "dataset"):
//    stereo/<head>/{left,right}/image_rect_color (bgr8), .../camera_info, and
//    tf_static base_link -> the head's optical frames;
//  - an ORFD RGB-D frame: rgbd/image (bgr8), rgbd/camera_info, rgbd/depth
//    (32FC1 metres) and rgbd/points (PointCloud2 in the camera optical frame).
// Frames go out at `rate_hz`; a missing or malformed file is logged with its
// path and the reason and replay goes on with the next frame. At the end it
// exits 0, or starts over with `loop`.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/bus/writer.hpp"
#include "common/runtime/service.hpp"
#include "services/replay/core/dataset.hpp"

namespace farsight::replay {

struct ReplayConfig {
  std::string dataset;  // folder (required)
  double rate_hz = 1.0;
  bool loop = false;
  std::string head = "dataset";
  double max_depth_m = 100.0;
  int cloud_stride_px = 2;

  void read(const runtime::ConfigReader& config);
};

class ReplayService : public runtime::Service {
 public:
  void addOptions(CLI::App& app) override;
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;

 private:
  void publishNext();
  void publishStereo(const StereoPairFrame& frame, double stamp_s);
  void publishRgbd(const RgbdFrame& frame, double stamp_s);

  ReplayConfig config_;
  std::optional<std::string> dataset_override_;
  std::optional<double> rate_override_;
  bool loop_flag_ = false;

  runtime::ServiceContext* context_ = nullptr;
  std::vector<FrameSource> frames_;
  std::size_t next_ = 0;
  std::size_t published_ = 0, failed_ = 0;
  double stamp_offset_s_ = 0;

  std::unique_ptr<bus::Writer<msg::Image>> left_image_, right_image_, rgbd_image_, rgbd_depth_;
  std::unique_ptr<bus::Writer<msg::CameraInfo>> left_info_, right_info_, rgbd_info_;
  std::unique_ptr<bus::Writer<msg::PointCloud2>> rgbd_points_;
  std::unique_ptr<bus::Writer<msg::TFMessage>> tf_static_;
};

}  // namespace farsight::replay

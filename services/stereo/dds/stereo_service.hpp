#pragma once
// farsight-stereo: one instance per stereo head (--head NAME). Pairs the
// head's rectified left/right images by stamp, computes disparity with the
// stereo core's pipeline, and publishes, in base_link:
//   stereo/<head>/disparity    stereo_msgs/DisparityImage (32FC1)
//   stereo/<head>/points       PointCloud2 x y z rgb, range-limited (max_range_m)
//   stereo/<head>/points_full  every valid disparity
//   stereo/<head>/ground_plane GroundPlane (state QoS: a late subscriber gets the latest)
// The head's pose on the robot comes from tf_static (base_link -> the left
// image's frame), or from `T_base_camera` in the config.
//
// A frame it cannot use (unpaired, mismatched sizes, unsupported encoding,
// bad calibration, no pose yet) is rejected with the reason and counted in
// health; the service keeps running.

#include <deque>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "common/bus/reader.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/camera_info.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/convert/transforms.hpp"
#include "common/runtime/service.hpp"
#include "services/stereo/core/stereo_config.hpp"
#include "services/stereo/core/stereo_head.hpp"

namespace farsight::stereo {

struct StereoServiceConfig {
  std::string head = "left";
  double pair_tolerance_s = 0.005;  // left/right stamps further apart are not a pair
  double min_depth_m = 0.8;         // sets the disparity search range
  // The stereo core's settings (`core:` section, keys of stereo_config.hpp:
  // disparity, point_cloud, point_cloud_measured_only, ground_plane). Without
  // the section the core's defaults apply, except that clouds are built from
  // matched pixels only: hole-filled disparities would invent geometry.
  StereoCoreConfig core = defaultCore();
  // [x, y, z, roll, pitch, yaw] of the left optical frame in base_link [m, rad];
  // empty: take it from tf_static.
  std::vector<double> T_base_camera;

  void read(const runtime::ConfigReader& config);
  static StereoCoreConfig defaultCore() {
    StereoCoreConfig c;
    c.point_cloud_measured_only = true;
    return c;
  }
};

class StereoService : public runtime::Service {
 public:
  void addOptions(CLI::App& app) override;
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;

 private:
  struct PendingImage {
    cv::Mat bgr;  // owned copy
    double stamp_s = 0;
    msg::Time stamp{};
    std::string frame_id;
  };

  void onImage(const msg::Image& image, bool right);
  void processPair(PendingImage left, PendingImage right);

  StereoServiceConfig config_;
  std::optional<std::string> head_override_;
  std::optional<StereoHead> head_;
  convert::StaticTransforms tf_;

  // Frames waiting for their partner, oldest first; a burst that arrives
  // side by side (all lefts, then all rights) still pairs up.
  static constexpr std::size_t kMaxPending = 8;
  std::deque<PendingImage> left_, right_;
  std::optional<convert::RectifiedCamera> left_info_, right_info_;

  std::unique_ptr<bus::Reader<msg::Image>> left_reader_, right_reader_;
  std::unique_ptr<bus::Reader<msg::CameraInfo>> left_info_reader_, right_info_reader_;
  std::unique_ptr<bus::Reader<msg::TFMessage>> tf_reader_;
  std::unique_ptr<bus::Writer<msg::DisparityImage>> disparity_writer_;
  std::unique_ptr<bus::Writer<msg::PointCloud2>> points_writer_, points_full_writer_;
  std::unique_ptr<bus::Writer<msg::GroundPlane>> ground_writer_;
  convert::OutgoingCloud near_cloud_, full_cloud_;  // reused: no per-frame allocation of the clouds
};

}  // namespace farsight::stereo

#pragma once
// The stereo core's configuration read with config::ConfigReader (DESIGN.md:
// one YAML per service, defaults in the code, errors naming the full key).
// The whole core is one section, the shape of the service's `core:` section:
//
//   disparity:    {preset: default | accurate | quality, sgbm: {...}, lr_check: {...},
//                  speckle: {...}, hole_fill: {...}, median: {...}}
//   point_cloud:  {max_range_m: 12, min_disparity_px: 0.5, build_full: true, stride_px: 1}
//   point_cloud_measured_only: false
//   ground_plane: {method: ransac_wedge | hough, max_range_m: 12, ...,
//                  wedge: {control_point: [x, y, z], half_angle_deg: 15, ...},
//                  hough: {max_angle_deg: 15, angle_step_deg: 1, ...}}
//
// Every section and key is optional. The read* functions overwrite the
// fields whose keys are present and record every problem on the reader, with
// the key's full path: wrong types, unknown choices ("...method: unknown value
// 'lsq' (one of ransac_wedge, hough)") and the struct's validate() failures
// ("core.point_cloud.max_range_m: must be > 0"); keys nothing read are
// reported by ConfigReader::finish(), which the caller runs once at the end.
// The load* functions read a whole file that way and return all its problems
// as one error. Stateless; thread safe for distinct readers.

#include <string>

#include "common/core/result.hpp"
#include "services/stereo/core/ground_plane.hpp"
#include "services/stereo/core/point_cloud.hpp"
#include "services/stereo/core/stereo_pipeline.hpp"

namespace farsight::config {
class ConfigReader;
}

namespace farsight::stereo {

struct StereoCoreConfig {
  StereoPipelineConfig disparity;
  PointCloudConfig point_cloud;
  // Build clouds only from matched pixels (DisparityImage::measured_mask),
  // leaving hole-filled disparities out of the 3-D data.
  bool point_cloud_measured_only = false;
  GroundPlaneConfig ground_plane;

  Status validate() const;
};

// `preset` (default | accurate | quality) replaces `config` first, then the
// sections sgbm, lr_check, speckle, hole_fill, median override single fields.
void readPipelineConfig(const config::ConfigReader& c, StereoPipelineConfig& config);
void readPointCloudConfig(const config::ConfigReader& c, PointCloudConfig& config);
void readGroundPlaneConfig(const config::ConfigReader& c, GroundPlaneConfig& config);
void readStereoCoreConfig(const config::ConfigReader& c, StereoCoreConfig& config);

// Calibration keys: fx, fy, cx, cy, baseline [m], max_disparity (required),
// doffs, min_disparity (optional); "baseline: missing" if one is absent.
void readCalibration(const config::ConfigReader& c, StereoCalibration& calibration);

// Whole files: "<path>: invalid configuration" followed by one line per
// problem, or "<path>: cannot open config file".
Result<StereoCoreConfig> loadStereoCoreConfigFile(const std::string& path);
Result<StereoPipelineConfig> loadPipelineConfigFile(const std::string& path);
Result<StereoCalibration> loadCalibrationFile(const std::string& path);

}  // namespace farsight::stereo

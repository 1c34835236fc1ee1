#include "services/stereo/core/stereo_config.hpp"

#include <vector>

#include "common/config/config_reader.hpp"

namespace farsight::stereo {

using config::ConfigReader;

namespace {

// Records a validate() failure on `c` under the field it names. validate()
// messages start with the field relative to the struct, after the struct's
// own section name for some ("point_cloud.max_range_m: must be > 0").
void failInvalid(const ConfigReader& c, const Status& status, const std::string& own_prefix = "") {
  if (status) return;
  std::string message = status.error().message;
  if (message.rfind(own_prefix, 0) == 0) message.erase(0, own_prefix.size());
  const std::size_t colon = message.find(": ");
  if (colon == std::string::npos) {
    c.fail("validate", message);  // every validate() here names its field; keep any other message whole
  } else {
    c.fail(message.substr(0, colon), message.substr(colon + 2));
  }
}

// A whole file read by `read` into a default Config; all problems at once.
template <typename Config>
Result<Config> loadFile(const std::string& path, void (*read)(const ConfigReader&, Config&)) {
  auto reader = ConfigReader::fromFile(path);
  if (!reader) return reader.error();
  Config config;
  read(*reader, config);
  if (Status s = reader->finish(); !s) return s.error();
  return config;
}

}  // namespace

Status StereoCoreConfig::validate() const {
  if (auto st = disparity.validate(); !st) return makeError("disparity." + st.error().message);
  if (auto st = point_cloud.validate(); !st) return st;  // already says "point_cloud."
  if (auto st = ground_plane.validate(); !st) return st;  // "ground_plane."
  return okStatus();
}

void readPipelineConfig(const ConfigReader& c, StereoPipelineConfig& config) {
  c.readChoice("preset", config,
               {{"default", StereoPipelineConfig{}},
                {"accurate", StereoPipelineConfig::accurate()},
                {"quality", StereoPipelineConfig::quality()}});

  const ConfigReader sgbm = c.section("sgbm");
  sgbm.readChoice("mode", config.sgbm.mode,
                  {{"sgbm", SgbmMode::kSgbm}, {"hh", SgbmMode::kHh}, {"sgbm_3way", SgbmMode::kSgbm3Way},
                   {"hh4", SgbmMode::kHh4}});
  sgbm.read("block_size", config.sgbm.block_size);
  sgbm.read("p1_per_pixel", config.sgbm.p1_per_pixel);
  sgbm.read("p2_per_pixel", config.sgbm.p2_per_pixel);
  sgbm.read("uniqueness_ratio", config.sgbm.uniqueness_ratio);
  sgbm.read("speckle_window_size", config.sgbm.speckle_window_size);
  sgbm.read("speckle_range", config.sgbm.speckle_range);
  sgbm.read("disp12_max_diff", config.sgbm.disp12_max_diff);
  sgbm.read("pre_filter_cap", config.sgbm.pre_filter_cap);
  sgbm.read("use_colour", config.sgbm.use_colour);
  sgbm.read("recover_left_border", config.sgbm.recover_left_border);

  const ConfigReader lr_check = c.section("lr_check");
  lr_check.read("enabled", config.lr_check.enabled);
  lr_check.read("max_diff_px", config.lr_check.max_diff_px);

  const ConfigReader speckle = c.section("speckle");
  speckle.read("enabled", config.speckle.enabled);
  speckle.read("max_size_px", config.speckle.max_size_px);
  speckle.read("max_diff_px", config.speckle.max_diff_px);

  const ConfigReader hole_fill = c.section("hole_fill");
  hole_fill.readChoice("method", config.hole_fill.method,
                       {{"none", HoleFillMethod::kNone}, {"background", HoleFillMethod::kBackground},
                        {"directional", HoleFillMethod::kDirectional}, {"wls", HoleFillMethod::kWls}});
  hole_fill.read("rank", config.hole_fill.rank);
  hole_fill.read("occlusion_slack_px", config.hole_fill.occlusion_slack_px);
  hole_fill.read("wls_lambda", config.hole_fill.wls_lambda);
  hole_fill.read("wls_sigma_color", config.hole_fill.wls_sigma_color);

  const ConfigReader median = c.section("median");
  median.readChoice("method", config.median.method,
                    {{"none", MedianMethod::kNone}, {"median", MedianMethod::kMedian},
                     {"weighted", MedianMethod::kWeighted}, {"sparse_weighted", MedianMethod::kSparseWeighted}});
  median.read("radius_px", config.median.radius_px);
  median.read("sigma", config.median.sigma);
  median.read("only_filled", config.median.only_filled);
  median.read("edge_threshold_px", config.median.edge_threshold_px);
  median.read("dilate_px", config.median.dilate_px);
  median.read("window_step_px", config.median.window_step_px);
  median.read("filled_weight", config.median.filled_weight);

  failInvalid(c, config.validate());  // "sgbm.block_size: ..." is relative to this section
}

void readPointCloudConfig(const ConfigReader& c, PointCloudConfig& config) {
  c.read("max_range_m", config.max_range_m);
  c.read("min_disparity_px", config.min_disparity_px);
  c.read("build_full", config.build_full);
  c.read("stride_px", config.stride_px);
  failInvalid(c, config.validate(), "point_cloud.");
}

void readGroundPlaneConfig(const ConfigReader& c, GroundPlaneConfig& config) {
  c.readChoice("method", config.method,
               {{"ransac_wedge", GroundPlaneMethod::kRansacWedge}, {"hough", GroundPlaneMethod::kHough}});
  c.read("max_range_m", config.max_range_m);
  c.read("max_points", config.max_points);
  c.read("min_inliers", config.min_inliers);
  c.read("min_inlier_ratio", config.min_inlier_ratio);
  c.read("max_tilt_deg", config.max_tilt_deg);
  c.read("inlier_threshold_m", config.inlier_threshold_m);

  const ConfigReader wedge = c.section("wedge");
  if (std::vector<float> p; wedge.read("control_point", p)) {
    if (p.size() == 3) config.wedge.control_point_base = Eigen::Vector3f(p[0], p[1], p[2]);
    else wedge.fail("control_point", "must be [x, y, z] in metres");
  }
  wedge.read("half_angle_deg", config.wedge.half_angle_deg);
  wedge.read("iterations", config.wedge.iterations);
  wedge.read("max_score_points", config.wedge.max_score_points);
  wedge.read("seed", config.wedge.seed);

  const ConfigReader hough = c.section("hough");
  hough.read("max_angle_deg", config.hough.max_angle_deg);
  hough.read("angle_step_deg", config.hough.angle_step_deg);
  hough.read("min_height_m", config.hough.min_height_m);
  hough.read("max_height_m", config.hough.max_height_m);
  hough.read("height_step_m", config.hough.height_step_m);
  hough.read("refine_iterations", config.hough.refine_iterations);
  hough.read("max_vote_points", config.hough.max_vote_points);

  failInvalid(c, config.validate(), "ground_plane.");
}

void readStereoCoreConfig(const ConfigReader& c, StereoCoreConfig& config) {
  readPipelineConfig(c.section("disparity"), config.disparity);
  readPointCloudConfig(c.section("point_cloud"), config.point_cloud);
  c.read("point_cloud_measured_only", config.point_cloud_measured_only);
  readGroundPlaneConfig(c.section("ground_plane"), config.ground_plane);
}

void readCalibration(const ConfigReader& c, StereoCalibration& calibration) {
  bool complete = true;
  for (const char* required : {"fx", "fy", "cx", "cy", "baseline", "max_disparity"}) {
    if (!c.has(required)) {
      c.fail(required, "missing");
      complete = false;
    }
  }
  c.read("fx", calibration.fx_px);
  c.read("fy", calibration.fy_px);
  c.read("cx", calibration.cx_px);
  c.read("cy", calibration.cy_px);
  c.read("baseline", calibration.baseline_m);
  c.read("doffs", calibration.doffs_px);
  c.read("min_disparity", calibration.min_disparity_px);
  c.read("max_disparity", calibration.max_disparity_px);
  // A missing key already says what is wrong; its zero default would only add noise.
  if (complete) failInvalid(c, calibration.validate(), "calibration.");
}

Result<StereoCoreConfig> loadStereoCoreConfigFile(const std::string& path) {
  return loadFile<StereoCoreConfig>(path, readStereoCoreConfig);
}

Result<StereoPipelineConfig> loadPipelineConfigFile(const std::string& path) {
  return loadFile<StereoPipelineConfig>(path, readPipelineConfig);
}

Result<StereoCalibration> loadCalibrationFile(const std::string& path) {
  return loadFile<StereoCalibration>(path, readCalibration);
}

}  // namespace farsight::stereo

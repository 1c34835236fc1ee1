// The stereo core's configuration read with ConfigReader: sections override
// defaults, presets apply first, and every problem (unknown key, wrong type,
// unknown choice, failed validation) is reported with the key's full path.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "common/config/config_reader.hpp"
#include "services/stereo/core/stereo_config.hpp"

namespace farsight::stereo {
namespace {

using config::ConfigReader;

// `text` read with `read` (at the top level, or in `section`) and finished.
template <typename Config>
Result<Config> readYaml(const std::string& text, void (*read)(const ConfigReader&, Config&),
                        const std::string& section = "") {
  auto reader = ConfigReader::fromString(text, "test.yaml");
  if (!reader) return reader.error();
  Config config;
  read(section.empty() ? *reader : reader->section(section), config);
  if (Status s = reader->finish(); !s) return s.error();
  return config;
}

std::string errorOf(const std::string& text) {
  auto r = readYaml<StereoCoreConfig>(text, readStereoCoreConfig);
  return r.ok() ? std::string("<ok>") : r.error().message;
}

// finish() lists one problem per line, each indented by two spaces: match a
// whole line so that a path missing its prefix does not pass.
bool hasLine(const std::string& message, const std::string& line) {
  return (message + "\n").find("\n  " + line + "\n") != std::string::npos;
}

TEST(StereoCoreConfigTest, EmptyDocumentGivesDefaults) {
  auto c = readYaml<StereoCoreConfig>("{}", readStereoCoreConfig);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_TRUE(c->validate().ok());
  EXPECT_DOUBLE_EQ(c->point_cloud.max_range_m, 12.0);
  EXPECT_EQ(c->ground_plane.method, GroundPlaneMethod::kRansacWedge);
  EXPECT_DOUBLE_EQ(c->ground_plane.wedge.half_angle_deg, 15.0);
}

TEST(StereoCoreConfigTest, SectionsOverride) {
  auto c = readYaml<StereoCoreConfig>(R"(
disparity: {sgbm: {block_size: 5}, median: {method: median, radius_px: 1}}
point_cloud: {max_range_m: 10, stride_px: 2}
point_cloud_measured_only: true
ground_plane:
  method: hough
  min_inliers: 50
  wedge: {control_point: [0.3, 0.0, 0.0], seed: 7, max_score_points: 500}
  hough: {angle_step_deg: 0.5})",
                                      readStereoCoreConfig);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->disparity.sgbm.block_size, 5);
  EXPECT_EQ(c->disparity.median.method, MedianMethod::kMedian);
  EXPECT_DOUBLE_EQ(c->point_cloud.max_range_m, 10.0);
  EXPECT_EQ(c->point_cloud.stride_px, 2);
  EXPECT_TRUE(c->point_cloud_measured_only);
  EXPECT_EQ(c->ground_plane.method, GroundPlaneMethod::kHough);
  EXPECT_EQ(c->ground_plane.min_inliers, 50);
  EXPECT_FLOAT_EQ(c->ground_plane.wedge.control_point_base.x(), 0.3f);
  EXPECT_EQ(c->ground_plane.wedge.seed, 7u);
  EXPECT_EQ(c->ground_plane.wedge.max_score_points, 500);
  EXPECT_DOUBLE_EQ(c->ground_plane.hough.angle_step_deg, 0.5);
}

TEST(StereoCoreConfigTest, ErrorsNameTheKeyPath) {
  EXPECT_TRUE(hasLine(errorOf("disparity: {sgbm: {block_size: 4}}"),
                      "disparity.sgbm.block_size: must be odd and in [1, 11]"));
  EXPECT_TRUE(hasLine(errorOf("disparity: {sgbm: {bogus: 1}}"), "disparity.sgbm.bogus: unknown key"));
  EXPECT_TRUE(hasLine(errorOf("point_cloud: {max_range_m: -1}"), "point_cloud.max_range_m: must be > 0"));
  EXPECT_TRUE(hasLine(errorOf("point_cloud: {stride: 2}"), "point_cloud.stride: unknown key"));
  EXPECT_TRUE(hasLine(errorOf("ground_plane: {method: lsq}"),
                      "ground_plane.method: unknown value 'lsq' (one of ransac_wedge, hough)"));
  EXPECT_TRUE(hasLine(errorOf("ground_plane: {wedge: {control_point: [1, 2]}}"),
                      "ground_plane.wedge.control_point: must be [x, y, z] in metres"));
  EXPECT_TRUE(hasLine(errorOf("ground_plane: {wedge: {control_point: [1, a, 2]}}"),
                      "ground_plane.wedge.control_point: expected a list, each item a number, got 'a' at [1]"));
  EXPECT_TRUE(hasLine(errorOf("ground_plane: {hough: {height_step_m: 0}}"),
                      "ground_plane.hough.height_step_m: must be > 0"));
  EXPECT_TRUE(hasLine(errorOf("stereo: {}"), "stereo: unknown key"));
  EXPECT_TRUE(hasLine(errorOf("disparity: 3"), "disparity: expected a mapping of keys to values"));
}

TEST(StereoCoreConfigTest, EveryProblemOfASectionIsReportedWithItsFullPath) {
  // As the service reads it: the core is the `core:` section of its file.
  auto r = readYaml<StereoCoreConfig>(R"(
core:
  disparity:
    sgbm: {block_size: five, mode: fast}
    median: {methd: weighted}
  point_cloud: {stride_px: 1.5, max_range_m: -2}
  point_cloud_measured_only: maybe
  ground_plane: {method: [hough], wedge: {control_point: [1, 2], seed: -1}})",
                                      readStereoCoreConfig, "core");
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_EQ(m.rfind("test.yaml: invalid configuration\n", 0), 0u) << m;
  // Wrong types.
  EXPECT_TRUE(hasLine(m, "core.disparity.sgbm.block_size: expected an integer, got 'five'")) << m;
  EXPECT_TRUE(hasLine(m, "core.point_cloud.stride_px: expected an integer, got '1.5'")) << m;
  EXPECT_TRUE(hasLine(m, "core.point_cloud_measured_only: expected true or false, got 'maybe'")) << m;
  EXPECT_TRUE(hasLine(m, "core.ground_plane.wedge.seed: expected a non-negative integer, got '-1'")) << m;
  // Unknown choices, listed in their declaration order.
  EXPECT_TRUE(hasLine(m, "core.disparity.sgbm.mode: unknown value 'fast' (one of sgbm, hh, sgbm_3way, hh4)")) << m;
  EXPECT_TRUE(hasLine(m, "core.ground_plane.method: expected one of ransac_wedge, hough, got a list")) << m;
  // Validation and shape.
  EXPECT_TRUE(hasLine(m, "core.point_cloud.max_range_m: must be > 0")) << m;
  EXPECT_TRUE(hasLine(m, "core.ground_plane.wedge.control_point: must be [x, y, z] in metres")) << m;
  // Unknown key.
  EXPECT_TRUE(hasLine(m, "core.disparity.median.methd: unknown key")) << m;
}

TEST(StereoCoreConfigTest, FilesNameThemselves) {
  const std::string path = ::testing::TempDir() + "/stereo_core.yaml";
  std::ofstream(path) << "ground_plane:\n  method: lsq\n";
  auto bad = loadStereoCoreConfigFile(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind(path + ": invalid configuration", 0), 0u) << bad.error().message;
  EXPECT_TRUE(hasLine(bad.error().message, "ground_plane.method: unknown value 'lsq' (one of ransac_wedge, hough)"));

  std::ofstream(path, std::ios::trunc) << "ground_plane: {method: hough}\n";
  auto good = loadStereoCoreConfigFile(path);
  ASSERT_TRUE(good.ok()) << good.error().message;
  EXPECT_EQ(good->ground_plane.method, GroundPlaneMethod::kHough);

  auto missing = loadStereoCoreConfigFile("/nonexistent/stereo.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/stereo.yaml: cannot open"), std::string::npos);
  EXPECT_FALSE(loadPipelineConfigFile("/nonexistent/stereo.yaml").ok());
}

TEST(StereoPipelineConfigTest, YamlOverridesAndErrorsNameTheKey) {
  auto c = readYaml<StereoPipelineConfig>(R"(
sgbm: {mode: hh, block_size: 5, use_colour: true}
lr_check: {enabled: true, max_diff_px: 1.5}
hole_fill: {method: wls, wls_lambda: 4000}
median: {method: weighted, radius_px: 6, sigma: 10})",
                                          readPipelineConfig);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->sgbm.mode, SgbmMode::kHh);
  EXPECT_EQ(c->sgbm.block_size, 5);
  EXPECT_TRUE(c->sgbm.use_colour);
  EXPECT_TRUE(c->lr_check.enabled);
  EXPECT_EQ(c->hole_fill.method, HoleFillMethod::kWls);
  EXPECT_DOUBLE_EQ(c->hole_fill.wls_lambda, 4000.0);
  EXPECT_EQ(c->median.radius_px, 6);
  EXPECT_EQ(c->sgbm.uniqueness_ratio, StereoPipelineConfig{}.sgbm.uniqueness_ratio);  // untouched default

  auto preset = readYaml<StereoPipelineConfig>("preset: quality", readPipelineConfig);
  ASSERT_TRUE(preset.ok());
  EXPECT_EQ(preset->median.method, MedianMethod::kWeighted);

  auto err = [](const char* text) {
    auto r = readYaml<StereoPipelineConfig>(text, readPipelineConfig);
    return r.ok() ? std::string("<ok>") : r.error().message;
  };
  EXPECT_TRUE(hasLine(err("sgbm: {block_size: two}"), "sgbm.block_size: expected an integer, got 'two'"));
  EXPECT_TRUE(hasLine(err("sgbm: {blocksize: 3}"), "sgbm.blocksize: unknown key"));
  EXPECT_TRUE(hasLine(err("sgbm: {block_size: 4}"), "sgbm.block_size: must be odd and in [1, 11]"));
  EXPECT_TRUE(hasLine(err("median: {method: mean}"),
                      "median.method: unknown value 'mean' (one of none, median, weighted, sparse_weighted)"));
  EXPECT_TRUE(hasLine(err("hole_fill: {method: magic}"),
                      "hole_fill.method: unknown value 'magic' (one of none, background, directional, wls)"));
  EXPECT_TRUE(hasLine(err("wls: {}"), "wls: unknown key"));
  EXPECT_TRUE(hasLine(err("preset: turbo"), "preset: unknown value 'turbo' (one of default, accurate, quality)"));
  auto accurate = readYaml<StereoPipelineConfig>("preset: accurate", readPipelineConfig);
  ASSERT_TRUE(accurate.ok());
  EXPECT_EQ(accurate->median.window_step_px, 1);
  EXPECT_EQ(StereoPipelineConfig{}.median.window_step_px, 2);
  // The preset applies first, whatever the order in the file; keys then override it.
  auto tuned = readYaml<StereoPipelineConfig>("median: {radius_px: 5}\npreset: accurate", readPipelineConfig);
  ASSERT_TRUE(tuned.ok()) << tuned.error().message;
  EXPECT_EQ(tuned->median.window_step_px, 1);
  EXPECT_EQ(tuned->median.radius_px, 5);
}

TEST(StereoCalibrationTest, YamlRequiredKeysAndValidation) {
  auto c = readYaml<StereoCalibration>("{fx: 400, fy: 401, cx: 160, cy: 120, baseline: 0.11, doffs: 2, max_disparity: 63}",
                                       readCalibration);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_DOUBLE_EQ(c->fy_px, 401.0);
  EXPECT_DOUBLE_EQ(c->doffs_px, 2.0);
  EXPECT_EQ(c->min_disparity_px, 0);
  auto err = [](const char* text) {
    auto r = readYaml<StereoCalibration>(text, readCalibration);
    return r.ok() ? std::string("<ok>") : r.error().message;
  };
  const std::string missing = err("{fx: 400, fy: 401, cx: 160, cy: 120, max_disparity: 63}");
  EXPECT_TRUE(hasLine(missing, "baseline: missing")) << missing;
  EXPECT_EQ(missing.find("must be"), std::string::npos) << missing;  // no follow-on validation noise
  EXPECT_TRUE(hasLine(err("{fx: 400, fy: 401, cx: 160, cy: 120, baseline: -1, max_disparity: 63}"),
                      "baseline: must be finite and > 0 [m]"));
  EXPECT_TRUE(hasLine(err("{fx: .nan, fy: 401, cx: 160, cy: 120, baseline: 1, max_disparity: 63}"),
                      "fx: must be finite and > 0"));
  EXPECT_TRUE(hasLine(err("{fx: 400, fy: 401, cx: 160, cy: 120, baseline: 1, max_disparity: 63, fov: 60}"),
                      "fov: unknown key"));
  EXPECT_TRUE(hasLine(err("{fx: 400, fy: 401, cx: 160, cy: 120, baseline: 1, max_disparity: 6.3}"),
                      "max_disparity: expected an integer, got '6.3'"));
  EXPECT_FALSE(loadCalibrationFile("/nonexistent/calib.yaml").ok());
}

}  // namespace
}  // namespace farsight::stereo

#pragma once
// Ray-cast renderer for rectified stereo pairs: one primary ray per pixel
// (pinhole through the pixel centre), procedural textures from precomputed
// noise tables (fine octaves fade with the pixel footprint to limit aliasing),
// Lambert sun + sky ambient, object shadows, sky with clouds, distance haze,
// exposure, and seeded per-pixel sensor noise. Single-threaded by design
// (the benchmark target is >= 15 Hz per head at 320x240 on one core).
// Not thread safe: one Renderer per thread (it caches the pixel-ray table and
// a lazily filled ground-shadow raster for the current sun direction).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/sim/core/camera.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::sim {

struct RenderConfig {
  double noise_sigma_dn = 1.5;   // per-pixel Gaussian sensor noise [8-bit counts]; 0 disables
  bool shadows = true;           // object shadows (one shadow ray per lit hit)
  double max_range_m = 400.0;    // beyond this a ray sees sky / haze
  double shadow_range_m = 40.0;  // shadow rays are this long at most
  double shadow_max_distance_m = 60.0;  // no shadows for hits farther than this (haze hides them)
  double shadow_raster_m = 0.15;        // ground shadows come from a raster this fine
  double shadow_resun_deg = 0.25;       // the raster is refreshed when the sun moves this much
  Status validate() const;
};

// A pixel's footprint on the surface it sees [m]: across the line of sight
// and along it (stretched by 1 / cos of the viewing angle). On ground far
// ahead the two differ several times over; stereo matches across.
struct PixelFootprint {
  double across_m = 0.0;
  double along_m = 0.0;
};

class Renderer {
 public:
  Renderer(std::shared_ptr<const World> world, const RenderConfig& config);

  // Renders the view of a camera whose optical frame is at T_map_camera, with
  // the intrinsics of `camera`, into out_rgb (CV_8UC3, RGB; reallocated only
  // when the size changes). noise_key selects the sensor-noise sample so two
  // renders with the same key are byte-identical.
  void render(const CameraModel& camera, const Eigen::Isometry3d& T_map_camera, const LightingKey& lighting,
              std::uint64_t noise_key, cv::Mat& out_rgb);

  // Linear radiance seen along one map-frame ray (before exposure and noise).
  Eigen::Vector3d shadeRay(const Eigen::Vector3d& o_map, const Eigen::Vector3d& d_map, double pixel_angle_rad,
                           const LightingKey& lighting);

  const RenderConfig& config() const { return config_; }

 private:
  struct Light {
    Eigen::Vector3d sun_dir_map;
    Eigen::Vector3d sun_rgb;
    Eigen::Vector3d ambient_rgb;
    Eigen::Vector3d horizon_rgb;
    Eigen::Vector3d zenith_rgb;
  };
  Light makeLight(const LightingKey& key) const;
  Eigen::Vector3d shade(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double pixel_angle_rad,
                        const Light& light) const;
  Eigen::Vector3d sky(const Eigen::Vector3d& d, const Light& light) const;
  Eigen::Vector3d terrainAlbedo(const Eigen::Vector3d& p, const PixelFootprint& fp, Eigen::Vector3d& normal) const;
  Eigen::Vector3d objectAlbedo(const Primitive& prim, const Eigen::Vector3d& p, const PixelFootprint& fp,
                               Eigen::Vector3d& normal) const;
  void ensureRayTable(const CameraModel& camera);
  // Sun visibility of the ground at (x, y), bilinear in a lazily filled raster
  // (tiles computed on first use for the current sun direction): one shadow
  // walk per raster node instead of one per pixel.
  double groundSunVisibility(double x, double y) const;
  void prepareShadowCache(const Eigen::Vector3d& sun_dir_map);

  std::shared_ptr<const World> world_;
  RenderConfig config_;
  std::vector<std::uint8_t> gamma_lut_;  // linear [0, 2) in 4096 steps -> sRGB-ish 8 bit
  std::vector<Eigen::Vector3f> ray_table_;  // per-pixel unit rays in the optical frame
  struct ShadowCache {
    static constexpr int kTile = 32;
    double res_m = 0.15;
    int nx = 0, ny = 0, tiles_x = 0, tiles_y = 0;
    Eigen::Vector3d sun_dir_map = Eigen::Vector3d::Zero();
    std::vector<float> visibility;
    std::vector<std::uint8_t> tile_done;
  };
  mutable ShadowCache shadow_;
  int table_w_ = 0, table_h_ = 0;
  double table_fx_ = 0.0, table_cx_ = 0.0, table_cy_ = 0.0;
};

}  // namespace farsight::sim

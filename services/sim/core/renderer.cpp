#include "services/sim/core/renderer.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

using Vec3 = Eigen::Vector3d;

inline double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

// Weight of a texture octave of feature size s [m] in a pixel's footprint, a
// poor man's anisotropic mip-map: across the line of sight, 1 when the feature
// spans >= 3 pixels and 0 at <= 1 pixel; along it, a pixel longer than the
// feature averages about along/s of them, which leaves sqrt(s / along) of the
// octave's contrast (the standard deviation of a mean of independent values).
// Fading by the long side alone would erase the lateral texture that stereo
// matches on ground a few metres ahead.
inline double octaveWeight(double s, const PixelFootprint& fp) {
  return clamp01((s / fp.across_m - 1.0) * 0.5) * std::sqrt(std::min(1.0, s / fp.along_m));
}

// Single-read variant for octaves that are not sharpened afterwards.
inline double fadedSample1(const NoiseTable& n, double u, double v, double s, const PixelFootprint& fp) {
  const double w = octaveWeight(s, fp);
  return w <= 0.0 ? 0.5 : 0.5 + w * (n.sample(u / s, v / s) - 0.5);
}

// An octave faded towards its mean (0.5) where it would alias. Two rotated
// reads are averaged (and re-stretched) to hide value noise's axis-aligned
// lattice, which otherwise shows as a maze once the texture is sharpened.
inline double fadedSample(const NoiseTable& n, double u, double v, double s, const PixelFootprint& fp) {
  const double w = octaveWeight(s, fp);
  if (w <= 0.0) return 0.5;
  const double a = n.sample(u / s, v / s);
  const double b = n.sample((0.8 * u - 0.6 * v) / s + 19.1, (0.6 * u + 0.8 * v) / s - 7.3);
  return 0.5 + w * 1.6 * (0.5 * (a + b) - 0.5);
}

inline Vec3 mix(const Vec3& a, const Vec3& b, double t) { return a + (b - a) * t; }

inline double smoothstep(double e0, double e1, double x) {
  const double t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

Status RenderConfig::validate() const {
  if (noise_sigma_dn < 0.0 || noise_sigma_dn > 50.0) return makeError("render.noise_sigma_dn: must be within [0, 50]");
  if (!(max_range_m > 1.0)) return makeError("render.max_range_m: must be > 1");
  if (!(shadow_range_m > 0.0)) return makeError("render.shadow_range_m: must be > 0");
  if (!(shadow_raster_m >= 0.02 && shadow_raster_m <= 1.0)) return makeError("render.shadow_raster_m: must be within [0.02, 1]");
  if (!(shadow_resun_deg > 0.0)) return makeError("render.shadow_resun_deg: must be > 0");
  return okStatus();
}

Renderer::Renderer(std::shared_ptr<const World> world, const RenderConfig& config)
    : world_(std::move(world)), config_(config), gamma_lut_(4096) {
  // Display gamma with a gentle shoulder so bright hay and sky do not clip hard.
  for (int i = 0; i < 4096; ++i) {
    const double v = 2.0 * i / 4095.0;
    const double toned = v / (1.0 + 0.25 * v) * 1.25;
    // sRGB-like gamma followed by a mild S-curve (camera response: deeper
    // shadows, less washed-out mid-tones).
    const double g = std::pow(clamp01(toned), 1.0 / 2.2);
    const double sc = g * g * (3.0 - 2.0 * g);
    gamma_lut_[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(255.0 * (0.55 * g + 0.45 * sc)));
  }
}

void Renderer::ensureRayTable(const CameraModel& camera) {
  if (table_w_ == camera.width && table_h_ == camera.height && table_fx_ == camera.fx && table_cx_ == camera.cx &&
      table_cy_ == camera.cy) {
    return;
  }
  ray_table_.resize(static_cast<std::size_t>(camera.width) * camera.height);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      ray_table_[static_cast<std::size_t>(v) * camera.width + u] = camera.pixelRay(u, v).cast<float>();
    }
  }
  table_w_ = camera.width;
  table_h_ = camera.height;
  table_fx_ = camera.fx;
  table_cx_ = camera.cx;
  table_cy_ = camera.cy;
}

void Renderer::prepareShadowCache(const Vec3& sun_dir_map) {
  const Scenario& sc = world_->scenario();
  ShadowCache& c = shadow_;
  if (c.visibility.empty()) {
    c.res_m = config_.shadow_raster_m;
    const Eigen::Vector2d size = sc.bounds_max_map - sc.bounds_min_map;
    c.nx = static_cast<int>(std::ceil(size.x() / c.res_m)) + 1;
    c.ny = static_cast<int>(std::ceil(size.y() / c.res_m)) + 1;
    c.tiles_x = (c.nx + ShadowCache::kTile - 1) / ShadowCache::kTile;
    c.tiles_y = (c.ny + ShadowCache::kTile - 1) / ShadowCache::kTile;
    c.visibility.assign(static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny), 1.0F);
    c.tile_done.assign(static_cast<std::size_t>(c.tiles_x) * static_cast<std::size_t>(c.tiles_y), 0);
  }
  if (c.sun_dir_map.dot(sun_dir_map) < std::cos(config_.shadow_resun_deg * kDegToRad)) {
    c.sun_dir_map = sun_dir_map;
    std::fill(c.tile_done.begin(), c.tile_done.end(), 0);
  }
}

double Renderer::groundSunVisibility(double x, double y) const {
  ShadowCache& c = shadow_;
  const Eigen::Vector2d& mn = world_->scenario().bounds_min_map;
  const double fx = (x - mn.x()) / c.res_m;
  const double fy = (y - mn.y()) / c.res_m;
  if (fx < 0.0 || fy < 0.0 || fx >= c.nx - 1 || fy >= c.ny - 1) return 1.0;  // no objects out there
  const int i = static_cast<int>(fx);
  const int j = static_cast<int>(fy);
  // Make sure the tiles of the four nodes are filled.
  for (int jj = j; jj <= j + 1; ++jj) {
    for (int ii = i; ii <= i + 1; ++ii) {
      const int ti = ii / ShadowCache::kTile, tj = jj / ShadowCache::kTile;
      std::uint8_t& done = c.tile_done[static_cast<std::size_t>(tj) * static_cast<std::size_t>(c.tiles_x) + static_cast<std::size_t>(ti)];
      if (done) continue;
      for (int nj = tj * ShadowCache::kTile; nj < std::min(c.ny, (tj + 1) * ShadowCache::kTile); ++nj) {
        for (int ni = ti * ShadowCache::kTile; ni < std::min(c.nx, (ti + 1) * ShadowCache::kTile); ++ni) {
          const double px = mn.x() + ni * c.res_m, py = mn.y() + nj * c.res_m;
          const Vec3 p(px, py, world_->surfaceHeight(px, py) + 0.03);
          c.visibility[static_cast<std::size_t>(nj) * static_cast<std::size_t>(c.nx) + static_cast<std::size_t>(ni)] =
              world_->occluded(p, c.sun_dir_map, 1e-3, config_.shadow_range_m) ? 0.12F : 1.0F;
        }
      }
      done = 1;
    }
  }
  const double tx = fx - i, ty = fy - j;
  const float* r0 = &c.visibility[static_cast<std::size_t>(j) * static_cast<std::size_t>(c.nx) + static_cast<std::size_t>(i)];
  const float* r1 = r0 + c.nx;
  const double a = r0[0] + (r0[1] - r0[0]) * tx;
  const double b = r1[0] + (r1[1] - r1[0]) * tx;
  return a + (b - a) * ty;
}

Renderer::Light Renderer::makeLight(const LightingKey& key) const {
  Light l;
  const double el = key.sun_elevation_deg * kDegToRad;
  const double az = key.sun_azimuth_deg * kDegToRad;
  l.sun_dir_map = Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  // Low sun: dimmer and warmer, the sky relatively bluer.
  const double warm = 1.0 - smoothstep(5.0, 35.0, key.sun_elevation_deg);
  const double strength = smoothstep(-4.0, 12.0, key.sun_elevation_deg);
  l.sun_rgb = 1.25 * strength * Vec3(1.0, 0.95 - 0.2 * warm, 0.86 - 0.4 * warm);
  l.ambient_rgb = (0.20 + 0.14 * strength) * Vec3(0.88, 0.94, 1.08);
  l.horizon_rgb = Vec3(0.78, 0.80, 0.82) * (0.55 + 0.5 * strength) + Vec3(0.15, 0.06, -0.05) * warm;
  l.zenith_rgb = Vec3(0.25, 0.40, 0.72) * (0.45 + 0.55 * strength);
  return l;
}

Vec3 Renderer::sky(const Vec3& d, const Light& light) const {
  const double up = std::max(d.z(), 0.0);
  Vec3 c = mix(light.horizon_rgb, light.zenith_rgb, std::sqrt(up));
  const double cos_sun = std::max(0.0, d.dot(light.sun_dir_map));
  const double c2 = cos_sun * cos_sun;
  const double c8 = c2 * c2 * c2 * c2;
  // Wide glow ~cos^8 and a sun disc ~cos^600 (only evaluated near the sun).
  c += light.sun_rgb * (0.25 * c8 + (cos_sun > 0.99 ? 3.0 * std::exp(600.0 * std::log(cos_sun)) : 0.0));
  if (d.z() > 0.01) {
    // Clouds on a plane 1 km up, thinning towards the horizon.
    const double s = 1000.0 / d.z();
    const double u = d.x() * s / 900.0;
    const double v = d.y() * s / 900.0;
    const NoiseTable& n = world_->noise(5);
    const double dens = smoothstep(0.52, 0.78, n.fbm(u, v, 3)) * smoothstep(0.01, 0.12, d.z());
    const Vec3 cloud = (light.ambient_rgb * 1.9 + light.sun_rgb * 0.35) * (0.8 + 0.3 * n.sample(u * 5.0, v * 5.0));
    c = mix(c, cloud, 0.85 * dens);
  }
  return c;
}

Vec3 Renderer::terrainAlbedo(const Vec3& p, const PixelFootprint& fp, Vec3& normal) const {
  const World& w = *world_;
  const double x = p.x();
  const double y = p.y();
  const NoiseTable& n0 = w.noise(0);
  const NoiseTable& n1 = w.noise(1);
  const NoiseTable& n2 = w.noise(2);
  const NoiseTable& n4 = w.noise(4);
  const double fine = fadedSample(n2, x, y, 0.07, fp);
  const double micro = fadedSample1(n4, x + 3.1, y - 1.7, 0.02, fp);
  // Jitter the class lookup by a few cm so raster cells never show as blocks.
  const double jx = 0.12 * (n4.sample(x / 0.05, y / 0.05) - 0.5);
  const double jy = 0.18 * (fine - 0.5);
  const int region = w.regionAt(x + jx, y + jy);
  const Scenario& sc = w.scenario();
  const TerrainType type = region < 0 ? sc.base_terrain : sc.regions[static_cast<std::size_t>(region)].terrain;
  const int variant = region < 0 ? sc.base_variant : sc.regions[static_cast<std::size_t>(region)].variant;
  const double large = n0.sample(x / 4.0, y / 4.0);
  const double mid = 0.5 * (n1.sample(x / 0.5, y / 0.5) + n1.sample((0.8 * x - 0.6 * y) / 0.37, (0.6 * x + 0.8 * y) / 0.37));
  Vec3 c;
  double bump = 0.0;
  switch (type) {
    case TerrainType::Grass: {
      const Vec3 a = variant == 0 ? Vec3(0.11, 0.19, 0.055) : Vec3(0.33, 0.29, 0.14);
      const Vec3 b = variant == 0 ? Vec3(0.21, 0.24, 0.085) : Vec3(0.25, 0.22, 0.10);
      c = mix(a, b, smoothstep(0.25, 0.75, large));
      // Blades seen from above: fine noise at two scales (bright tips, dark
      // gaps) dominates; the 7 cm tuft octave only modulates it.
      const double blade = smoothstep(0.15, 0.85, 0.6 * fadedSample(n4, x, y, 0.018, fp) +
                                                       0.4 * fadedSample1(n2, y + 5.0, x - 3.0, 0.007, fp));
      const double tuft = smoothstep(0.25, 0.75, fine);
      c *= 0.50 + 0.25 * tuft + 0.60 * blade;
      // Dry, yellowed blades in patches, and bare soil showing through.
      const double dry = smoothstep(0.5, 0.8, n1.sample(x / 1.3 + 50.0, y / 1.3));
      c = mix(c, Vec3(0.38, 0.34, 0.17) * (0.6 + 0.6 * blade), 0.55 * dry);
      c = mix(c, Vec3(0.28, 0.20, 0.13) * (0.8 + 0.4 * fine), 0.75 * smoothstep(0.78, 0.86, mid));
      bump = 0.4 * (blade - 0.5);
      break;
    }
    case TerrainType::Soil: {
      c = mix(Vec3(0.34, 0.25, 0.16), Vec3(0.23, 0.16, 0.10), smoothstep(0.3, 0.7, large));
      c *= 0.80 + 0.35 * fine + 0.25 * (micro - 0.5);
      c = mix(c, Vec3(0.36, 0.31, 0.25), 0.35 * smoothstep(0.7, 0.85, micro));  // pebbles
      c = mix(c, Vec3(0.18, 0.26, 0.08), 0.5 * smoothstep(0.72, 0.85, mid));  // weeds
      bump = 0.4 * (fine - 0.5);
      break;
    }
    case TerrainType::Gravel: {
      c = mix(Vec3(0.47, 0.45, 0.41), Vec3(0.52, 0.46, 0.38), large);
      c *= 0.55 + 0.55 * micro + 0.3 * (fine - 0.5);
      bump = 0.6 * (micro - 0.5);
      break;
    }
    case TerrainType::Sand: {
      const double ripple = 0.5 + 0.5 * std::sin(x / 0.09 + 6.0 * mid + 2.0 * y / 0.5);
      const double rw = octaveWeight(0.09, fp);
      c = mix(Vec3(0.68, 0.59, 0.42), Vec3(0.60, 0.50, 0.34), large);
      c *= 0.86 + 0.14 * (0.5 + rw * (ripple - 0.5)) + 0.25 * (micro - 0.5) + 0.1 * (fine - 0.5);
      bump = 0.2 * rw * (ripple - 0.5);
      break;
    }
    case TerrainType::Mud: {
      const double wet = smoothstep(0.45, 0.6, n0.fbm(x / 1.2, y / 1.2, 2));
      c = mix(Vec3(0.25, 0.19, 0.13), Vec3(0.13, 0.10, 0.07), wet);
      c *= 0.78 + 0.35 * fine + 0.25 * (micro - 0.5);
      bump = 0.3 * (fine - 0.5) * (1.0 - wet);
      break;
    }
    case TerrainType::TallGrass: {
      const Vec3 a = variant == 0 ? Vec3(0.36, 0.40, 0.15) : Vec3(0.18, 0.30, 0.09);
      c = mix(a, Vec3(0.46, 0.42, 0.22), 0.5 * smoothstep(0.4, 0.8, large));
      // Blades: strong, fine, high-contrast streaks with dark gaps between clumps.
      // Blades stand up: on the canopy's sides the texture is stretched
      // vertically (streaks), on its top it is fine speckle.
      const double side = 1.0 - std::abs(normal.z());
      const double blades = fadedSample(n2, (x + 0.7 * y) * (1.0 + side), p.z() * (1.0 - 0.8 * side) + y * (1.0 - side), 0.02, fp);
      c *= 0.35 + 0.95 * blades + 0.3 * (fine - 0.5);
      bump = 0.9 * (blades - 0.5);
      break;
    }
  }
  if (bump != 0.0) {
    // Micro-relief: tilt the normal with the texture so lighting varies too.
    normal = (normal + Vec3(bump * (mid - 0.5) * 2.0, bump * (fine - 0.5) * 2.0, 0.0)).normalized();
  }
  return c;
}

Vec3 Renderer::objectAlbedo(const Primitive& prim, const Vec3& p, const PixelFootprint& fp, Vec3& normal) const {
  const World& w = *world_;
  const NoiseTable& n1 = w.noise(1);
  const NoiseTable& n2 = w.noise(2);
  const NoiseTable& n4 = w.noise(4);
  const Vec3 q = prim.R_map_local.transpose() * (p - prim.center_map);
  const double seed_off = 13.7 * prim.object_id;
  Vec3 c;
  switch (prim.cls) {
    case SemanticClass::Rock: {
      const double a = n1.fbm(q.x() / 0.25 + seed_off, (q.y() + q.z()) / 0.25, 3);
      const double f = fadedSample(n4, q.x() + q.z(), q.y() - q.z(), 0.03, fp);
      c = mix(Vec3(0.40, 0.39, 0.37), Vec3(0.30, 0.28, 0.25), a) * (0.7 + 0.5 * f);
      c = mix(c, Vec3(0.45, 0.45, 0.30), 0.5 * smoothstep(0.68, 0.8, a));  // lichen
      normal = (normal + 0.5 * Vec3(a - 0.5, f - 0.5, 0.0)).normalized();
      break;
    }
    case SemanticClass::HayBale: {
      // Straw wraps around the bale: streaks run along the circumference.
      const double r = prim.half_m.x();
      const double rr = std::sqrt(q.x() * q.x() + q.y() * q.y());
      const bool cap = std::abs(std::abs(q.z()) - prim.half_m.z()) < 1e-3;
      double streak;
      if (cap) {
        streak = fadedSample(n2, rr * 1.0 + seed_off, 0.3 * std::atan2(q.y(), q.x()), 0.02, fp);  // rolled spiral
      } else {
        const double arc = std::atan2(q.y(), q.x()) * r;
        streak = fadedSample(n2, arc / 8.0 + seed_off, q.z(), 0.025, fp);
      }
      const double weather = n1.fbm(q.x() / 0.4 + seed_off, q.z() / 0.4 + q.y(), 2);
      c = mix(Vec3(0.74, 0.61, 0.31), Vec3(0.56, 0.50, 0.36), smoothstep(0.4, 0.75, weather));
      c *= 0.45 + 0.9 * streak;
      if (cap) c *= 0.85;
      break;
    }
    case SemanticClass::TreeTrunk: {
      const double ang = std::atan2(q.y(), q.x()) * prim.half_m.x();
      const double bark = fadedSample(n2, ang / 0.6 + seed_off, q.z() / 6.0, 0.04, fp);
      const double moss = n1.sample(ang / 0.3 + seed_off, q.z() / 0.8);
      c = mix(Vec3(0.19, 0.14, 0.10), Vec3(0.16, 0.19, 0.09), 0.6 * smoothstep(0.55, 0.8, moss));
      c *= 0.35 + 1.2 * smoothstep(0.2, 0.8, bark);
      break;
    }
    case SemanticClass::Canopy: {
      const double x = p.x(), y = p.y(), z = p.z();
      const double clump = n1.fbm(x / 0.6 + z * 0.8, y / 0.6 - z * 0.5, 3);
      const double leaves = 0.5 * (fadedSample(n4, x + 0.7 * z, y - 0.6 * z, 0.05, fp) +
                                   fadedSample(n2, x - 0.5 * z, y + 0.7 * z, 0.18, fp));
      c = mix(Vec3(0.05, 0.13, 0.03), Vec3(0.16, 0.26, 0.06), clump) * (0.25 + 1.3 * smoothstep(0.25, 0.75, leaves));
      // Leaf clumps: strongly perturbed normals so the crown is lumpy in light.
      normal = (normal + 1.6 * Vec3(clump - 0.5, leaves - 0.5, 0.5 * (clump - 0.5))).normalized();
      break;
    }
    case SemanticClass::Bush: {
      // Leaf clusters (10 cm) with dark gaps, on lumpy 35 cm clumps, plus
      // twigs up close; normals follow the clusters so the bush is not a blob.
      const double x = p.x(), y = p.y(), z = p.z();
      const double clump = n1.fbm(x / 0.35 + z, y / 0.35 - z, 2);
      const double leaves = fadedSample(n4, x + 0.6 * z, y - 0.8 * z, 0.10, fp);
      const double twig = fadedSample(n2, x - 0.7 * z, y + 0.5 * z, 0.03, fp);
      const Vec3 base = prim.variant == 0 ? Vec3(0.12, 0.20, 0.06) : Vec3(0.25, 0.19, 0.11);
      c = base * (0.30 + 1.0 * smoothstep(0.3, 0.7, leaves)) * (0.65 + 0.7 * clump) * (0.8 + 0.4 * twig);
      normal = (normal + 1.4 * Vec3(leaves - 0.5, clump - 0.5, 0.5 * (twig - 0.5))).normalized();
      break;
    }
    case SemanticClass::Fence: {
      const double grain = fadedSample(n2, q.x() / 6.0 + seed_off, q.y() + q.z(), 0.02, fp);
      c = Vec3(0.50, 0.45, 0.38) * (0.6 + 0.6 * grain);
      break;
    }
    default:
      c = Vec3(0.5, 0.5, 0.5);
      break;
  }
  return c;
}

Vec3 Renderer::shade(const Vec3& o, const Vec3& d, double pixel_angle_rad, const Light& light) const {
  const World& w = *world_;
  const RayHit hit = w.castRay(o, d, config_.max_range_m);
  const double vis = w.scenario().haze_visibility_m;
  if (hit.kind == RayHit::Kind::Sky) {
    // Below the horizon with no hit: far haze.
    return d.z() < 0.0 ? light.horizon_rgb : sky(d, light);
  }
  Vec3 n = hit.normal_map;
  const double cos_view = std::max(std::abs(n.dot(d)), 0.15);
  const PixelFootprint fp{hit.t * pixel_angle_rad, hit.t * pixel_angle_rad / cos_view};
  Vec3 albedo = hit.kind == RayHit::Kind::Terrain
                    ? terrainAlbedo(hit.point_map, fp, n)
                    : objectAlbedo(w.primitives()[static_cast<std::size_t>(hit.primitive)], hit.point_map, fp, n);
  const Vec3& s = light.sun_dir_map;
  double lit = std::max(0.0, n.dot(s));
  if (lit > 0.0 && config_.shadows && s.z() > 0.0 && hit.t < config_.shadow_max_distance_m) {
    if (hit.kind == RayHit::Kind::Terrain) {
      lit *= groundSunVisibility(hit.point_map.x(), hit.point_map.y());
    } else {
      const Vec3 start = hit.point_map + hit.normal_map * 0.02;
      if (w.occluded(start, s, 1e-3, config_.shadow_range_m)) lit *= 0.12;
    }
  }
  // Sky light from above, a little bounce from below.
  const double sky_vis = 0.55 + 0.45 * n.z();
  Vec3 radiance = albedo.cwiseProduct(light.sun_rgb * lit + light.ambient_rgb * sky_vis);
  const double haze = 1.0 - std::exp(-hit.t / vis);
  return mix(radiance, light.horizon_rgb, haze);
}

Vec3 Renderer::shadeRay(const Vec3& o_map, const Vec3& d_map, double pixel_angle_rad, const LightingKey& lighting) {
  const Light light = makeLight(lighting);
  if (config_.shadows) prepareShadowCache(light.sun_dir_map);
  return shade(o_map, d_map, pixel_angle_rad, light);
}

void Renderer::render(const CameraModel& camera, const Eigen::Isometry3d& T_map_camera, const LightingKey& lighting,
                      std::uint64_t noise_key, cv::Mat& out_rgb) {
  ensureRayTable(camera);
  out_rgb.create(camera.height, camera.width, CV_8UC3);
  const Light light = makeLight(lighting);
  if (config_.shadows) prepareShadowCache(light.sun_dir_map);
  const Eigen::Matrix3d R = T_map_camera.linear();
  const Vec3 o = T_map_camera.translation();
  const double pixel_angle = 1.0 / camera.fx;
  const double exposure = lighting.exposure;
  const double sigma = config_.noise_sigma_dn;
  const std::uint64_t frame_seed = mix64(noise_key);
  for (int v = 0; v < camera.height; ++v) {
    std::uint8_t* row = out_rgb.ptr<std::uint8_t>(v);
    for (int u = 0; u < camera.width; ++u) {
      const std::size_t idx = static_cast<std::size_t>(v) * camera.width + u;
      const Vec3 d = R * ray_table_[idx].cast<double>();
      const Vec3 radiance = shade(o, d, pixel_angle, light) * exposure;
      std::uint64_t h = sigma > 0.0 ? mix64(frame_seed ^ (idx * 0x9e3779b97f4a7c15ULL)) : 0;
      for (int ch = 0; ch < 3; ++ch) {
        const int li = std::clamp(static_cast<int>(radiance[ch] * (4095.0 / 2.0)), 0, 4095);
        double value = gamma_lut_[static_cast<std::size_t>(li)];
        if (sigma > 0.0) {
          // Sum of three 7-bit uniforms ~ Gaussian; std of the sum is 0.5.
          const double u3 = static_cast<double>((h & 0x7f) + ((h >> 7) & 0x7f) + ((h >> 14) & 0x7f)) / 127.0;
          value += (u3 - 1.5) * 2.0 * sigma;
          h >>= 21;
        }
        row[3 * u + ch] = static_cast<std::uint8_t>(std::clamp(static_cast<int>(value + 0.5), 0, 255));
      }
    }
  }
}

}  // namespace farsight::sim

#include "tools/train/training_frames.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace farsight::train {

Result<TrainingFrameRenderer> TrainingFrameRenderer::create(const std::string& scenario_name_or_path, double near_range_m,
                                                           int width) {
  auto scenario = sim::loadScenarioByNameOrPath(scenario_name_or_path);
  if (!scenario) return scenario.error();
  TrainingFrameConfig config;
  config.near_range_m = near_range_m;
  config.width = width;
  config.height = width * 3 / 4;
  return create(*scenario, config);
}

Result<TrainingFrameRenderer> TrainingFrameRenderer::create(const sim::Scenario& scenario, const TrainingFrameConfig& config) {
  auto world = sim::World::build(scenario);
  if (!world) return world.error();
  sim::CameraRigConfig rig;
  rig.width = config.width;
  rig.height = config.height;
  if (Status s = rig.validate(); !s) return s.error();
  const auto heads = sim::makeHeadModels(rig);
  if (config.head < 0 || config.head >= static_cast<int>(heads.size())) return makeError("training_frames.head: no such head");
  if (!(config.near_range_m > 0.0)) return makeError("training_frames.near_range_m: must be > 0");
  return TrainingFrameRenderer(*world, config, heads[static_cast<std::size_t>(config.head)], sim::RenderConfig{});
}

TrainingFrameRenderer::TrainingFrameRenderer(std::shared_ptr<const sim::World> world, const TrainingFrameConfig& config,
                               sim::CameraModel camera, const sim::RenderConfig& render)
    : world_(std::move(world)),
      config_(config),
      camera_(std::move(camera)),
      renderer_(std::make_unique<sim::Renderer>(world_, render)) {}

Eigen::Isometry3d TrainingFrameRenderer::cameraPose(double x_m, double y_m, double yaw_rad) const {
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  T_map_base.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_map_base.translation() = Eigen::Vector3d(x_m, y_m, world_->groundHeight(x_m, y_m));
  return T_map_base * camera_.T_base_camera;
}

CameraGroundPlane TrainingFrameRenderer::fitGroundPlane(const Eigen::Isometry3d& T_map_camera) const {
  // Least squares z = a x + b y + c over the true ground 2-12 m ahead, +-30 deg
  // (what a stereo plane fit sees), expressed in the camera frame.
  const Eigen::Vector3d o = T_map_camera.translation();
  const Eigen::Vector3d fwd = T_map_camera.linear().col(2);
  const double heading = std::atan2(fwd.y(), fwd.x());
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atz = Eigen::Vector3d::Zero();
  for (double r = 2.0; r <= 12.0; r += 1.0) {
    for (double a = -30.0; a <= 30.0; a += 10.0) {
      const double th = heading + a * M_PI / 180.0;
      const double x = o.x() + r * std::cos(th), y = o.y() + r * std::sin(th);
      const Eigen::Vector3d row(x - o.x(), y - o.y(), 1.0);
      AtA += row * row.transpose();
      Atz += row * world_->groundHeight(x, y);
    }
  }
  const Eigen::Vector3d abc = AtA.ldlt().solve(Atz);
  // Height above z = a (x - ox) + b (y - oy) + c, along the unit normal.
  const double s = std::sqrt(1.0 + abc.x() * abc.x() + abc.y() * abc.y());
  const Eigen::Vector3d n_map(-abc.x() / s, -abc.y() / s, 1.0 / s);
  CameraGroundPlane g;
  g.normal = T_map_camera.linear().transpose() * n_map;
  // n . (R X + o - (ox, oy, c)) = (R^T n) . X + (oz - c) / s.
  g.offset_m = (o.z() - abc.z()) / s;
  g.valid = std::isfinite(g.offset_m) && g.normal.allFinite();
  return g;
}

AppearanceFrame TrainingFrameRenderer::render(double x_m, double y_m, double yaw_rad, double stamp_s, TrainingFrameTruth* truth) {
  return render(x_m, y_m, yaw_rad, stamp_s, world_->scenario().lightingAt(stamp_s), truth);
}

AppearanceFrame TrainingFrameRenderer::render(double x_m, double y_m, double yaw_rad, double stamp_s,
                                       const sim::LightingKey& lighting, TrainingFrameTruth* truth) {
  const Eigen::Isometry3d T = cameraPose(x_m, y_m, yaw_rad);
  AppearanceFrame f;
  f.stamp_s = stamp_s;
  f.camera = {camera_.fx, camera_.fy, camera_.cx, camera_.cy, camera_.width, camera_.height};
  f.T_odom_camera = T;
  f.ground = fitGroundPlane(T);
  cv::Mat rgb;
  renderer_->render(camera_, T, lighting, config_.noise_seed * 1000003u + frame_++, rgb);
  cv::cvtColor(rgb, f.image_bgr, cv::COLOR_RGB2BGR);
  const int w = camera_.width, h = camera_.height;
  f.points_camera.create(h, w, CV_32FC3);
  f.points_camera.setTo(cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  f.label_cost = cv::Mat::zeros(h, w, CV_8UC1);
  if (truth) {
    truth->cost = cv::Mat::zeros(h, w, CV_8UC1);
    truth->range_m = cv::Mat::zeros(h, w, CV_32FC1);
    truth->cls = cv::Mat(h, w, CV_8UC1, cv::Scalar(TrainingFrameTruth::kSky));
  }
  const Eigen::Vector3d o = T.translation();
  const Eigen::Isometry3d T_camera_map = T.inverse();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d = T.linear() * camera_.pixelRay(u, v);
      const sim::RayHit hit = world_->castRay(o, d, config_.max_truth_range_m);
      if (hit.kind == sim::RayHit::Kind::Sky) continue;
      const double range = (hit.point_map - o).head<2>().norm();
      // An object's surface point may lie just outside its footprint: score
      // the point a little inside it (the cell a stereo label would cover).
      const Eigen::Vector3d q = hit.kind == sim::RayHit::Kind::Object ? Eigen::Vector3d(hit.point_map - 0.05 * hit.normal_map)
                                                                      : hit.point_map;
      const sim::GroundTruth gt = world_->groundTruth(q.x(), q.y());
      const std::uint8_t cost = std::max<std::uint8_t>(1, gt.cost);
      if (truth) {
        truth->cls.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(
            hit.kind == sim::RayHit::Kind::Object ? world_->primitives()[static_cast<std::size_t>(hit.primitive)].cls : gt.cls);
        truth->cost.at<std::uint8_t>(v, u) = cost;
        truth->range_m.at<float>(v, u) = static_cast<float>(range);
      }
      if (range < config_.near_range_m) {
        const Eigen::Vector3f p = (T_camera_map * hit.point_map).cast<float>();
        f.points_camera.at<cv::Vec3f>(v, u) = cv::Vec3f(p.x(), p.y(), p.z());
        f.label_cost.at<std::uint8_t>(v, u) = cost;
      }
    }
  }
  return f;
}

namespace {

bool pathClear(const sim::World& world, double x, double y, double heading, double length_m) {
  for (double s = 0.5; s <= length_m; s += 0.25) {
    for (double side : {-0.5, 0.0, 0.5}) {  // robot half width + margin
      const double px = x + s * std::cos(heading) - side * std::sin(heading);
      const double py = y + s * std::sin(heading) + side * std::cos(heading);
      if (world.groundTruth(px, py).cost >= grid::kCostHigh) return false;
    }
  }
  return true;
}

}  // namespace

std::vector<DrivePose> planDrive(const sim::World& world, double speed_mps, double rate_hz, int max_poses,
                                 double lookahead_m, double max_turn_deg) {
  const sim::Scenario& sc = world.scenario();
  std::vector<DrivePose> poses;
  double x = sc.start_map.x(), y = sc.start_map.y(), yaw = sc.start_yaw_deg * M_PI / 180.0;
  const double step = speed_mps / rate_hz;
  for (int i = 0; i < max_poses; ++i) {
    poses.push_back({x, y, yaw, i / rate_hz});
    const Eigen::Vector2d to_goal = sc.goal_map - Eigen::Vector2d(x, y);
    if (to_goal.norm() < 1.0) break;
    const double goal_heading = std::atan2(to_goal.y(), to_goal.x());
    // Candidates ordered by closeness to the goal direction; the current
    // heading breaks ties so the drive does not dither.
    double best = yaw;
    double best_score = std::numeric_limits<double>::infinity();
    for (double a = -max_turn_deg; a <= max_turn_deg; a += 5.0) {
      const double heading = goal_heading + a * M_PI / 180.0;
      if (!pathClear(world, x, y, heading, lookahead_m)) continue;
      const double turn = std::remainder(heading - yaw, 2.0 * M_PI);
      const double score = std::abs(a) + 0.3 * std::abs(turn) * 180.0 / M_PI;
      if (score < best_score) {
        best_score = score;
        best = heading;
      }
    }
    // Turn at most 15 deg per step (a robot's yaw rate, not a teleport).
    const double turn = std::clamp(std::remainder(best - yaw, 2.0 * M_PI), -15.0 * M_PI / 180.0, 15.0 * M_PI / 180.0);
    yaw += turn;
    if (pathClear(world, x, y, yaw, 1.0)) {
      x += step * std::cos(yaw);
      y += step * std::sin(yaw);
    }
  }
  return poses;
}

std::vector<DrivePose> randomPoses(const sim::World& world, int count, std::uint32_t seed) {
  const sim::Scenario& sc = world.scenario();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(sc.bounds_min_map.x() + 5.0, sc.bounds_max_map.x() - 5.0);
  std::uniform_real_distribution<double> uy(sc.bounds_min_map.y() + 5.0, sc.bounds_max_map.y() - 5.0);
  std::uniform_real_distribution<double> uyaw(-M_PI, M_PI);
  std::vector<DrivePose> poses;
  for (int tries = 0; static_cast<int>(poses.size()) < count && tries < 100 * count; ++tries) {
    const double x = ux(rng), y = uy(rng), yaw = uyaw(rng);
    if (!pathClear(world, x, y, yaw, 1.0)) continue;
    poses.push_back({x, y, yaw, 10.0 * static_cast<double>(poses.size())});
  }
  return poses;
}

}  // namespace farsight::train

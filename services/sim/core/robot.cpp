#include "services/sim/core/robot.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

Status RobotConfig::validate() const {
  if (!(max_linear_mps > 0.0 && max_linear_mps <= 5.0)) return makeError("robot.max_linear_mps: must be within (0, 5]");
  if (!(max_angular_rps > 0.0)) return makeError("robot.max_angular_rps: must be > 0");
  if (!(max_linear_accel_mps2 > 0.0)) return makeError("robot.max_linear_accel_mps2: must be > 0");
  if (!(max_angular_accel_rps2 > 0.0)) return makeError("robot.max_angular_accel_rps2: must be > 0");
  if (!(track_width_m > 0.0)) return makeError("robot.track_width_m: must be > 0");
  if (!(body_front_m > 0.0 && body_rear_m > 0.0 && body_half_width_m > 0.0)) return makeError("robot.body_*_m: must be > 0");
  if (!(body_top_m > body_bottom_m && body_bottom_m >= 0.0)) return makeError("robot.body_top_m: must exceed body_bottom_m >= 0");
  if (!(max_substep_s > 0.0 && max_substep_s <= 0.1)) return makeError("robot.max_substep_s: must be within (0, 0.1]");
  if (!(release_margin_m >= 0.0)) return makeError("robot.release_margin_m: must be >= 0");
  return okStatus();
}

Robot::Robot(std::shared_ptr<const World> world, const RobotConfig& config, double x_m, double y_m, double yaw_rad)
    : world_(std::move(world)), config_(config) {
  state_.x_m = x_m;
  state_.y_m = y_m;
  state_.yaw_rad = yaw_rad;
  settle(state_);
  // Body surface samples: 5 cm along the perimeter, 0.15 m apart vertically
  // (fence planks are 0.18 m tall so none slips between two rows).
  const double step = 0.05;
  std::vector<double> zs;
  for (double z = config_.body_bottom_m; z <= config_.body_top_m + 1e-9; z += 0.15) zs.push_back(z);
  auto addLine = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(i) / n);
      for (double z : zs) samples_base_.emplace_back(q.x(), q.y(), z);
    }
  };
  const double f = config_.body_front_m, r = -config_.body_rear_m, hw = config_.body_half_width_m;
  addLine({f, -hw}, {f, hw});     // bumper face first: front contacts are found first
  addLine({r, -hw}, {f, -hw});
  addLine({r, hw}, {f, hw});
  addLine({r, -hw}, {r, hw});
  // Underside corners, so a rock under the belly is felt.
  for (double x = r; x <= f + 1e-9; x += 0.2)
    for (double y = -hw; y <= hw + 1e-9; y += 0.19) samples_base_.emplace_back(x, y, config_.body_bottom_m);
}

void Robot::settle(RobotState& s) const {
  // Ground under the drive wheels and the caster sets z, roll and pitch.
  const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
  auto at = [&](double bx, double by) {
    return world_->groundHeight(s.x_m + c * bx - sn * by, s.y_m + sn * bx + c * by);
  };
  const double hw = 0.5 * config_.track_width_m;
  const double zl = at(0.0, hw), zr = at(0.0, -hw), zc = at(config_.caster_x_m, 0.0);
  s.z_m = 0.5 * (zl + zr);
  // REP-103: positive roll (about x) raises the left (+y) side.
  s.roll_rad = std::atan2(zl - zr, 2.0 * hw);
  // Positive pitch (about y) tips the nose down: caster higher than wheels.
  s.pitch_rad = std::atan2(zc - s.z_m, -config_.caster_x_m);
}

Eigen::Isometry3d Robot::poseAt(double x, double y, double yaw) const {
  RobotState s = state_;
  s.x_m = x;
  s.y_m = y;
  s.yaw_rad = yaw;
  settle(s);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(s.pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(s.roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(s.x_m, s.y_m, s.z_m);
  return T;
}

Eigen::Isometry3d Robot::T_map_base() const { return poseAt(state_.x_m, state_.y_m, state_.yaw_rad); }

int Robot::firstContact(double x, double y, double yaw, double inflate_m, int& primitive) const {
  near_.clear();
  const double reach = std::hypot(std::max(config_.body_front_m, config_.body_rear_m), config_.body_half_width_m) + inflate_m;
  world_->solidsNear(Eigen::Vector2d(x, y), reach, near_);
  if (near_.empty()) return -1;
  const Eigen::Isometry3d T = poseAt(x, y, yaw);
  const auto& prims = world_->primitives();
  for (std::size_t i = 0; i < samples_base_.size(); ++i) {
    Eigen::Vector3d q = samples_base_[i];
    if (inflate_m > 0.0) {
      // Push the sample outwards horizontally (a slightly bigger body).
      const double ax = q.x() >= config_.body_front_m - 1e-9 ? 1.0 : (q.x() <= -config_.body_rear_m + 1e-9 ? -1.0 : 0.0);
      const double ay = q.y() >= config_.body_half_width_m - 1e-9 ? 1.0 : (q.y() <= -config_.body_half_width_m + 1e-9 ? -1.0 : 0.0);
      q += inflate_m * Eigen::Vector3d(ax, ay, 0.0);
    }
    const Eigen::Vector3d p = T * q;
    for (int k : near_) {
      if (prims[static_cast<std::size_t>(k)].contains(p)) {
        primitive = k;
        return static_cast<int>(i);
      }
    }
  }
  return -1;
}

void Robot::step(double dt_s, const DriveCommand& cmd_in, double stamp_s, std::vector<BumperEvent>& events) {
  if (!(dt_s > 0.0)) return;
  const double v_cmd = std::clamp(cmd_in.linear_mps, -config_.max_linear_mps, config_.max_linear_mps);
  const double w_cmd = std::clamp(cmd_in.angular_rps, -config_.max_angular_rps, config_.max_angular_rps);
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / config_.max_substep_s)));
  const double h = dt_s / n;
  RobotState& s = state_;
  for (int k = 0; k < n; ++k) {
    const double t_now = stamp_s + h * (k + 1);
    // Wheel speeds follow the command under acceleration limits.
    const double dv = std::clamp(v_cmd - s.wheel_linear_mps, -config_.max_linear_accel_mps2 * h, config_.max_linear_accel_mps2 * h);
    const double dw = std::clamp(w_cmd - s.wheel_angular_rps, -config_.max_angular_accel_rps2 * h, config_.max_angular_accel_rps2 * h);
    s.wheel_linear_mps += dv;
    s.wheel_angular_rps += dw;
    // Slope along the direction of travel (J §5 uses pitch in the heading frame).
    const GroundTruth gt = world_->groundTruth(s.x_m, s.y_m);
    const Eigen::Vector2d grad = world_->groundGradient(s.x_m, s.y_m);
    const Eigen::Vector2d heading(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
    s.slope_deg = std::atan(grad.dot(heading)) * 180.0 / kPi;
    const double travel_slope = s.wheel_linear_mps >= 0.0 ? s.slope_deg : -s.slope_deg;
    s.slip = std::min(gt.slip.slip(travel_slope), 1.0);
    // Tall grass drags on the body: a speed loss on top of slip.
    const double keep = (1.0 - s.slip) * (1.0 - gt.drag);
    const double v = s.wheel_linear_mps * keep;
    const double w = s.wheel_angular_rps * (1.0 - gt.drag);
    // v is along the ground surface; its horizontal part moves the planar
    // pose. Midpoint integration of the unicycle model.
    const double v_xy = v * std::cos(std::atan(grad.dot(heading)));
    const double yaw_mid = s.yaw_rad + 0.5 * w * h;
    const double nx = s.x_m + v_xy * std::cos(yaw_mid) * h;
    const double ny = s.y_m + v_xy * std::sin(yaw_mid) * h;
    const double nyaw = wrapAngle(s.yaw_rad + w * h);
    int prim = -1;
    if (firstContact(nx, ny, nyaw, 0.0, prim) >= 0) {
      // Bisect the sub-step for the contact pose (free at lo, touching at hi).
      double lo = 0.0, hi = 1.0;
      for (int b = 0; b < 14; ++b) {
        const double mid = 0.5 * (lo + hi);
        int p2 = -1;
        if (firstContact(s.x_m + (nx - s.x_m) * mid, s.y_m + (ny - s.y_m) * mid,
                         s.yaw_rad + wrapAngle(nyaw - s.yaw_rad) * mid, 0.0, p2) >= 0) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      const double cx = s.x_m + (nx - s.x_m) * hi, cy = s.y_m + (ny - s.y_m) * hi;
      const double cyaw = s.yaw_rad + wrapAngle(nyaw - s.yaw_rad) * hi;
      int contact_prim = -1;
      const int sample = firstContact(cx, cy, cyaw, 0.0, contact_prim);
      if (!s.in_contact && sample >= 0) {
        BumperEvent e;
        e.stamp_s = t_now;
        e.contact_base = samples_base_[static_cast<std::size_t>(sample)];
        e.contact_map = poseAt(cx, cy, cyaw) * e.contact_base;
        e.obstacle = world_->primitives()[static_cast<std::size_t>(contact_prim)].cls;
        e.object_id = world_->primitives()[static_cast<std::size_t>(contact_prim)].object_id;
        events.push_back(e);
      }
      s.in_contact = true;
      // Stop at the last free pose; the wheels stall.
      s.x_m += (nx - s.x_m) * lo;
      s.y_m += (ny - s.y_m) * lo;
      s.yaw_rad = wrapAngle(s.yaw_rad + wrapAngle(nyaw - s.yaw_rad) * lo);
      s.wheel_linear_mps = 0.0;
      s.wheel_angular_rps = 0.0;
      s.linear_mps = 0.0;
      s.angular_rps = 0.0;
      settle(s);
      continue;
    }
    s.x_m = nx;
    s.y_m = ny;
    s.yaw_rad = nyaw;
    s.linear_mps = v;
    s.angular_rps = w;
    settle(s);
    if (s.in_contact) {
      int p2 = -1;
      if (firstContact(s.x_m, s.y_m, s.yaw_rad, config_.release_margin_m, p2) < 0) s.in_contact = false;
    }
  }
}

}  // namespace farsight::sim

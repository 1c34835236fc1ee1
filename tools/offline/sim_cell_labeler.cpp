#include "tools/offline/sim_cell_labeler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string_view>

#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"
#include "services/geometry/core/cell_classifier.hpp"
#include "services/geometry/core/cell_record.hpp"
#include "services/geometry/core/geometry_frame_processor.hpp"

namespace farsight::offline {
namespace {

int classOfCost(std::uint8_t cost) {
  if (cost >= grid::kCostLethal) return 3;
  if (cost >= grid::kCostHigh) return 2;
  if (cost >= grid::kCostIntermediate) return 1;
  return 0;
}

// Highest geometric cost over a 3x3 grid of points inside the cell.
int cellLabel(const sim::World& world, grid::CellIndex cell, double resolution_m) {
  std::uint8_t cost = grid::kCostLow;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double x = (cell.ix + (i + 0.5) / 3.0) * resolution_m;
      const double y = (cell.iy + (j + 0.5) / 3.0) * resolution_m;
      cost = std::max(cost, world.groundTruth(x, y).geometric_cost);
    }
  }
  return classOfCost(cost);
}

// The stereo head's plane (base_link) in odom (here: the true map frame).
geometry::GroundPlane planeInOdom(const stereo::Plane& plane_base, const Eigen::Isometry3d& T_odom_base) {
  geometry::GroundPlane g;
  const Eigen::Vector3d n = T_odom_base.linear() * plane_base.normal_base.cast<double>();
  g.normal_odom = n.cast<float>();
  g.offset_m = static_cast<float>(plane_base.offset_m - n.dot(T_odom_base.translation()));
  return g;
}

// Wanders towards random waypoints inside the scenario's bounds, turning away
// from what the truth says is lethal just ahead and backing off after a
// bumper hit: a driver that sees many obstacles up close without getting stuck.
class Wanderer {
 public:
  Wanderer(const sim::Scenario& scenario, std::uint32_t seed) : scenario_(scenario), rng_(seed) { pickWaypoint(); }

  sim::DriveCommand command(const sim::World& world, const sim::RobotState& s, bool bumped) {
    if (bumped) reverse_s_ = 1.0;
    if (reverse_s_ > 0.0) return {-0.4, 0.6};
    const Eigen::Vector2d p(s.x_m, s.y_m);
    if ((waypoint_ - p).norm() < 2.0) pickWaypoint();
    const Eigen::Vector2d heading(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
    const Eigen::Vector2d left(-heading.y(), heading.x());
    for (double ahead : {1.2, 2.0}) {
      for (double side : {-0.35, 0.0, 0.35}) {
        const Eigen::Vector2d q = p + ahead * heading + side * left;
        if (world.groundTruth(q.x(), q.y()).geometric_cost >= grid::kCostLethal) return {0.2, turn_sign_ * 0.9};
      }
    }
    const Eigen::Vector2d to = waypoint_ - p;
    double error = std::atan2(to.y(), to.x()) - s.yaw_rad;
    error = std::remainder(error, 2.0 * std::numbers::pi);
    return {std::abs(error) > 1.0 ? 0.3 : 1.0, std::clamp(1.5 * error, -0.8, 0.8)};
  }
  void advance(double dt_s) { reverse_s_ = std::max(0.0, reverse_s_ - dt_s); }

 private:
  void pickWaypoint() {
    // Inside the bounds with a margin, so the robot stays where the world has content.
    const Eigen::Vector2d lo = scenario_.bounds_min_map + Eigen::Vector2d::Constant(5.0);
    const Eigen::Vector2d hi = scenario_.bounds_max_map - Eigen::Vector2d::Constant(5.0);
    std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
    waypoint_ = {ux(rng_), uy(rng_)};
    turn_sign_ = std::uniform_int_distribution<int>(0, 1)(rng_) == 0 ? -1.0 : 1.0;
  }

  const sim::Scenario& scenario_;
  std::mt19937 rng_;
  Eigen::Vector2d waypoint_ = Eigen::Vector2d::Zero();
  double turn_sign_ = 1.0;
  double reverse_s_ = 0.0;
};

}  // namespace

Status SimLabelConfig::validate() const {
  if (scenarios.empty()) return makeError("scenarios: at least one is needed");
  if (!(seconds_per_scenario > 0.0)) return makeError("seconds_per_scenario: must be > 0");
  if (!(frame_period_s > 0.0)) return makeError("frame_period_s: must be > 0");
  if (min_points_per_cell < 1) return makeError("min_points_per_cell: must be >= 1");
  if (max_per_class_per_scenario < 0) return makeError("max_per_class_per_scenario: must be >= 0");
  if (Status s = sim_stereo.validate(); !s) return makeError("sim_stereo." + s.error().message);
  if (Status s = geometry.validate(); !s) return makeError("geometry." + s.error().message);
  return okStatus();
}

Status forEachSimCell(const SimLabelConfig& config, const SimCellVisitor& visit, const SimLabelCallback& progress) {
  if (Status s = config.validate(); !s) return s;
  auto processor = geometry::GeometryFrameProcessor::create(config.geometry);
  if (!processor) return processor.error();
  geometry::GeometryFrameOutput cells;
  std::vector<Eigen::Vector3f> points_odom;
  constexpr double kDt = 0.02;
  int visited = 0;

  for (std::size_t si = 0; si < config.scenarios.size(); ++si) {
    const std::string& name = config.scenarios[si];
    auto scenario = sim::loadScenarioByNameOrPath(name);
    if (!scenario) return scenario.error();
    auto run = SimStereoRun::create(*scenario, config.sim_stereo);
    if (!run) return makeError("scenario " + name + ": " + run.error().message);
    Wanderer driver(*scenario, config.seed + static_cast<std::uint32_t>(si));
    double next_frame_s = 0.0;
    for (double t = 0.0; t < config.seconds_per_scenario; t += kDt) {
      if (t >= next_frame_s) {
        next_frame_s += config.frame_period_s;
        for (int head = 0; head < run->headCount(); ++head) {
          auto o = run->observe(head);
          if (!o) return makeError("scenario " + name + ": " + o.error().message);
          const HeadObservation& obs = **o;
          const Eigen::Isometry3d& T_odom_base = obs.T_map_base_true;
          points_odom.clear();
          for (const auto& p : obs.stereo.clouds->in_range_base.points_base) {
            points_odom.push_back((T_odom_base * p.cast<double>()).cast<float>());
          }
          geometry::GeometryFrameInput input;
          input.points_odom = points_odom;
          input.T_odom_base = T_odom_base.cast<float>();
          input.T_odom_camera = (T_odom_base * obs.frame.camera.T_base_camera).cast<float>();
          input.stamp_s = obs.frame.stamp_s;
          const auto& gp = obs.stereo.ground_plane;
          if (gp.valid) input.ground_plane_odom = planeInOdom(gp.plane, T_odom_base);
          if (Status s = processor->process(input, cells); !s) return makeError("scenario " + name + ": " + s.error().message);
          for (const auto& c : cells.cells) {
            if (static_cast<int>(c.point_count) < config.min_points_per_cell) continue;
            const int label = cellLabel(run->simulator().world(), c.cell, config.geometry.resolution_m);
            visit(SimCell{si, c, label, run->simulator().world()});
            ++visited;
          }
        }
        if (progress) progress({name, t, config.seconds_per_scenario, visited});
      }
      const bool bumped = !run->simulator().takeBumperEvents().empty();
      const sim::DriveCommand cmd = driver.command(run->simulator().world(), run->simulator().robotState(), bumped);
      run->simulator().step(kDt, cmd);
      driver.advance(kDt);
    }
  }
  return okStatus();
}

Result<learn::LabelledSet> collectSimLabels(const SimLabelConfig& config, const SimLabelCallback& progress) {
  learn::LabelledSet set;
  set.name = "sim-cells";
  set.feature_names = geometry::cellFeatureNames();
  for (std::string_view n : learn::kCostClassNames) set.class_names.emplace_back(n);

  // Per scenario and class, subsampled once all are in.
  std::vector<std::array<std::vector<learn::LabelledSample>, 4>> by_class(config.scenarios.size());
  const Status visited = forEachSimCell(
      config,
      [&](const SimCell& c) {
        learn::LabelledSample sample;
        sample.features.reserve(geometry::kCellFeatureCount + geometry::kVoxelFeatureCount);
        for (int k = 0; k < geometry::kCellFeatureCount + geometry::kVoxelFeatureCount; ++k) {
          sample.features.push_back(geometry::cellFeatureColumn(c.record, k));
        }
        sample.label = c.label;
        sample.source = config.scenarios[c.scenario_index];
        by_class[c.scenario_index][static_cast<std::size_t>(c.label)].push_back(std::move(sample));
      },
      progress);
  if (!visited) return visited.error();

  for (std::size_t si = 0; si < by_class.size(); ++si) {
    std::mt19937 rng(config.seed * 7919u + static_cast<std::uint32_t>(si));
    for (auto& samples : by_class[si]) {
      if (config.max_per_class_per_scenario > 0 &&
          static_cast<int>(samples.size()) > config.max_per_class_per_scenario) {
        std::shuffle(samples.begin(), samples.end(), rng);
        samples.resize(static_cast<std::size_t>(config.max_per_class_per_scenario));
      }
      for (auto& s : samples) set.samples.push_back(std::move(s));
    }
  }
  if (Status s = set.validate(); !s) return s.error();
  return set;
}

}  // namespace farsight::offline

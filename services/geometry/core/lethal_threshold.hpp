#pragma once
// LethalThreshold: H §II.A's lethality threshold on classified cell costs,
// adjusted by bumper feedback. A cell is lethal when its cost is at or above
// the threshold. On a bumper hit, the cells that could plausibly have caused
// it — those under the bumper at the robot's pose of the hit, from a short
// history of classified cells (the obstacle itself is usually too close for
// stereo by then) — are looked up, the most expensive is blamed, and the
// threshold drops so that a cell that expensive is lethal from now on; never
// below a configured floor, because blame assignment is imperfect (H; J §3:
// about six cells are under the bumper at any time).
//
// The threshold is state: state() / a restored LethalThresholdState carry it
// across restarts (the service persists and publishes it).
// Not thread safe.

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "common/core/result.hpp"
#include "common/grid/cell_index.hpp"

namespace farsight::geometry {

struct LethalThresholdConfig {
  double initial_threshold = 200.0;  // H cost scale (25..255); H: "an arbitrary figure at first"
  double floor = 140.0;              // the threshold never goes below this
  double margin = 5.0;               // a blamed cell of cost c sets the threshold to c - margin ("similarly expensive")
  double resolution_m = 0.2;         // of the cells observed
  // Footprint in base_link at the hit: cells overlapping
  // [bumper_front_m - depth_behind_m, bumper_front_m + reach_ahead_m] x
  // [-half_width_m, half_width_m], or whose centre is within
  // contact_radius_m of the contact point (horizontally). Defaults: the
  // simulator's robot (bumper face 0.45 m ahead of the control point,
  // 0.76 m wide).
  double bumper_front_m = 0.45;
  double reach_ahead_m = 0.25;
  double depth_behind_m = 0.15;
  double half_width_m = 0.40;
  double contact_radius_m = 0.2;
  double history_s = 10.0;  // cells observed longer before the hit than this are not blamed
  std::size_t max_history_cells = 50000;

  // Errors name the field ("floor: must be <= initial_threshold").
  Status validate() const;
};

struct LethalThresholdState {
  double threshold = 200.0;
  std::uint64_t bumper_events = 0;
  std::uint64_t adjustments = 0;  // events that lowered the threshold
  std::uint64_t unexplained = 0;  // events with no remembered cell under the bumper

  // YAML mapping of the four keys above. fromYaml errors name the key
  // (missing keys keep their defaults; unknown keys and non-finite or
  // out-of-scale thresholds are errors).
  std::string toYaml() const;
  static Result<LethalThresholdState> fromYaml(const std::string& text);
  friend bool operator==(const LethalThresholdState&, const LethalThresholdState&) = default;
};

// A bumper contact as the sim / robot reports it, in odom.
struct BumperContact {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();  // control point at the contact
  Eigen::Vector3d contact_odom = Eigen::Vector3d::Zero();
};

struct BlameResult {
  bool found = false;  // some remembered cell was under the bumper
  grid::CellIndex culprit;
  double culprit_cost = 0.0;
  int candidates = 0;
  double threshold_before = 0.0;
  double threshold_after = 0.0;
};

class LethalThreshold {
 public:
  // `restored`: state from an earlier run; its threshold is clamped into
  // [floor, initial_threshold] (the threshold only ever comes down from the
  // configured start). Errors: the config's validate().
  static Result<LethalThreshold> create(const LethalThresholdConfig& config,
                                        std::optional<LethalThresholdState> restored = std::nullopt);

  // Remembers a classified cell seen at stamp_s [s] with cost (H scale) and
  // H eq. 5-8 confidence. As in H's stereo grid, an observation replaces the
  // remembered one when its confidence is at least as high, or when the
  // remembered one is older than history_s. Non-finite input is ignored.
  void observe(double stamp_s, grid::CellIndex cell, double cost, double confidence);

  // Blames the most expensive remembered cell under the bumper and lowers
  // the threshold to its cost - margin (not below the floor, never up).
  BlameResult onBumper(const BumperContact& contact);

  bool isLethal(double cost) const { return cost >= state_.threshold; }
  double threshold() const { return state_.threshold; }
  const LethalThresholdState& state() const { return state_; }
  std::size_t historySize() const { return history_.size(); }

 private:
  struct Seen {
    double cost;
    double confidence;
    double stamp_s;
  };
  explicit LethalThreshold(const LethalThresholdConfig& config) : config_(config) {}
  void prune(double now_s);

  LethalThresholdConfig config_;
  LethalThresholdState state_;
  std::unordered_map<grid::CellIndex, Seen, grid::CellIndexHash> history_;
};

}  // namespace farsight::geometry

#pragma once
// LayerScore: how well a cost layer on the bus matches the simulator's truth,
// per range band from the robot, as the closed-loop harness sees it. The
// offline evaluations score pixels of recorded frames; this scores what the
// map actually receives (after placement, shadow trimming and rasterising),
// which is what the planner acts on.
//
// Truth per cell centre (sim::World::groundTruth, the geometric cost a
// geometry classifier is trained on): obstacle = lethal, traversable = at
// most intermediate (grass, tall grass), others (high slopes) not scored.
// A cell predicts "not traversable" when its cost >= 128 or it is flagged
// lethal (the appearance learners' threshold, H's scale). Balanced error =
// mean of the obstacle miss rate and the traversable false-alarm rate, so that
// calling everything lethal (or nothing) scores 50 %.
#include <array>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "common/bus/messages.hpp"
#include "common/core/result.hpp"
#include "common/grid/cell_index.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::cli {

class LayerScore {
 public:
  // band_edges_m: ascending distances, e.g. {0, 12, 25, 40} -> bands 0-12, 12-25, 25-40 m.
  LayerScore(const sim::World& world, std::vector<double> band_edges_m);

  // Every known cell of one grid (frame map), ranged from robot_map.
  void add(const msg::CostGrid& grid, const Eigen::Vector2d& robot_map);
  // One cell of resolution_m whose centre is centre_map (frame map); flagged
  // = the layer calls it not traversable.
  void addCell(const Eigen::Vector2d& centre_map, double resolution_m, bool flagged, const Eigen::Vector2d& robot_map);

  struct Band {
    double from_m = 0, to_m = 0;
    long obstacles = 0, obstacles_missed = 0;
    long traversable = 0, traversable_flagged = 0;
    double missRatePct() const;         // -1 when no obstacle cell was seen
    double falseAlarmRatePct() const;   // -1 when no traversable cell was seen
    double balancedErrorPct() const;    // -1 unless both classes were seen
    Band& operator+=(const Band& other);  // same band of another run
  };
  const std::vector<Band>& bands() const { return bands_; }

  // A picture of every scored cell's last verdict (map frame, x right, y up,
  // 0.2 m cells): green traversable and called so, red traversable flagged
  // (false alarm), blue obstacle missed, black obstacle flagged; grey not
  // scored. Errors: nothing was scored, or the PNG cannot be written.
  Status writeVerdictPng(const std::string& path) const;

 private:
  enum class Verdict : std::uint8_t { kTraversableOk, kFalseAlarm, kMissed, kObstacleOk };
  const sim::World& world_;
  std::vector<Band> bands_;
  std::unordered_map<grid::CellIndex, Verdict, grid::CellIndexHash> verdicts_;
  double resolution_m_ = 0.2;
};

// key=value lines per band: <prefix>_balanced_error_pct_<from>_<to>=, _miss_pct_, _false_alarm_pct_, _cells_.
std::string bandKeyValues(const std::string& prefix, const std::vector<LayerScore::Band>& bands);

}  // namespace farsight::cli

#pragma once
// Fusing the placed appearance cells of successive frames: each cell keeps a
// weighted vote of its views, high (cost >= high_cost) against not, with
// each side's mean cost; a frame's cells are published with the mean of the
// side that weighs more.
//
// Off by default: it makes the cells better but the closed loop slower.
// `farsight sim-test --layers all`, one run each, fusion off / this vote /
// one mean over all views (tried first):
//   forest_path  159.0 / 220.0 / 235.0 s to the goal; cells at 12-25 m:
//                balanced error 23.8 / 16.9 / 13.3 %, false alarms
//                35.6 / 25.8 / 19.7 %;
//   open_field   135.4 / 138.8 / 184.6 s.
// A mean turns disagreeing views into intermediate costs over wide areas,
// which a cost-weighted planner prices like a wall. The vote keeps costs
// bimodal, but a few far views still outlast the first near one, which
// latest-wins takes at once, and the planner decides on what is near
// (`sim-test --layers oracle --oracle-max-range 10` is as fast as 40 m).
//
// Why: a far cell's position comes from stereo range or the ground plane,
// both of which scatter obstacle pixels along their rays from frame to
// frame (2 m at 15 m for a quarter pixel of 320x240 disparity). With the
// latest view winning, every frame's scatter lands on the ground between
// obstacles and stays there until a nearer view overwrites it; in
// forest_path's wood the track between bushes closes long before the robot
// is near. A bush is high in most views of its cells, the track's cells only
// in a few, so the vote keeps the one and clears the other.
//
// A view from r metres weighs min(1, (reference_range_m / r)^2): stereo's
// range error grows with r^2, so a near view outweighs far ones. A cell's
// kept weight is capped at max_weight, so old views fade as new ones come and
// the cell follows a changed scene. Cells not seen for forget_after_s are
// dropped (memory follows the area seen recently). Deterministic; not
// thread safe.
#include <cstddef>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "common/grid/cell_index.hpp"
#include "services/appearance/core/placement.hpp"

namespace farsight::appearance {

struct CellFusionConfig {
  bool enabled = false;            // false: every frame's cells as placed (the latest view wins in the map)
  double reference_range_m = 10.0;  // views this near weigh 1 [m]
  double max_weight = 10.0;         // weight a cell keeps: ten near views
  double forget_after_s = 60.0;     // cells unseen this long are dropped [s]

  Status validate() const;  // names the bad field
  // The `fusion:` section's keys (enabled, reference_range_m, max_weight, forget_after_s).
  void read(const config::ConfigReader& section);
};

class CellFusion {
 public:
  explicit CellFusion(CellFusionConfig config = {}, std::uint8_t high_cost = kTraversableBelow)
      : config_(config), high_cost_(high_cost) {}

  // Folds one frame's cells (placed by a camera at camera_xy, in the cells'
  // frame, at stamp_s) into the store and returns them in the same order
  // with their fused costs (rounded, 1-255). With fusion disabled, returns
  // them unchanged. Taken by value: a caller that moves its cells in pays
  // no copy.
  std::vector<RasterCell> fuse(std::vector<RasterCell> cells, const Eigen::Vector2d& camera_xy, double cell_size_m,
                             double stamp_s);

  std::size_t size() const { return cells_.size(); }  // cells held

 private:
  struct Fused {
    struct Side {
      double mean = 0.0;    // of the views on this side
      double weight = 0.0;  // their weight
    };
    Side high, low;  // views with cost >= high_cost, and the others
    double last_seen_s = 0.0;
  };
  void forget(double now_s);

  CellFusionConfig config_;
  std::uint8_t high_cost_;
  std::unordered_map<grid::CellIndex, Fused, grid::CellIndexHash> cells_;
  double last_forget_s_ = 0.0;
};

}  // namespace farsight::appearance

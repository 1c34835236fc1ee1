#pragma once
// Labelled geometry cells from the simulator (`farsight label --sim`): the
// robot wanders through scenarios while the stereo and geometry cores run on
// its frames, and every cell the geometry core describes is labelled with the
// simulator's closed-form truth. These are the data the geometry MLP is
// trained and cross-validated on (H §II.A trained on expert-labelled cells;
// here the expert is the world model).
//
// Label of a cell: the highest GroundTruth::geometric_cost over a 3x3 grid of
// points inside it (solids lethal, slope classes, tall grass intermediate),
// as the class index 0..3 of H's costs 25/100/150/255. Poses are the true
// ones so that cells and truth line up exactly (the live service works in
// odom, which drifts). Deterministic for a given config.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/learn/labelled_set.hpp"
#include "services/geometry/core/cell_record.hpp"
#include "services/geometry/core/geometry_config.hpp"
#include "tools/offline/sim_stereo_run.hpp"

namespace farsight::offline {

struct SimLabelConfig {
  std::vector<std::string> scenarios{"open_field", "forest_path", "culdesac", "tall_grass", "slopes"};
  double seconds_per_scenario = 60.0;  // simulated driving per scenario
  double frame_period_s = 0.5;         // label one frame per head this often
  int min_points_per_cell = 3;         // cells with fewer points are left out (their features are noise)
  // Keep at most this many cells per class per scenario (0 = all), chosen at
  // random with `seed`: flat low-cost ground would otherwise swamp the set.
  int max_per_class_per_scenario = 0;
  std::uint32_t seed = 1;              // wandering and subsampling
  SimStereoConfig sim_stereo;
  geometry::GeometryConfig geometry;
  Status validate() const;
};

struct SimLabelProgress {
  std::string scenario;
  double sim_time_s = 0.0;
  double scenario_seconds = 0.0;
  int cells = 0;  // described so far, all scenarios (before subsampling)
};
using SimLabelCallback = std::function<void(const SimLabelProgress&)>;

// One cell the geometry core described (with >= min_points_per_cell points)
// and its truth label; valid during the visit only.
struct SimCell {
  std::size_t scenario_index = 0;  // into SimLabelConfig::scenarios
  const geometry::CellRecord& record;
  int label = 0;                   // class index 0..3 (low, intermediate, high, lethal)
  const sim::World& world;         // for further truth about the cell
};
using SimCellVisitor = std::function<void(const SimCell&)>;

// Drives through the scenarios and visits every described cell of every
// labelled frame, in a deterministic order. Errors: a bad config, an unknown
// scenario, a stereo or geometry failure.
Status forEachSimCell(const SimLabelConfig& config, const SimCellVisitor& visit, const SimLabelCallback& progress = {});

// The labelled set of those cells (features in geometry::cellFeatureNames()
// order), subsampled per scenario and class. Errors: as forEachSimCell.
Result<learn::LabelledSet> collectSimLabels(const SimLabelConfig& config, const SimLabelCallback& progress = {});

}  // namespace farsight::offline

#pragma once
// How the geometry classifier judges simulator cells against the truth, next
// to the obvious alternative of thresholding height variation alone: the
// point of H's feature set is that tall grass is tall but penetrable, so a
// height test marks it lethal while the MLP, which also sees density and the
// points' spread, does not (`farsight eval geometry`).
//
// Two height baselines: a fixed step height a designer would pick for the
// robot (`step_height_m`), and the one given its best chance, the highest
// threshold that still catches as many truly lethal cells as the MLP does
// (equal recall), so any extra tall grass it marks is the price of height alone.
#include <cstdint>

#include "common/core/result.hpp"
#include "services/geometry/core/cell_classifier.hpp"
#include "tools/offline/sim_cell_labeler.hpp"

namespace farsight::offline {

struct CellTally {
  int cells = 0;
  int lethal_by_mlp = 0;           // cost >= the lethal threshold
  int lethal_by_equal_recall = 0;  // height variation >= the equal-recall threshold
  int lethal_by_step = 0;          // height variation >= the step height
  static double pct(int n, int of) { return of > 0 ? 100.0 * n / of : 0.0; }
};

struct SimGeometryEvaluation {
  double lethal_threshold = 0.0;           // H cost the MLP's cells were cut at
  double step_height_m = 0.0;              // the fixed height variation threshold
  double equal_recall_height_m = 0.0;      // the equal-recall height variation threshold
  CellTally tall_grass;                    // cells whose every truth sample is tall grass
  CellTally tall_grass_interior;           // of those, >= 1 m inside the field (seen from above, not its front face)
  CellTally lethal;                        // cells labelled lethal (solid obstacles)
  CellTally traversable;                   // every other cell (low, intermediate, high)
  double mean_tall_grass_height_variation_m = 0.0;
  double mean_tall_grass_cost = 0.0;
};

// Errors: as forEachSimCell, or a classifier failure.
Result<SimGeometryEvaluation> evaluateGeometryOnSim(const SimLabelConfig& config, geometry::CellClassifier& classifier,
                                                    double lethal_threshold, double step_height_m);

}  // namespace farsight::offline

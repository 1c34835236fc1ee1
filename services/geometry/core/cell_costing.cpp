#include "services/geometry/core/cell_costing.hpp"

namespace farsight::geometry {

Status classifyCells(std::span<const CellRecord> cells, double stamp_s, CellClassifier& classifier,
                     LethalThreshold& lethal, std::vector<CellClass>& classes, std::vector<ClassifiedCell>& out) {
  if (Status s = classifier.classify(cells, classes); !s) return s;
  out.resize(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    ClassifiedCell& c = out[i];
    c.record = cells[i];
    c.activations = classes[i].activations;
    // A ditch's floor looks like flat ground to the classifier (GeometryConfig::negative_obstacle).
    c.cost = c.record.negative_obstacle ? std::uint8_t{255} : classes[i].cost;
    lethal.observe(stamp_s, c.record.cell, c.cost, c.record.confidence);
    c.lethal = lethal.isLethal(c.cost);
  }
  return okStatus();
}

}  // namespace farsight::geometry

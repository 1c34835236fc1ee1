#pragma once
// The last step of farsight-geometry's per-frame path, after
// GeometryFrameProcessor: a frame's cell records classified (H §II.A),
// costed and judged by the bumper-adapted lethal threshold. In the core so
// that a tool scoring the geometry service's output runs the same step.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "common/core/result.hpp"
#include "services/geometry/core/cell_classifier.hpp"
#include "services/geometry/core/cell_record.hpp"
#include "services/geometry/core/lethal_threshold.hpp"

namespace farsight::geometry {

// A classified cell: the core's record plus what the classifier and the
// lethal threshold said about it.
struct ClassifiedCell {
  CellRecord record;
  std::array<float, 4> activations{};  // low, intermediate, high, lethal
  std::uint8_t cost = 0;               // H scale
  bool lethal = false;
};

// Classifies `cells` into `out` (one per record, same order): the
// classifier's H cost, except on a ditch's or hole's floor
// (CellRecord::negative_obstacle), which looks like flat ground to the
// classifier and is lethal (255). Each cell is then observed by `lethal` at
// stamp_s [s], in order, and marked lethal by its current threshold.
// `classes` is scratch, reused across calls. Errors: the classifier's (then
// nothing was observed). Not thread safe (the classifier and the threshold
// are changed).
Status classifyCells(std::span<const CellRecord> cells, double stamp_s, CellClassifier& classifier,
                     LethalThreshold& lethal, std::vector<CellClass>& classes, std::vector<ClassifiedCell>& out);

}  // namespace farsight::geometry

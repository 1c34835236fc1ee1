#pragma once
// Hand labelling of geometry cells, file-driven (H §II.A: the expert steps
// through logged runs and adds the cells the classifier got wrong):
//   1. `farsight label --capture run.pb` records the cells farsight-geometry
//      publishes (features, its class, place and stamp) while a run or a
//      replay goes on;
//   2. `farsight label --list run.pb` prints them as CSV to find the wrong ones
//      (or look at the map in the viewer);
//   3. a labels file names regions of `map` (optionally a time window) and
//      the class the cells there really are;
//   4. `farsight label --relabel run.pb --labels labels.yaml --out hand.pb`
//      keeps the captured cells inside the regions with those classes, and
//      `farsight train geometry --data sim.pb --data hand.pb` trains on both.
//
// Labels file (YAML):
//   labels:
//     - {class: lethal, x: [10.0, 11.2], y: [-0.6, 0.4]}           # [m] in map, min and max
//     - {class: intermediate, x: [14, 20], y: [-3, 3], stamps: [120.0, 140.5]}  # only frames in [s]
// A cell inside several regions takes the class of the last one, so a small
// correction can follow a broad one.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/core/result.hpp"
#include "common/learn/labelled_set.hpp"

namespace farsight::offline {

struct LabelRegion {
  int label = 0;  // index into the data set's class names
  double x_min_m = 0.0, x_max_m = 0.0;
  double y_min_m = 0.0, y_max_m = 0.0;
  std::optional<std::pair<double, double>> stamps_s;  // [first, last], inclusive
  bool contains(const learn::SampleOrigin& o) const;
};

// Errors name the file and key: a missing file, an unknown class, an empty
// or inverted range, a typo'd key.
Result<std::vector<LabelRegion>> readLabelRegions(const std::string& path, const std::vector<std::string>& class_names);

// The captured cells inside a region, labelled by it, tagged "hand:<tag>".
// Errors: a captured sample without an origin (not a capture), or a capture
// no region matches (nothing to learn: the regions are probably in the wrong frame).
Result<learn::LabelledSet> applyHandLabels(const learn::LabelledSet& capture, const std::vector<LabelRegion>& regions,
                                           const std::string& tag);

// One line per captured cell: stamp_s,x_m,y_m,class,<features...>, with a header.
std::string captureCsv(const learn::LabelledSet& capture);

}  // namespace farsight::offline

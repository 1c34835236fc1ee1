#include "tools/offline/sim_geometry_eval.hpp"

#include <algorithm>

#include "common/grid/cell_index.hpp"
#include <vector>

namespace farsight::offline {
namespace {

constexpr int kLethalClass = 3;

// Every one of a 3x3 grid of points inside the cell is tall grass: the cell
// holds nothing else a classifier could rightly call lethal.
bool isAllTallGrass(const sim::World& world, grid::CellIndex cell, double resolution_m) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double x = (cell.ix + (i + 0.5) / 3.0) * resolution_m;
      const double y = (cell.iy + (j + 0.5) / 3.0) * resolution_m;
      if (world.groundTruth(x, y).cls != sim::SemanticClass::TallGrass) return false;
    }
  }
  return true;
}

// Tall grass at least `margin_m` from the field's edge in x and y: cells a
// camera sees from above, not the field's front face.
bool isGrassInterior(const sim::World& world, grid::CellIndex cell, double resolution_m, double margin_m) {
  const Eigen::Vector2d c = grid::cellCenter(cell, resolution_m);
  for (const auto& o : {Eigen::Vector2d(margin_m, 0), Eigen::Vector2d(-margin_m, 0), Eigen::Vector2d(0, margin_m),
                        Eigen::Vector2d(0, -margin_m)}) {
    if (world.groundTruth(c.x() + o.x(), c.y() + o.y()).cls != sim::SemanticClass::TallGrass) return false;
  }
  return true;
}

struct Observed {
  enum class Kind { kTallGrass, kLethal, kOther } kind;
  bool grass_interior;
  float height_variation_m;
  std::uint8_t cost;
};

}  // namespace

Result<SimGeometryEvaluation> evaluateGeometryOnSim(const SimLabelConfig& config, geometry::CellClassifier& classifier,
                                                    double lethal_threshold, double step_height_m) {
  std::vector<Observed> observed;
  std::vector<geometry::CellClass> classes;
  Status failure = okStatus();
  const Status visited = forEachSimCell(config, [&](const SimCell& c) {
    if (!failure) return;
    if (Status s = classifier.classify({&c.record, 1}, classes); !s) {
      failure = s;
      return;
    }
    Observed::Kind kind = Observed::Kind::kOther;
    bool interior = false;
    if (c.label == kLethalClass) {
      kind = Observed::Kind::kLethal;
    } else if (isAllTallGrass(c.world, c.record.cell, config.geometry.resolution_m)) {
      kind = Observed::Kind::kTallGrass;
      interior = isGrassInterior(c.world, c.record.cell, config.geometry.resolution_m, 1.0);
    }
    observed.push_back({kind, interior, c.record.features[geometry::kHeightVariation], classes[0].cost});
  });
  if (!visited) return visited.error();
  if (!failure) return failure.error();

  SimGeometryEvaluation e;
  e.lethal_threshold = lethal_threshold;
  e.step_height_m = step_height_m;
  // Equal recall: the MLP catches m lethal cells; the height test catches as
  // many when its threshold is the m-th largest height variation among them.
  std::vector<float> lethal_hv;
  int mlp_hits = 0;
  for (const auto& o : observed) {
    if (o.kind != Observed::Kind::kLethal) continue;
    lethal_hv.push_back(o.height_variation_m);
    if (o.cost >= lethal_threshold) ++mlp_hits;
  }
  if (mlp_hits > 0) {
    std::sort(lethal_hv.begin(), lethal_hv.end(), std::greater<>());
    e.equal_recall_height_m = lethal_hv[static_cast<std::size_t>(mlp_hits - 1)];
  } else {
    e.equal_recall_height_m = lethal_hv.empty() ? 0.0 : lethal_hv.front() + 1.0;  // catches none either
  }

  double hv_sum = 0.0, cost_sum = 0.0;
  for (const auto& o : observed) {
    CellTally& t = o.kind == Observed::Kind::kTallGrass ? e.tall_grass
                   : o.kind == Observed::Kind::kLethal  ? e.lethal
                                                        : e.traversable;
    for (CellTally* tally : {&t, o.grass_interior ? &e.tall_grass_interior : nullptr}) {
      if (tally == nullptr) continue;
      ++tally->cells;
      if (o.cost >= lethal_threshold) ++tally->lethal_by_mlp;
      if (o.height_variation_m >= e.equal_recall_height_m) ++tally->lethal_by_equal_recall;
      if (o.height_variation_m >= step_height_m) ++tally->lethal_by_step;
    }
    if (o.kind == Observed::Kind::kTallGrass) {
      hv_sum += o.height_variation_m;
      cost_sum += o.cost;
    }
  }
  if (e.tall_grass.cells > 0) {
    e.mean_tall_grass_height_variation_m = hv_sum / e.tall_grass.cells;
    e.mean_tall_grass_cost = cost_sum / e.tall_grass.cells;
  }
  return e;
}

}  // namespace farsight::offline

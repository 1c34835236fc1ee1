// farsight-bench-map: GlobalMap's cloud insertion next to plain
// OcTree::insertPointCloud and insertPointCloud with discretize on the same
// cloud, resolution and max range, with the leaf agreement of GlobalMap's
// tree against the plain call's; then the fusion of whole frames (octree
// insertion + geometry cells + appearance grid + layer update + changed
// tiles) as the robot drives on.
// Prints key=value lines. Times are medians over --reps [ms] on this thread:
// *_ms wall clock, *_cpu_ms thread CPU time (what the machine's other load
// does not inflate). Single-threaded throughout.
//
// usage: farsight-bench-map [--reps N] [--resolution M] [--max-range M] [--pitch-deg D]

#include "common/core/cli11.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <vector>

#include <octomap/OcTree.h>

#include "common/grid/cost.hpp"
#include "tests/bench/map_synthetic_scene.hpp"
#include "services/map/core/global_map.hpp"
#include "services/map/core/layered_map.hpp"
#include "services/map/core/octree_compare.hpp"

namespace {

using namespace farsight;
using Clock = std::chrono::steady_clock;

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Wall and thread-CPU time of repeated runs.
struct Timings {
  std::vector<double> wall_ms, cpu_ms;
  void time(const std::function<void()>& fn) {
    const auto t0 = Clock::now();
    const double c0 = threadCpuMs();
    fn();
    cpu_ms.push_back(threadCpuMs() - c0);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  static double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
  double wall() const { return median(wall_ms); }
  double cpu() const { return median(cpu_ms); }
};

// The geometry service's cells for the frame (about 1400 at 12 m): the
// scene's points within range_m binned
// into cells, height variation = max - min z, cost by it, confidence by H
// eq. 5-8 for the camera looking along +x.
map::GeometryFrame geometryCells(const map::bench::Scene& scene, const map::bench::SceneConfig& sc, double range_m,
                                 double resolution_m, double stamp_s) {
  struct Acc {
    float lo = 1e9f, hi = -1e9f;
  };
  std::map<std::pair<int, int>, Acc> cells;
  for (const auto& p : scene.points_map) {
    const Eigen::Vector2f d = p.head<2>() - scene.sensor_origin_map.head<2>();
    if (d.norm() > range_m) continue;
    const grid::CellIndex c = grid::cellOf(p.x(), p.y(), resolution_m);
    Acc& a = cells[{c.ix, c.iy}];
    a.lo = std::min(a.lo, p.z());
    a.hi = std::max(a.hi, p.z());
  }
  map::GeometryFrame frame;
  frame.stamp_s = stamp_s;
  const double fov = sc.hfov_deg * std::numbers::pi / 180.0;
  for (const auto& [key, a] : cells) {
    const grid::CellIndex c{key.first, key.second};
    const Eigen::Vector2d centre = grid::cellCenter(c, resolution_m) - scene.sensor_origin_map.head<2>().cast<double>();
    map::GeometryCell g;
    g.cell = c;
    g.height_variation_m = a.hi - a.lo;
    g.cost = g.height_variation_m > 0.5f ? grid::kCostLethal : (g.height_variation_m > 0.2f ? grid::kCostHigh : grid::kCostLow);
    g.lethal = g.cost == grid::kCostLethal;
    g.confidence = static_cast<float>(map::stereoConfidence(centre.y(), centre.x(), fov, 0.5));
    frame.cells.push_back(g);
  }
  return frame;
}

// The appearance learner's grid: every cell of the camera's wedge out to
// range_m, costs varying across it.
map::CostPatch appearanceGrid(const map::bench::Scene& scene, const map::bench::SceneConfig& sc, double range_m,
                              double resolution_m, double stamp_s) {
  const double half = std::tan(0.5 * sc.hfov_deg * std::numbers::pi / 180.0);
  const Eigen::Vector2d o = scene.sensor_origin_map.head<2>().cast<double>();
  map::CostPatch p;
  p.stamp_s = stamp_s;
  p.origin = grid::cellOf(o.x(), o.y() - range_m * half, resolution_m);
  p.width = static_cast<std::int32_t>(std::ceil(range_m / resolution_m));
  p.height = static_cast<std::int32_t>(std::ceil(2.0 * range_m * half / resolution_m));
  p.cost.assign(static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height), 0);
  p.flags.assign(p.cost.size(), 0);
  for (std::int32_t row = 0; row < p.height; ++row) {
    for (std::int32_t col = 0; col < p.width; ++col) {
      const Eigen::Vector2d d = grid::cellCenter({p.origin.ix + col, p.origin.iy + row}, resolution_m) - o;
      if (d.x() <= 0.5 || std::abs(d.y()) > d.x() * half || d.norm() > range_m) continue;
      const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(p.width) + static_cast<std::size_t>(col);
      p.cost[i] = static_cast<std::uint8_t>(25 + (row * 7 + col * 3) % 200);
      p.flags[i] = map::kPatchKnown;
    }
  }
  return p;
}

map::bench::Scene shifted(const map::bench::Scene& s, float dx_m) {
  map::bench::Scene out = s;
  for (auto& p : out.points_map) p.x() += dx_m;
  out.sensor_origin_map.x() += dx_m;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("GlobalMap insertion vs OcTree::insertPointCloud; fusion of one frame", "farsight-bench-map");
  int reps = 10;
  double resolution_m = 0.1;
  double max_range_m = 12.0;
  map::bench::SceneConfig scene_config;
  app.add_option("--reps", reps, "Repetitions per method (a fresh tree each) and frames fused")->check(CLI::Range(1, 1000));
  app.add_option("--resolution", resolution_m, "Octree resolution [m]")->check(CLI::PositiveNumber);
  app.add_option("--max-range", max_range_m, "Insertion max range [m]")->check(CLI::PositiveNumber);
  app.add_option("--pitch-deg", scene_config.pitch_down_deg, "Camera pitch below the horizon [deg]");
  CLI11_PARSE(app, argc, argv);

  const map::bench::Scene scene = map::bench::makeGroundPlaneScene(scene_config);
  octomap::Pointcloud cloud;
  cloud.reserve(scene.points_map.size());
  for (const auto& p : scene.points_map) cloud.push_back(p.x(), p.y(), p.z());
  const octomap::point3d origin(scene.sensor_origin_map.x(), scene.sensor_origin_map.y(), scene.sensor_origin_map.z());

  map::GlobalMapConfig gm_config;
  gm_config.resolution_m = resolution_m;
  gm_config.max_range_m = max_range_m;
  auto global = map::GlobalMap::create(gm_config);
  if (!global) {
    std::fprintf(stderr, "%s\n", global.error().message.c_str());
    return 1;
  }

  // 1. One frame into an empty tree, each method; then the same frame again
  // into the tree holding it (a map that already knows the place).
  octomap::OcTree plain_tree(resolution_m), discrete_tree(resolution_m);
  Timings plain, discrete, fast, plain_again, fast_again;
  map::InsertStats stats;
  bool failed = false;
  for (int r = 0; r < reps; ++r) {
    plain_tree.clear();
    plain.time([&] { plain_tree.insertPointCloud(cloud, origin, max_range_m, false, false); });
    plain_again.time([&] { plain_tree.insertPointCloud(cloud, origin, max_range_m, false, false); });
    discrete_tree.clear();
    discrete.time([&] { discrete_tree.insertPointCloud(cloud, origin, max_range_m, false, true); });
    global->clear();
    fast.time([&] {
      auto s = global->insertCloud(scene.points_map, scene.sensor_origin_map);
      failed = failed || !s;
      if (s) stats = *s;
    });
    fast_again.time([&] { failed = failed || !global->insertCloud(scene.points_map, scene.sensor_origin_map); });
  }
  if (failed) {
    std::fprintf(stderr, "GlobalMap::insertCloud failed\n");
    return 1;
  }
  // Agreement after one frame each.
  plain_tree.clear();
  plain_tree.insertPointCloud(cloud, origin, max_range_m, false, false);
  global->clear();
  (void)global->insertCloud(scene.points_map, scene.sensor_origin_map);
  const map::LeafAgreement agree = map::compareLeaves(plain_tree, global->octree());
  const map::LeafAgreement discrete_agree = map::compareLeaves(plain_tree, discrete_tree);

  std::printf("cloud_points=%zu image=%dx%d resolution_m=%.2f max_range_m=%.1f reps=%d\n", scene.points_map.size(),
              scene_config.width_px, scene_config.height_px, resolution_m, max_range_m, reps);
  std::printf("plain_insert_ms=%.2f discretize_insert_ms=%.2f global_map_insert_ms=%.2f\n", plain.wall(),
              discrete.wall(), fast.wall());
  std::printf("plain_insert_cpu_ms=%.2f discretize_insert_cpu_ms=%.2f global_map_insert_cpu_ms=%.2f\n", plain.cpu(),
              discrete.cpu(), fast.cpu());
  std::printf("speedup_vs_plain=%.2f speedup_vs_discretize=%.2f (cpu time)\n", plain.cpu() / fast.cpu(),
              discrete.cpu() / fast.cpu());
  std::printf("occupied_agreement_pct=%.2f free_agreement_pct=%.2f (min of recall and precision vs plain)\n",
              100.0 * agree.occupiedAgreement(), 100.0 * agree.freeAgreement());
  std::printf("occupied_recall_pct=%.2f occupied_precision_pct=%.2f free_recall_pct=%.2f free_precision_pct=%.2f\n",
              100.0 * agree.occupiedRecall(), 100.0 * agree.occupiedPrecision(), 100.0 * agree.freeRecall(),
              100.0 * agree.freePrecision());
  std::printf("discretize_occupied_agreement_pct=%.2f discretize_free_agreement_pct=%.2f\n",
              100.0 * discrete_agree.occupiedAgreement(), 100.0 * discrete_agree.freeAgreement());
  std::printf("plain_leaves=%zu discretize_leaves=%zu global_map_leaves=%zu occupied_voxels=%zu free_voxels=%zu "
              "max_range_rays=%zu ray_steps=%zu\n",
              plain_tree.getNumLeafNodes(), discrete_tree.getNumLeafNodes(), global->leafCount(), stats.occupied_voxels,
              stats.free_voxels, stats.max_range_rays, stats.ray_steps);
  std::printf("repeat_plain_insert_cpu_ms=%.2f repeat_global_map_insert_cpu_ms=%.2f repeat_speedup=%.2f\n",
              plain_again.cpu(), fast_again.cpu(), plain_again.cpu() / fast_again.cpu());

  // 2. Fusion of whole frames as the robot drives 0.2 m per frame: octree
  // insertion, the frame's geometry cells and appearance grid, the layer
  // update and the changed tiles.
  auto layered = map::LayeredMap::create({});
  global->clear();
  if (!layered) return 1;
  Timings insert, cells, appearance, update, tiles, total;
  std::size_t geometry_cells = 0, appearance_cells = 0, changed_tiles = 0;
  for (int f = 0; f < reps; ++f) {
    const map::bench::Scene frame_scene = shifted(scene, 0.2f * static_cast<float>(f));
    const double stamp_s = 0.1 * f;
    const map::GeometryFrame geometry = geometryCells(frame_scene, scene_config, 12.0, layered->resolution(), stamp_s);
    const map::CostPatch patch = appearanceGrid(frame_scene, scene_config, 40.0, layered->resolution(), stamp_s);
    geometry_cells = geometry.cells.size();
    appearance_cells = static_cast<std::size_t>(std::count(patch.flags.begin(), patch.flags.end(), map::kPatchKnown));
    total.time([&] {
      insert.time([&] { failed = failed || !global->insertCloud(frame_scene.points_map, frame_scene.sensor_origin_map); });
      cells.time([&] { failed = failed || !layered->addGeometry(geometry); });
      appearance.time([&] { failed = failed || !layered->addAppearance(patch); });
      update.time([&] { layered->update(stamp_s); });
      tiles.time([&] { changed_tiles = layered->takeChangedTiles().size(); });
    });
  }
  if (failed) return 1;
  std::printf("fusion_frames=%d geometry_cells=%zu appearance_cells=%zu changed_tiles_last=%zu\n", reps, geometry_cells,
              appearance_cells, changed_tiles);
  std::printf("fusion_octree_insert_ms=%.2f fusion_geometry_ms=%.2f fusion_appearance_ms=%.2f fusion_update_ms=%.2f "
              "fusion_tiles_ms=%.2f fusion_frame_ms=%.2f fusion_frame_cpu_ms=%.2f\n",
              insert.wall(), cells.wall(), appearance.wall(), update.wall(), tiles.wall(), total.wall(), total.cpu());
  std::printf("fusion_cells_only_cpu_ms=%.2f map_bytes=%zu octree_bytes=%zu octree_leaves=%zu\n",
              cells.cpu() + appearance.cpu() + update.cpu() + tiles.cpu(), layered->bytesUsed(), global->memoryBytes(),
              global->leafCount());
  return 0;
}

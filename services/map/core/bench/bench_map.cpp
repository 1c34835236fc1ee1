// farsight-bench-map: GlobalMap's cloud insertion next to plain
// OcTree::insertPointCloud and insertPointCloud with discretize on the same
// cloud, resolution and max range, with the leaf agreement of GlobalMap's
// tree against the plain call's; then the fusion of one frame.
// Prints key=value lines; times are medians over --reps [ms], one core.
//
// usage: farsight-bench-map [--reps N] [--resolution M] [--max-range M]

// GCC 12 reports a false -Wnull-dereference inside CLI11's inlined string
// splitting (CLI/StringTools.hpp), not in this file's code.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

#include <octomap/OcTree.h>

#include "services/map/core/bench/synthetic_scene.hpp"
#include "services/map/core/global_map.hpp"
#include "services/map/core/octree_compare.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace farsight;
  CLI::App app("GlobalMap insertion vs OcTree::insertPointCloud; fusion of one frame", "farsight-bench-map");
  int reps = 10;
  double resolution_m = 0.1;
  double max_range_m = 12.0;
  map::bench::SceneConfig scene_config;
  app.add_option("--reps", reps, "Repetitions per method (a fresh tree each)")->check(CLI::Range(1, 1000));
  app.add_option("--resolution", resolution_m, "Octree resolution [m]")->check(CLI::PositiveNumber);
  app.add_option("--max-range", max_range_m, "Insertion max range [m]")->check(CLI::PositiveNumber);
  app.add_option("--pitch-deg", scene_config.pitch_down_deg, "Camera pitch below the horizon [deg]");
  CLI11_PARSE(app, argc, argv);

  const map::bench::Scene scene = map::bench::makeGroundPlaneScene(scene_config);
  octomap::Pointcloud cloud;
  cloud.reserve(scene.points_map.size());
  for (const auto& p : scene.points_map) cloud.push_back(p.x(), p.y(), p.z());
  const octomap::point3d origin(scene.sensor_origin_map.x(), scene.sensor_origin_map.y(), scene.sensor_origin_map.z());

  std::vector<double> plain_ms, discrete_ms, global_ms;
  octomap::OcTree plain_tree(resolution_m);
  octomap::OcTree discrete_tree(resolution_m);
  map::GlobalMapConfig gm_config;
  gm_config.resolution_m = resolution_m;
  gm_config.max_range_m = max_range_m;
  auto global = map::GlobalMap::create(gm_config);
  if (!global) {
    std::fprintf(stderr, "%s\n", global.error().message.c_str());
    return 1;
  }
  map::InsertStats stats;
  for (int r = 0; r < reps; ++r) {
    plain_tree.clear();
    auto t0 = Clock::now();
    plain_tree.insertPointCloud(cloud, origin, max_range_m, false, false);
    plain_ms.push_back(msSince(t0));

    discrete_tree.clear();
    t0 = Clock::now();
    discrete_tree.insertPointCloud(cloud, origin, max_range_m, false, true);
    discrete_ms.push_back(msSince(t0));

    global->clear();
    t0 = Clock::now();
    auto s = global->insertCloud(scene.points_map, scene.sensor_origin_map);
    global_ms.push_back(msSince(t0));
    if (!s) {
      std::fprintf(stderr, "%s\n", s.error().message.c_str());
      return 1;
    }
    stats = *s;
  }
  const map::LeafAgreement agree = map::compareLeaves(plain_tree, global->octree());
  const map::LeafAgreement discrete_agree = map::compareLeaves(plain_tree, discrete_tree);
  const double plain = median(plain_ms), discrete = median(discrete_ms), fast = median(global_ms);
  std::printf("cloud_points=%zu resolution_m=%.2f max_range_m=%.1f reps=%d\n", scene.points_map.size(), resolution_m,
              max_range_m, reps);
  std::printf("plain_insert_ms=%.2f discretize_insert_ms=%.2f global_map_insert_ms=%.2f\n", plain, discrete, fast);
  std::printf("speedup_vs_plain=%.2f speedup_vs_discretize=%.2f\n", plain / fast, discrete / fast);
  std::printf("occupied_agreement_pct=%.2f free_agreement_pct=%.2f occupied_recall_pct=%.2f occupied_precision_pct=%.2f "
              "free_recall_pct=%.2f free_precision_pct=%.2f\n",
              100.0 * agree.occupiedAgreement(), 100.0 * agree.freeAgreement(), 100.0 * agree.occupiedRecall(),
              100.0 * agree.occupiedPrecision(), 100.0 * agree.freeRecall(), 100.0 * agree.freePrecision());
  std::printf("discretize_occupied_agreement_pct=%.2f discretize_free_agreement_pct=%.2f\n",
              100.0 * discrete_agree.occupiedAgreement(), 100.0 * discrete_agree.freeAgreement());
  std::printf("plain_leaves=%zu discretize_leaves=%zu global_map_leaves=%zu occupied_voxels=%zu free_voxels=%zu "
              "max_range_rays=%zu ray_steps=%zu\n",
              plain_tree.getNumLeafNodes(), discrete_tree.getNumLeafNodes(), global->leafCount(), stats.occupied_voxels,
              stats.free_voxels, stats.max_range_rays, stats.ray_steps);
  return 0;
}

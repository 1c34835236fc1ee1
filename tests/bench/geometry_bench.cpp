// farsight-bench-geometry: the geometry core's whole per-head step (ray
// traces + H's eight features + J's voxel features + confidence) on
// realistic stereo clouds, on one core. The clouds come from the simulator
// and the stereo core run offline in-process, as the services would produce
// them: render a head, SGBM + refinements, measured-only cloud in base_link,
// ground plane, all moved into odom with the frame's odometry.
// Side by side in one run: the stereo step that made the cloud (context),
// H's literal infinite-column pass-through rule, and J's voxel classifier
// as the RBF-SVM itself vs its look-up table (trained on the cells of half
// the frames, labelled lethal / not by the simulator's ground truth, tested
// on the other half).
// negative_obstacles_ms is the step-down pass (GeometryConfig::negative_obstacle).
// Output: key=value lines; times are medians over frames x repetitions [ms]
// of the thread's CPU time (the machine is shared: wall time also counts
// other processes' turns on the core), step_wall_ms beside it. step_cpu_ms
// is the figure the 15 ms target is checked against.
//
// usage: farsight-bench-geometry [--scenario NAME] [--frames N] [--reps N] [--width W --height H]

#include "common/core/cli11.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "services/geometry/core/geometry_frame_processor.hpp"
#include "services/geometry/core/voxel_classifier.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/simulator.hpp"
#include "services/stereo/core/stereo_head.hpp"
#include "tools/offline/sim_stereo_run.hpp"

namespace {

constexpr double kNearestDepthM = 0.8;  // the stereo search covers depths from here

using namespace farsight;

// CPU time of this thread [ms]: on a shared machine the wall clock also
// counts time other processes had the core.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// One head's frame as the geometry service receives it.
struct HeadFrame {
  std::vector<Eigen::Vector3f> points_odom;
  Eigen::Isometry3f T_odom_camera;
  Eigen::Isometry3f T_odom_base;
  std::optional<geometry::GroundPlane> plane_odom;
  double stamp_s = 0.0;
  Eigen::Isometry3d T_map_odom;  // for the simulator's ground truth
};

// Cells of one frame for the voxel classifier: J's five features and the
// simulator's ground truth (lethal = not traversable).
struct LabelledCells {
  std::vector<geometry::VoxelFeatures> features;
  std::vector<std::uint8_t> non_traversable;
};

// Trains on the even frames' cells, tests on the odd ones; prints the
// per-frame classification time of the SVM and of its table, their
// agreement and their accuracy against the ground truth.
int benchVoxelClassifier(const std::vector<LabelledCells>& frames) {
  LabelledCells train;
  std::size_t lethal = 0;
  for (std::size_t i = 0; i < frames.size(); i += 2) {
    train.features.insert(train.features.end(), frames[i].features.begin(), frames[i].features.end());
    train.non_traversable.insert(train.non_traversable.end(), frames[i].non_traversable.begin(),
                                 frames[i].non_traversable.end());
  }
  for (std::uint8_t l : train.non_traversable) lethal += l;
  auto svm = geometry::VoxelSvm::train(train.features, train.non_traversable);
  if (!svm) {
    std::printf("voxel_classifier=skipped reason=\"%s\" train_cells=%zu lethal_cells=%zu\n",
                svm.error().message.c_str(), train.features.size(), lethal);
    return 0;
  }
  const double c0 = threadCpuMs();
  auto lut = geometry::VoxelLut::compile(*svm);
  const double compile_ms = threadCpuMs() - c0;
  if (!lut) {
    std::fprintf(stderr, "%s\n", lut.error().message.c_str());
    return 1;
  }
  std::vector<double> svm_ms, lut_ms;
  std::size_t tested = 0, agree = 0, svm_right = 0, lut_right = 0, test_lethal = 0;
  for (std::size_t i = 1; i < frames.size(); i += 2) {
    const LabelledCells& f = frames[i];
    std::vector<float> by_svm(f.features.size()), by_lut(f.features.size());
    double t = threadCpuMs();
    for (std::size_t k = 0; k < f.features.size(); ++k) by_svm[k] = svm->margin(f.features[k]);
    svm_ms.push_back(threadCpuMs() - t);
    t = threadCpuMs();
    for (std::size_t k = 0; k < f.features.size(); ++k) by_lut[k] = lut->margin(f.features[k]);
    lut_ms.push_back(threadCpuMs() - t);
    for (std::size_t k = 0; k < f.features.size(); ++k) {
      const bool s = by_svm[k] > 0.0f, l = by_lut[k] > 0.0f, truth = f.non_traversable[k] == 1;
      agree += s == l;
      svm_right += s == truth;
      lut_right += l == truth;
      test_lethal += truth;
    }
    tested += f.features.size();
  }
  const double n = static_cast<double>(std::max<std::size_t>(tested, 1));
  std::printf("voxel_classifier=rbf_svm_lut train_cells=%zu lethal_cells=%zu support_vectors=%d lut_nodes=%zu "
              "lut_compile_ms=%.0f test_cells=%zu svm_frame_ms=%.3f lut_frame_ms=%.3f speedup=%.0f "
              "lut_svm_agreement_pct=%.2f svm_accuracy_pct=%.2f lut_accuracy_pct=%.2f all_traversable_accuracy_pct=%.2f\n",
              train.features.size(), lethal, svm->supportVectorCount(), lut->size(), compile_ms, tested,
              median(svm_ms), median(lut_ms), median(svm_ms) / std::max(median(lut_ms), 1e-6), 100.0 * agree / n,
              100.0 * svm_right / n, 100.0 * lut_right / n, 100.0 - 100.0 * static_cast<double>(test_lethal) / n);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Geometry core per-head step on simulator stereo clouds", "farsight-bench-geometry");
  std::string scenario_name = "culdesac";
  int frames_per_head = 6;
  int reps = 5;
  int width = 320;
  int height = 240;
  app.add_option("--scenario", scenario_name, "Simulator scenario the frames come from");
  app.add_option("--frames", frames_per_head, "Frames per head (the robot drives between them)")->check(CLI::Range(1, 100));
  app.add_option("--reps", reps, "Repetitions of each frame")->check(CLI::Range(1, 1000));
  app.add_option("--width", width, "Image width [px]")->check(CLI::Range(64, 2048));
  app.add_option("--height", height, "Image height [px]")->check(CLI::Range(48, 2048));
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);

  auto scenario = sim::loadBundledScenario(scenario_name);
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().message.c_str());
    return 1;
  }
  sim::SimConfig sim_config;
  sim_config.cameras.width = width;
  sim_config.cameras.height = height;
  auto simulator = sim::Simulator::create(*scenario, sim_config);
  if (!simulator) {
    std::fprintf(stderr, "%s\n", simulator.error().message.c_str());
    return 1;
  }
  stereo::StereoCoreConfig stereo_config;
  stereo_config.point_cloud_measured_only = true;  // as farsight-stereo
  std::vector<stereo::StereoHead> heads;
  for (int h = 0; h < simulator->headCount(); ++h) {
    auto head = stereo::StereoHead::create(stereo_config);
    if (!head) {
      std::fprintf(stderr, "%s\n", head.error().message.c_str());
      return 1;
    }
    heads.push_back(std::move(*head));
  }

  // Frames: both heads every 0.5 s of driving.
  std::vector<HeadFrame> frames;
  std::vector<double> stereo_ms;
  for (int f = 0; f < frames_per_head; ++f) {
    for (int h = 0; h < simulator->headCount(); ++h) {
      const sim::StereoFrame sf = simulator->renderHead(h);
      cv::Mat left_bgr, right_bgr;
      cv::cvtColor(sf.left, left_bgr, cv::COLOR_RGB2BGR);
      cv::cvtColor(sf.right, right_bgr, cv::COLOR_RGB2BGR);
      const double c0 = threadCpuMs();
      auto result = heads[static_cast<std::size_t>(h)].process(left_bgr, right_bgr, offline::calibrationOf(sf.camera, kNearestDepthM),
                                                               sf.camera.T_base_camera.cast<float>(), sf.stamp_s);
      stereo_ms.push_back(threadCpuMs() - c0);
      if (!result) {
        std::fprintf(stderr, "%s\n", result.error().message.c_str());
        return 1;
      }
      HeadFrame frame;
      frame.T_odom_base = simulator->odometry().T_odom_base.cast<float>();
      frame.T_odom_camera = frame.T_odom_base * sf.camera.T_base_camera.cast<float>();
      frame.stamp_s = sf.stamp_s;
      frame.T_map_odom = simulator->truePose().T_map_base * simulator->odometry().T_odom_base.inverse();
      for (const Eigen::Vector3f& p : result->clouds->in_range_base.points_base) {
        frame.points_odom.push_back(frame.T_odom_base * p);
      }
      if (result->ground_plane.valid) {
        const stereo::Plane& b = result->ground_plane.plane;
        const Eigen::Vector3f n = frame.T_odom_base.linear() * b.normal_base;
        frame.plane_odom = geometry::GroundPlane{n, b.offset_m - n.dot(frame.T_odom_base.translation())};
      }
      frames.push_back(std::move(frame));
    }
    for (int k = 0; k < 50; ++k) simulator->step(0.01, sim::DriveCommand{0.8, 0.15});
  }

  struct Variant {
    const char* name;
    geometry::PassThroughRule rule;
  };
  std::printf("scenario=%s size=%dx%d frames=%zu reps=%d stereo_head_cpu_ms=%.2f\n", scenario_name.c_str(), width, height,
              frames.size(), reps, median(stereo_ms));
  for (const Variant& variant : {Variant{"below_cell_top", geometry::PassThroughRule::kBelowCellTop},
                                 Variant{"infinite_column", geometry::PassThroughRule::kInfiniteColumn}}) {
    geometry::GeometryConfig config;
    config.pass_through = variant.rule;
    auto processor = geometry::GeometryFrameProcessor::create(config);
    if (!processor) {
      std::fprintf(stderr, "%s\n", processor.error().message.c_str());
      return 1;
    }
    geometry::GeometryFrameOutput out;
    std::vector<LabelledCells> labelled(frames.size());
    std::vector<double> bin, trace, cell, voxel, negative, wall, cpu;
    double points = 0.0, binned = 0.0, cells = 0.0, density = 0.0, rho = 0.0, confident = 0.0, holes = 0.0;
    double true_holes = 0.0, solid_holes = 0.0;  // flagged cells in a true dip / on a solid
    double flat_density = 0.0, flat_cells = 0.0, tall_density = 0.0, tall_cells = 0.0;
    std::size_t cell_samples = 0;
    for (int r = 0; r < reps; ++r) {
      for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        const HeadFrame& f = frames[fi];
        geometry::GeometryFrameInput in{f.points_odom, f.T_odom_camera, f.T_odom_base, f.plane_odom, f.stamp_s};
        if (Status st = processor->process(in, out); !st) {
          std::fprintf(stderr, "%s\n", st.error().message.c_str());
          return 1;
        }
        wall.push_back(out.timings.total_wall_ms);
        cpu.push_back(out.timings.total_ms);
        bin.push_back(out.timings.bin_ms);
        trace.push_back(out.timings.trace_ms);
        cell.push_back(out.timings.cell_features_ms);
        voxel.push_back(out.timings.voxel_features_ms);
        negative.push_back(out.timings.negative_obstacles_ms);
        if (r == 0) {
          points += out.counters.points_in;
          binned += out.counters.points_binned;
          cells += static_cast<double>(out.cells.size());
          holes += out.counters.negative_obstacles;
          for (const geometry::CellRecord& c : out.cells) {
            if (!c.negative_obstacle) continue;
            // Truth: the ground at the cell centre lies >= 0.15 m below the
            // highest ground 0.6 m round it (a dip), or the cell holds a solid.
            const Eigen::Vector2d center = grid::cellCenter(c.cell, config.resolution_m);
            const Eigen::Vector3d m = f.T_map_odom * Eigen::Vector3d(center.x(), center.y(), 0.0);
            const auto& world = simulator->world();
            double rim = -1e9;
            for (int k = 0; k < 8; ++k) {
              const double a = k * std::numbers::pi / 4.0;
              rim = std::max(rim, world.groundHeight(m.x() + 0.6 * std::cos(a), m.y() + 0.6 * std::sin(a)));
            }
            if (rim - world.groundHeight(m.x(), m.y()) >= 0.15) true_holes += 1.0;
            else if (world.groundTruth(m.x(), m.y()).cost >= grid::kCostLethal) solid_holes += 1.0;
          }
          for (const geometry::CellRecord& c : out.cells) {
            density += c.features[geometry::kDensity];
            rho += c.voxel_features[geometry::kRhoMax];
            confident += c.confidence >= 0.25f ? 1.0 : 0.0;
            // Density by what the cell holds: flat ground vs something tall.
            const float hv = c.features[geometry::kHeightVariation];
            if (hv < 0.1f) {
              flat_density += c.features[geometry::kDensity];
              flat_cells += 1.0;
            } else if (hv > 0.3f) {
              tall_density += c.features[geometry::kDensity];
              tall_cells += 1.0;
            }
          }
          cell_samples += out.cells.size();
          for (const geometry::CellRecord& c : out.cells) {
            const Eigen::Vector2d center = grid::cellCenter(c.cell, config.resolution_m);
            const Eigen::Vector3d map = f.T_map_odom * Eigen::Vector3d(center.x(), center.y(), 0.0);
            labelled[fi].features.push_back(c.voxel_features);
            labelled[fi].non_traversable.push_back(
                simulator->world().groundTruth(map.x(), map.y()).cost >= grid::kCostLethal ? 1 : 0);
          }
        }
      }
    }
    const double n = static_cast<double>(frames.size());
    const double per_cell = 1.0 / static_cast<double>(std::max<std::size_t>(cell_samples, 1));
    const double step = median(cpu);
    std::printf("pass_through=%s points=%.0f binned=%.0f cells=%.0f mean_density=%.3f flat_cell_density=%.3f "
                "tall_cell_density=%.3f mean_rho_max=%.3f confident_cells_pct=%.1f bin_ms=%.2f trace_ms=%.2f "
                "cell_features_ms=%.2f voxel_features_ms=%.2f negative_obstacles_ms=%.2f negative_obstacle_cells=%.1f "
                "negative_obstacle_true_dip_pct=%.1f negative_obstacle_on_solid_pct=%.1f "
                "step_wall_ms=%.2f step_cpu_ms=%.2f step_hz=%.1f target_ms=15 within_target=%d\n",
                variant.name, points / n, binned / n, cells / n, density * per_cell,
                flat_density / std::max(1.0, flat_cells), tall_density / std::max(1.0, tall_cells), rho * per_cell,
                100.0 * confident * per_cell, median(bin), median(trace), median(cell), median(voxel), median(negative),
                holes / n, 100.0 * true_holes / std::max(1.0, holes), 100.0 * solid_holes / std::max(1.0, holes),
                median(wall),
                step, 1000.0 / step, step <= 15.0 ? 1 : 0);
    if (variant.rule == geometry::PassThroughRule::kBelowCellTop) {
      if (int rc = benchVoxelClassifier(labelled); rc != 0) return rc;
    }
  }
  return 0;
}

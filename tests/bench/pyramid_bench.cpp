// farsight-bench-pyramid: the N learner's label -> train -> classify cycle on
// simulator frames, per stage and in total, for n-rbf and n-cnn side by side
// (N §V reports 3-4 frames/s), and their accuracy against the simulator's
// ground truth per range band (balanced error = mean of the two classes'
// error rates; coverage = predicted share of pixels with ground truth).
//   farsight-bench-pyramid [--scenario forest_path] [--frames 60] [--model FILE]
//       [--learners n-rbf,n-cnn] [--near-range 12] [--width 320] [--set key=value]...
// Times are single-threaded (cv::setNumThreads(0)); key=value lines. The
// cycle is the learner's whole per-frame work: learn() (pyramid, window
// features, labels from label_cost, propagation, ring buffers, SGD) then
// predict() (classify every window, paint the cost image); issue #7 asks
// >= 15 Hz at 320x240 on one core (n_target_hz, <learner>.target_met).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <map>
#include <string>
#include <vector>

#include "common/core/cli11.hpp"
#include <Eigen/Eigenvalues>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "services/appearance/core/pyramid/pyramid_learner.hpp"
#include "tools/train/training_frames.hpp"
#include "tools/train/pyramid_tool_options.hpp"

namespace {

using namespace farsight;
using namespace farsight::appearance;

// Costs as colours over a dimmed image: green traversable ... red not; grey none.
cv::Mat overlay(const cv::Mat& image_bgr, const cv::Mat& cost) {
  cv::Mat out = image_bgr * 0.5;
  for (int r = 0; r < cost.rows; ++r) {
    for (int c = 0; c < cost.cols; ++c) {
      const int v = cost.at<std::uint8_t>(r, c);
      if (v == 0) continue;
      const double t = (v - 1) / 254.0;
      cv::Vec3b& px = out.at<cv::Vec3b>(r, c);
      px = cv::Vec3b(0, static_cast<std::uint8_t>(255 * (1 - t)), static_cast<std::uint8_t>(255 * t)) * 0.6 + px * 0.4;
    }
  }
  return out;
}
using namespace farsight::appearance;
using namespace farsight::appearance::pyramid;
using Clock = std::chrono::steady_clock;

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct BandScore {
  double lo, hi;
  std::int64_t obst = 0, trav = 0;                  // labelled pixels
  std::int64_t obst_covered = 0, trav_covered = 0;  // ... with a prediction
  std::int64_t obst_wrong = 0, trav_wrong = 0;
  void add(std::uint8_t truth, std::uint8_t predicted) {
    const bool o = truth >= kTraversableBelow;
    (o ? obst : trav)++;
    if (predicted == kNoPrediction) return;
    (o ? obst_covered : trav_covered)++;
    const bool said = predicted >= kTraversableBelow;
    if (o && !said) ++obst_wrong;
    if (!o && said) ++trav_wrong;
  }
  // Error rates among the predicted pixels of each class.
  double obstacleError() const { return obst_covered ? static_cast<double>(obst_wrong) / obst_covered : 0.0; }
  double traversableError() const { return trav_covered ? static_cast<double>(trav_wrong) / trav_covered : 0.0; }
  double balancedError() const {
    if (obst_covered == 0 || trav_covered == 0) return -1.0;
    return 0.5 * (obstacleError() + traversableError());
  }
  double coverage() const {
    return obst + trav ? static_cast<double>(obst_covered + trav_covered) / static_cast<double>(obst + trav) : 0.0;
  }
};

// Per-pixel truth for scoring: H cost (0 = none) and horizontal range [m].
struct Truth {
  cv::Mat cost;
  cv::Mat range_m;
};

// ORFD frames (dev check on real data; `farsight eval appearance` is the
// reference): depth below near_range plays stereo. Labels and truth follow
// issue #7: a point > 0.3 m above the plane fitted (RANSAC, seeded) to the
// near points is an obstacle, within 0.1 m traversable, others unlabelled.
// No odometry: every frame at the identity pose.
Result<std::vector<AppearanceFrame>> loadOrfd(const std::string& dir, double near_range, std::vector<Truth>& truths) {
  std::vector<cv::String> images;
  cv::glob(dir + "/image_data/*.png", images, false);
  std::sort(images.begin(), images.end());
  if (images.empty()) return makeError(dir + ": no image_data/*.png");
  std::vector<AppearanceFrame> frames;
  for (const cv::String& image_path : images) {
    const std::string stem = image_path.substr(image_path.find_last_of('/') + 1, image_path.size() - image_path.find_last_of('/') - 5);
    AppearanceFrame f;
    f.image_bgr = cv::imread(image_path, cv::IMREAD_COLOR);
    const cv::Mat depth16 = cv::imread(dir + "/dense_depth/" + stem + ".png", cv::IMREAD_UNCHANGED);
    std::ifstream calib(dir + "/calib/" + stem + ".txt");
    if (f.image_bgr.empty() || depth16.type() != CV_16UC1 || depth16.size() != f.image_bgr.size() || !calib) {
      return makeError(dir + ": frame " + stem + " incomplete");
    }
    std::string line;
    double K[9] = {0};
    while (std::getline(calib, line)) {
      if (line.rfind("cam_K:", 0) != 0) continue;
      std::istringstream in(line.substr(6));
      for (double& k : K) in >> k;
    }
    f.camera = {K[0], K[4], K[2], K[5], f.image_bgr.cols, f.image_bgr.rows};
    f.stamp_s = std::stod(stem) * 1e-3;
    f.points_camera = cv::Mat(f.image_bgr.size(), CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
    std::vector<Eigen::Vector3d> near;
    for (int v = 0; v < depth16.rows; ++v) {
      for (int u = 0; u < depth16.cols; ++u) {
        const int d = depth16.at<std::uint16_t>(v, u);
        if (d == 0) continue;
        const double z = d / 256.0;
        const Eigen::Vector3d p((u - f.camera.cx) * z / f.camera.fx, (v - f.camera.cy) * z / f.camera.fy, z);
        f.points_camera.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
        if (z < near_range && (u + v) % 7 == 0) near.push_back(p);
      }
    }
    if (near.size() < 100) return makeError(dir + ": frame " + stem + " has too few near points");
    std::mt19937 rng(1);
    std::uniform_int_distribution<std::size_t> pick(0, near.size() - 1);
    Eigen::Vector3d best_n = -Eigen::Vector3d::UnitY();
    double best_d = 0.0;
    std::size_t best_count = 0;
    for (int it = 0; it < 300; ++it) {
      const Eigen::Vector3d a = near[pick(rng)], b = near[pick(rng)], c = near[pick(rng)];
      Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() < 1e-9) continue;
      n.normalize();
      if (n.y() > 0) n = -n;
      if (n.y() > -0.8) continue;  // within ~37 deg of level
      const double d = -n.dot(a);
      std::size_t count = 0;
      for (const auto& p : near) count += std::abs(n.dot(p) + d) < 0.1;
      if (count > best_count) {
        best_count = count;
        best_n = n;
        best_d = d;
      }
    }
    // Least-squares refinement on the inliers.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> in;
    for (const auto& p : near) {
      if (std::abs(best_n.dot(p) + best_d) < 0.1) in.push_back(p);
    }
    for (const auto& p : in) mean += p;
    mean /= static_cast<double>(std::max<std::size_t>(1, in.size()));
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : in) cov += (p - mean) * (p - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d n = eig.eigenvectors().col(0);
    if (n.y() > 0) n = -n;
    f.ground.normal = n;
    f.ground.offset_m = -n.dot(mean);
    f.ground.valid = in.size() > 50;
    f.label_cost = cv::Mat::zeros(f.image_bgr.size(), CV_8UC1);
    Truth t{cv::Mat::zeros(f.image_bgr.size(), CV_8UC1), cv::Mat::zeros(f.image_bgr.size(), CV_32FC1)};
    for (int v = 0; v < depth16.rows; ++v) {
      for (int u = 0; u < depth16.cols; ++u) {
        const cv::Vec3f q = f.points_camera.at<cv::Vec3f>(v, u);
        if (!std::isfinite(q[2])) continue;
        const double h = f.ground.heightOf(Eigen::Vector3d(q[0], q[1], q[2]));
        const std::uint8_t cost = h > 0.3 ? 255 : (std::abs(h) < 0.1 ? 25 : 0);
        if (cost == 0) continue;
        t.cost.at<std::uint8_t>(v, u) = cost;
        t.range_m.at<float>(v, u) = std::hypot(q[0], q[2]);
        if (q[2] < near_range) f.label_cost.at<std::uint8_t>(v, u) = cost;
      }
    }
    // Stereo only reaches near_range: the far points are not input.
    for (int v = 0; v < depth16.rows; ++v) {
      for (int u = 0; u < depth16.cols; ++u) {
        cv::Vec3f& q = f.points_camera.at<cv::Vec3f>(v, u);
        if (std::isfinite(q[2]) && q[2] >= near_range) q = cv::Vec3f::all(std::numeric_limits<float>::quiet_NaN());
      }
    }
    frames.push_back(std::move(f));
    truths.push_back(std::move(t));
  }
  return frames;
}

std::string bandName(double lo, double hi) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g_%gm", lo, hi);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"N pyramid learner: cycle time per stage and accuracy on simulator frames"};
  std::string scenario_name = "forest_path";
  int frames = 60;
  std::string model_path;
  std::string learners = "n-rbf,n-cnn";
  double near_range = 12.0;
  int width = 320;
  int warmup = 5;
  double speed = 1.0, rate = 10.0;
  std::vector<std::string> overrides;
  std::string dump_dir;
  int trace_every = 0;
  int dump_frame = -1;
  app.add_option("--dump-frame", dump_frame, "frame --dump writes (default: the last)");
  app.add_option("--trace", trace_every, "print buffer sizes and this frame's 12-40 m errors every N frames");
  app.add_option("--dump", dump_dir, "write the last frame's image, truth and each learner's cost as PNG here");
  std::string orfd_dir;
  std::vector<double> edges{12, 25, 40, 70};
  app.add_option("--orfd", orfd_dir, "score on an ORFD sequence folder instead of the simulator (no odometry: no propagation)");
  app.add_option("--bands", edges, "range band edges [m]; the first and last two edges also give a combined band")
      ->delimiter(',')
      ->expected(3, -1);
  app.add_option("--scenario", scenario_name, "bundled scenario name or YAML path");
  app.add_option("--frames", frames, "frames of the drive (at --rate Hz)")->check(CLI::PositiveNumber);
  app.add_option("--model", model_path, "pyramid model file (default: the shipped one; none: n-rbf learns its centres online)");
  app.add_option("--learners", learners, "comma-separated: n-rbf, n-cnn");
  app.add_option("--near-range", near_range, "stereo range: labels only this close [m]");
  app.add_option("--width", width, "image width (height 3/4 of it)");
  app.add_option("--warmup", warmup, "frames before accuracy is scored");
  app.add_option("--speed", speed, "drive speed [m/s]");
  app.add_option("--rate", rate, "frame rate [Hz]");
  app.add_option("--set", overrides, "learner config override, e.g. --set pyramid.band_height_m=1.5");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(0);

  std::vector<AppearanceFrame> seq;
  std::vector<Truth> truths;
  if (!orfd_dir.empty()) {
    auto orfd = loadOrfd(orfd_dir, near_range, truths);
    if (!orfd) {
      std::cerr << orfd.error().message << "\n";
      return 2;
    }
    seq = std::move(*orfd);
    overrides.push_back("propagate_labels=false");
    std::cout << "dataset=" << orfd_dir << "\nframes=" << seq.size() << "\nwidth=" << seq.front().camera.width
              << "\nheight=" << seq.front().camera.height << "\nnear_range_m=" << near_range << "\n";
  } else {
    auto source = train::TrainingFrameRenderer::create(scenario_name, near_range, width);
    if (!source) {
      std::cerr << source.error().message << "\n";
      return 2;
    }
    const auto poses = train::planDrive(source->world(), speed, rate, frames);
    const auto t_render = Clock::now();
    for (const auto& pose : poses) {
      train::TrainingFrameTruth st;
      seq.push_back(source->render(pose.x_m, pose.y_m, pose.yaw_rad, pose.stamp_s, &st));
      // Canopies overhang the ground they are scored by: no truth of their own.
      st.cost.setTo(0, st.cls == static_cast<std::uint8_t>(sim::SemanticClass::Canopy));
      truths.push_back({st.cost, st.range_m});
    }
    std::cout << "scenario=" << scenario_name << "\nframes=" << seq.size() << "\nwidth=" << source->camera().width
              << "\nheight=" << source->camera().height << "\nnear_range_m=" << near_range << "\ndrive_m="
              << std::hypot(poses.back().x_m - poses.front().x_m, poses.back().y_m - poses.front().y_m)
              << "\nrender_ms_per_frame="
              << std::chrono::duration<double, std::milli>(Clock::now() - t_render).count() / seq.size() << "\n";
  }
  std::cout << "n_paper_hz=3-4\nn_target_hz=15\n";  // issue #7: the full cycle at 320x240 on one core

  const std::size_t dump_index =
      dump_frame >= 0 ? std::min(seq.size() - 1, static_cast<std::size_t>(dump_frame)) : seq.size() - 1;
  if (!dump_dir.empty() && !seq.empty()) {
    cv::imwrite(dump_dir + "/image.png", seq[dump_index].image_bgr);
    cv::imwrite(dump_dir + "/truth.png", overlay(seq[dump_index].image_bgr, truths[dump_index].cost));
    cv::imwrite(dump_dir + "/labels.png", overlay(seq[dump_index].image_bgr, seq[dump_index].label_cost));
  }
  for (const std::string& name : train::splitList(learners)) {
    PyramidLearnerConfig config;
    if (name == "n-cnn") {
      config.features = PyramidFeatureKind::kCnn;
    } else if (name == "n-rbf") {
      config.features = PyramidFeatureKind::kRbf;
    } else {
      std::cerr << "--learners: unknown learner " << name << "\n";
      return 2;
    }
    config.model_path = model_path;
    if (Status s = train::applyPyramidOverrides(overrides, config); !s) {
      std::cerr << s.error().message << "\n";
      return 2;
    }
    auto learner = PyramidLearner::create(config);
    if (!learner) {
      std::cout << name << ".skipped=" << learner.error().message << "\n";
      continue;
    }
    std::map<std::string, std::vector<double>> stage;
    std::vector<BandScore> scores{{0, edges.front()}};
    for (std::size_t e = 0; e + 1 < edges.size(); ++e) scores.push_back({edges[e], edges[e + 1]});
    scores.push_back({edges.front(), edges[edges.size() - 2]});
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const double cpu0 = threadCpuMs();
      const auto t0 = Clock::now();
      (*learner)->learn(seq[i]);
      const cv::Mat cost = (*learner)->predict(seq[i]);
      const double wall = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      const double cpu = threadCpuMs() - cpu0;
      const PyramidLearnerStats& st = (*learner)->stats();
      if (i > 0) {  // the first frame pays one-off allocations (and online K-means)
        stage["cycle_ms"].push_back(wall);
        stage["cycle_cpu_ms"].push_back(cpu);
        stage["pyramid_ms"].push_back(st.ms_pyramid);
        stage["features_ms"].push_back(st.ms_features);
        stage["label_ms"].push_back(st.ms_label);
        stage["propagate_ms"].push_back(st.ms_propagate);
        stage["train_ms"].push_back(st.ms_train);
        stage["classify_ms"].push_back(st.ms_classify);
        stage["paint_ms"].push_back(st.ms_paint);
        stage["windows"].push_back(st.windows);
        stage["bands"].push_back(st.bands);
      }
      if (static_cast<int>(i) < warmup && trace_every == 0) continue;
      const Truth& t = truths[i];
      BandScore frame_score{scores.back().lo, scores.back().hi};
      for (int r = 0; r < cost.rows; ++r) {
        for (int c = 0; c < cost.cols; ++c) {
          const std::uint8_t truth = t.cost.at<std::uint8_t>(r, c);
          if (truth == 0) continue;
          const float range = t.range_m.at<float>(r, c);
          if (static_cast<int>(i) >= warmup) {
            for (BandScore& b : scores) {
              if (range >= b.lo && range < b.hi) b.add(truth, cost.at<std::uint8_t>(r, c));
            }
          }
          if (range >= frame_score.lo && range < frame_score.hi) frame_score.add(truth, cost.at<std::uint8_t>(r, c));
        }
      }
      if (!dump_dir.empty() && i == dump_index) {
        cv::imwrite(dump_dir + "/" + name + "_cost.png", overlay(seq[i].image_bgr, cost));
      }
      if (trace_every > 0 && i % static_cast<std::size_t>(trace_every) == 0) {
        std::cout << name << ".trace frame=" << i << " buffer_traversable=" << st.buffer_traversable
                  << " buffer_obstacle=" << st.buffer_obstacle << " propagated=" << st.propagated_samples
                  << " obstacle_error=" << frame_score.obstacleError()
                  << " traversable_error=" << frame_score.traversableError()
                  << " balanced_error=" << frame_score.balancedError()
                  << " obstacle_pixels=" << frame_score.obst << "\n";
      }
    }

    for (const auto& [key, v] : stage) std::cout << name << "." << key << "=" << median(v) << "\n";
    std::cout << name << ".cycle_ms_p90=" << percentile(stage["cycle_ms"], 0.9) << "\n";
    std::cout << name << ".hz=" << 1000.0 / std::max(1e-9, median(stage["cycle_ms"])) << "\n";
    std::cout << name << ".hz_cpu=" << 1000.0 / std::max(1e-9, median(stage["cycle_cpu_ms"])) << "\n";
    std::cout << name << ".target_met="
              << (width == 320 && 1000.0 / std::max(1e-9, median(stage["cycle_ms"])) >= 15.0 ? "true" : "false") << "\n";
    const PyramidLearnerStats& st = (*learner)->stats();
    std::cout << name << ".labelled_windows=" << st.labelled_windows << "\n"
              << name << ".propagated_samples=" << st.propagated_samples << "\n"
              << name << ".stored_views=" << st.stored_views << "\n"
              << name << ".dropped_views=" << st.dropped_views << "\n"
              << name << ".last_loss=" << st.last_loss << "\n";
    for (const BandScore& b : scores) {
      const std::string band = bandName(b.lo, b.hi);
      std::cout << name << ".balanced_error_" << band << "=" << b.balancedError() << "\n"
                << name << ".coverage_" << band << "=" << b.coverage() << "\n"
                << name << ".obstacle_error_" << band << "=" << b.obstacleError() << "\n"
                << name << ".traversable_error_" << band << "=" << b.traversableError() << "\n"
                << name << ".labelled_pixels_" << band << "=" << b.obst + b.trav << "\n"
                << name << ".obstacle_share_" << band << "="
                << (b.obst + b.trav ? static_cast<double>(b.obst) / (b.obst + b.trav) : 0.0) << "\n";
    }
  }
  return 0;
}

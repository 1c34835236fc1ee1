// `farsight predict appearance` (near-to-far learning on depth frames, the
// last frame's per-pixel cost as a PNG) and `farsight eval appearance`
// (every learner's balanced error and coverage per range band after online
// learning over an ORFD-style sequence or a simulator run; issue #7).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "common/config/config_reader.hpp"
#include "common/grid/cell_index.hpp"
#include "services/appearance/core/combined_learner.hpp"
#include "services/appearance/core/evaluation.hpp"
#include "services/appearance/core/frame_io.hpp"
#include "services/appearance/core/ground_fit.hpp"
#include "services/appearance/core/histogram_learner.hpp"
#include "services/appearance/core/horizon_prior.hpp"
#include "services/appearance/core/learner_factory.hpp"
#include "services/appearance/core/near_range_geometry.hpp"
#include "services/appearance/core/near_range_labeler.hpp"
#include "services/appearance/core/placement.hpp"
#include "services/appearance/core/superpixel_smoothing.hpp"
#include "services/sim/core/scenario.hpp"
#include "tools/farsight/appearance_sim_frames.hpp"
#include "tools/farsight/commands.hpp"
#include "tools/farsight/layer_score.hpp"

namespace farsight::cli {

namespace {

namespace fs = std::filesystem;
using appearance::AppearanceFrame;
using appearance::AppearanceLearner;

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "error: " << message << "\n";
  throw CLI::RuntimeError(1);
}

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Learner settings: a YAML file with one mapping per learner name, then each
// --set learner.key=value on top.
struct ConfigOptions {
  std::string path;
  std::vector<std::string> overrides;
};

void addConfigOptions(CLI::App& cmd, ConfigOptions& options) {
  cmd.add_option("--config", options.path,
                 "YAML with a section per learner (j-kmeans: {...}, j-mog: {...}) and near-geometry, placement, horizon_prior")
      ->check(CLI::ExistingFile);
  cmd.add_option("--set", options.overrides, "override one key, e.g. --set j-mog.components=3 --set j-kmeans.chroma.blur_radius_px=2 "
                 "--set horizon_prior.enabled=false")->expected(1, -1);
}

config::ConfigReader loadConfig(const ConfigOptions& options) {
  YAML::Node root(YAML::NodeType::Map);
  try {
    if (!options.path.empty()) root = YAML::LoadFile(options.path);
  } catch (const YAML::Exception& e) {
    fail("--config " + options.path + ": " + e.what());
  }
  for (const std::string& item : options.overrides) {
    const auto eq = item.find('=');
    const auto dot = item.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq) fail("--set " + item + ": expected learner.key=value");
    // learner.section.key=value: walk (and create) the mappings along the dotted path.
    std::vector<std::string> path;
    std::stringstream keys(item.substr(0, eq));
    for (std::string key; std::getline(keys, key, '.');) path.push_back(key);
    std::vector<YAML::Node> nodes{root};
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      YAML::Node child = nodes.back()[path[i]];
      if (!child.IsMap()) child = YAML::Node(YAML::NodeType::Map);
      nodes.back()[path[i]] = child;
      nodes.push_back(child);
    }
    nodes.back()[path.back()] = YAML::Load(item.substr(eq + 1));
  }
  auto reader = config::ConfigReader::fromString(YAML::Dump(root), options.path.empty() ? "--set" : options.path);
  if (!reader) fail(reader.error().message);
  return std::move(*reader);
}

// A learner label is NAME or NAME@VARIANT: the learner NAME configured from
// the section named by the whole label, so one run can compare settings
// (--learner j-mog j-mog@wide --set j-mog@wide.regularisation=1e-4).
struct NamedLearner {
  std::string label;
  std::unique_ptr<AppearanceLearner> learner;
};

// context: the depth below the command's near range plays stereo, so the N
// learners' stereo labels end there (or they learn the command's labels:
// frame_labels). skip_unavailable: a learner that cannot be built (e.g. n-cnn
// without its model file) is reported and left out instead of stopping the run.
std::vector<NamedLearner> makeLearners(const std::vector<std::string>& labels, const config::ConfigReader& config,
                                       const appearance::LearnerContext& context, bool skip_unavailable = false) {
  std::vector<NamedLearner> learners;
  for (const std::string& label : labels) {
    auto learner = appearance::makeAppearanceLearner(label.substr(0, label.find('@')), config.section(label), context);
    if (!learner && skip_unavailable) {
      std::cout << "learner=" << label << " skipped=\"" << learner.error().message << "\"\n";
      continue;
    }
    if (!learner) fail(label + ": " + learner.error().message);
    learners.push_back({label, std::move(*learner)});
  }
  if (Status s = config.finish(); !s) fail(s.error().message);
  return learners;
}

// The H learners learn from the near range's cells (features and geometric
// cost), the others from the near-range height labels unless --labels geometry.
bool learnsFromCells(const AppearanceLearner& learner) {
  const AppearanceLearner& kind = appearance::unsmoothed(learner);
  if (const auto* combined = dynamic_cast<const appearance::CombinedLearner*>(&kind)) {
    return std::any_of(combined->members().begin(), combined->members().end(),
                       [](const auto& m) { return learnsFromCells(*m); });
  }
  return dynamic_cast<const appearance::HistogramLearner*>(&kind) != nullptr;
}

// The `near-geometry:` section (NearRangeGeometryConfig: near_range_m,
// min_points_per_cell, model_path, reference_focal_px, geometry: {GeometryConfig keys}); read
// before makeLearners, whose ConfigReader::finish() reports unknown keys.
appearance::NearRangeGeometryConfig readNearGeometryConfig(const config::ConfigReader& config, double near_range_m) {
  appearance::NearRangeGeometryConfig c;
  c.near_range_m = near_range_m;
  const config::ConfigReader s = config.section("near-geometry");
  s.read("near_range_m", c.near_range_m);
  s.read("min_points_per_cell", c.min_points_per_cell);
  s.read("model_path", c.model_path);
  s.read("reference_focal_px", c.reference_focal_px);
  c.geometry.read(s.section("geometry"));
  return c;
}

// The `placement:` section (the appearance service's placement keys), for
// the simulator's placed-cell scores; read before makeLearners like near-geometry.
appearance::PlacementConfig readPlacementConfig(const config::ConfigReader& config) {
  appearance::PlacementConfig c;
  c.read(config.section("placement"));
  if (Status s = c.validate(); !s) fail(s.error().message);
  return c;
}

// The `horizon_prior:` section (the appearance service's keys: enabled,
// min_elevation_deg), for the per-pixel cost image; read before makeLearners.
appearance::HorizonPriorConfig readHorizonPriorConfig(const config::ConfigReader& config) {
  appearance::HorizonPriorConfig c;
  c.read(config.section("horizon_prior"));
  if (Status s = c.validate(); !s) fail("horizon_prior." + s.error().message);
  return c;
}

appearance::NearRangeGeometry makeNearGeometry(const appearance::NearRangeGeometryConfig& config) {
  auto made = appearance::NearRangeGeometry::create(config);
  if (!made) fail("near-geometry." + made.error().message);
  return std::move(*made);
}

// ORFD names frames by their millisecond timestamp.
double stampOf(const std::string& stem) {
  try {
    return std::stod(stem) * 1e-3;
  } catch (const std::exception&) {
    return 0.0;
  }
}

// One file-based frame with its near-range labels: calibration (per-frame
// file if the sequence has one, else the given one), ground plane fitted from
// the near depth when the calibration has none.
AppearanceFrame loadLabelledFrame(const std::string& image, const std::string& depth, const std::string& calib_path,
                                  double stamp_s, double near_range_m) {
  const cv::Mat bgr = cv::imread(image, cv::IMREAD_COLOR);
  if (bgr.empty()) fail(image + ": cannot read image");
  auto calib = appearance::loadCalibration(calib_path, bgr.cols, bgr.rows);  // ORFD's txt has no image size
  if (!calib) fail(calib.error().message);
  auto depth_m = appearance::readDepthPng(depth);
  if (!depth_m) fail(depth_m.error().message);
  auto frame = appearance::makeAppearanceFrame(bgr, *depth_m, *calib, stamp_s);
  if (!frame) fail(image + ": " + frame.error().message);
  appearance::GroundFitConfig fit;
  fit.max_depth_m = near_range_m;
  auto fitter = appearance::GroundPlaneFitter::create(fit);
  if (!fitter) fail("--near-range: " + fitter.error().message);
  fitter->fitIfMissing(*frame);
  appearance::NearRangeLabelerConfig label;
  label.near_range_m = near_range_m;
  auto labeler = appearance::NearRangeLabeler::create(label);
  if (!labeler) fail("--near-range: " + labeler.error().message);
  labeler->apply(*frame);
  return std::move(*frame);
}

// Sequence folders under `dataset`: itself if it holds frames, else every
// sub-folder that does (ORFD: y0613_1242/), by name.
std::vector<std::string> sequenceDirs(const std::string& dataset) {
  if (appearance::listSequence(dataset).ok()) return {dataset};
  std::vector<std::string> dirs;
  std::error_code ec;
  for (const auto& item : fs::directory_iterator(dataset, ec)) {
    if (item.is_directory() && appearance::listSequence(item.path().string()).ok()) dirs.push_back(item.path().string());
  }
  if (ec) fail(dataset + ": " + ec.message());
  if (dirs.empty()) fail(dataset + ": no sequence folders (image_data/ + dense_depth/)");
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

struct LearnerScore {
  LearnerScore(std::string label_, std::unique_ptr<AppearanceLearner> learner_, appearance::BandedScore score_)
      : label(std::move(label_)), learner(std::move(learner_)), score(std::move(score_)) {}
  std::string label;
  std::unique_ptr<AppearanceLearner> learner;
  appearance::BandedScore score;
  bool from_cells = false;  // learns from the near range's cells (see learnsFromCells)
  double learn_ms = 0.0, predict_ms = 0.0;
  int frames = 0;
  // --timeline: the target band of each frame, by stamp.
  std::vector<std::pair<double, appearance::BandStats>> timeline;
  // Simulator runs: the cells each frame's costs are placed into (as the
  // service places them), against the world's truth; one per band, then the target band.
  std::vector<LayerScore> placed;
};

// Places the frame's predicted costs as the appearance service does and
// scores every cell, in the map frame without odometry drift, per band.
void scorePlaced(LearnerScore& s, const AppearanceFrame& frame, const cv::Mat& predicted, const SimFrame& sim_frame,
                 const appearance::PlacementConfig& placement) {
  auto cells = appearance::rasteriseCosts(frame, predicted, placement);
  if (!cells) fail(s.label + ": placement: " + cells.error().message);
  for (const appearance::CostCell& c : *cells) {
    const Eigen::Vector2d odom = grid::cellCenter(c.index, placement.cell_size_m);
    const Eigen::Vector2d map = (sim_frame.T_map_odom * Eigen::Vector3d(odom.x(), odom.y(), 0.0)).head<2>();
    const bool flagged = c.cost >= appearance::kTraversableBelow;
    for (LayerScore& band : s.placed) band.addCell(map, placement.cell_size_m, flagged, sim_frame.robot_map);
  }
}

// source=... learner=... placed_band=A-B balanced_error= miss= false_alarm= cells= (fractions, like the pixel
// lines); with --dump, <dir>/placed_<learner>.png: every placed cell's last verdict in the target band.
void printPlaced(const LearnerScore& s, const std::string& source, const std::string& dump_dir) {
  if (!dump_dir.empty() && !s.placed.empty()) {
    (void)s.placed.back().writeVerdictPng((fs::path(dump_dir) / ("placed_" + s.label + ".png")).string());
  }
  for (const LayerScore& score : s.placed) {
    for (const LayerScore::Band& b : score.bands()) {
      const auto frac = [](double pct) { return pct < 0.0 ? std::numeric_limits<double>::quiet_NaN() : pct / 100.0; };
      std::cout << "source=" << source << " learner=" << s.label << " placed_band=" << appearance::RangeBand{b.from_m, b.to_m}.name()
                << " balanced_error=" << frac(b.balancedErrorPct()) << " miss=" << frac(b.missRatePct())
                << " false_alarm=" << frac(b.falseAlarmRatePct()) << " cells=" << b.obstacles + b.traversable << "\n";
    }
  }
}

// Frame images for inspection: <dir>/<index>_{image,labels,truth}.png and
// <index>_<learner>.png (labels and costs on H's scale, truth 1 = traversable, 2 = obstacle, scaled x100).
void dumpFrame(const std::string& dir, int index, const AppearanceFrame& frame, const cv::Mat& truth) {
  if (dir.empty()) return;
  const std::string base = (fs::path(dir) / std::to_string(index)).string();
  cv::imwrite(base + "_image.png", frame.image_bgr);
  cv::imwrite(base + "_labels.png", frame.label_cost);
  cv::imwrite(base + "_truth.png", truth * 100);
}

// The truth's own pixels as costs on H's scale (obstacle 255, traversable 25,
// elsewhere no prediction), where `where` is non-zero.
cv::Mat truthCosts(const cv::Mat& truth, const cv::Mat& where) {
  cv::Mat cost(truth.size(), CV_8UC1, cv::Scalar(appearance::kNoPrediction));
  cost.setTo(25, (truth == static_cast<std::uint8_t>(appearance::HeightClass::kTraversable)) & where);
  cost.setTo(255, (truth == static_cast<std::uint8_t>(appearance::HeightClass::kObstacle)) & where);
  return cost;
}

// A learner's costs for one frame: its own (what placement takes) and the
// per-pixel cost image (with the horizon prior, unless it is disabled), which
// is scored and dumped.
struct FramePrediction {
  cv::Mat own, image;
};

FramePrediction learnAndScore(LearnerScore& s, const AppearanceFrame& frame, const cv::Mat& truth,
                              const cv::Mat& truth_depth, const appearance::HorizonPriorConfig& horizon_prior,
                              const std::string& dump_dir, int index) {
  const auto t0 = Clock::now();
  s.learner->learn(frame);
  const auto t1 = Clock::now();
  FramePrediction p;
  p.own = s.learner->predict(frame);
  s.predict_ms += msSince(t1);
  s.learn_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
  ++s.frames;
  p.image = appearance::withHorizonPrior(frame, p.own, horizon_prior);
  if (Status st = s.score.add(truth, truth_depth, p.image); !st) fail(s.label + ": " + st.error().message);
  if (!dump_dir.empty()) {
    cv::imwrite((fs::path(dump_dir) / (std::to_string(index) + "_" + s.label + ".png")).string(), p.image);
  }
  return p;
}

// "h-direct" -> "h_direct" (key=value keys).
std::string keyOf(const std::string& label) {
  std::string k = label;
  std::replace_if(k.begin(), k.end(), [](char c) { return c == '-' || c == '@' || c == '.'; }, '_');
  return k;
}

// H Table II: every H learner's cost for the frame, predicted before it
// learns the frame, against the geometric cost of the pixel's cell (the
// geometry MLP on the cell's measured features), over the pixels that have
// one and that every H learner predicts: all of them, and (as H: "we look
// strictly at points lying above the ground plane") those whose point is at
// least above_ground_m above the frame's plane.
//
// Why one wins: the same over pixels whose reference is < 128 and >= 128,
// with each learner's mean signed difference (bias), and the "mixture
// response": the MLP's cost of the mean feature vector of a colour whose
// pixels are a share w of clearly lethal cells (reference >= 200) and 1 - w
// of clearly low-cost ones (<= 40) - which is what "h" predicts for such a
// colour - beside what "h-direct" predicts for it (the mean of the costs).
class HComparison {
 public:
  HComparison(std::vector<LearnerScore*> learners, double above_ground_m, const learn::MlpModel& model)
      : learners_(std::move(learners)),
        model_(model),
        above_ground_m_(above_ground_m),
        all_(learners_.size()),
        above_(learners_.size()),
        above_low_(learners_.size()),
        above_high_(learners_.size()) {}

  // cells_frame: label_cost = geometric cost (NearRangeGeometry::apply).
  void add(const AppearanceFrame& cells_frame) {
    const cv::Mat& reference = cells_frame.label_cost;
    if (reference.empty()) return;
    cv::Mat common = reference > 0;
    reference_all_ += cv::countNonZero(common);
    std::vector<cv::Mat> predicted;
    for (LearnerScore* s : learners_) {
      predicted.push_back(s->learner->predict(cells_frame));  // before learn(): predict-then-learn
      common &= predicted.back() != appearance::kNoPrediction;
    }
    cv::Mat above = cv::Mat::zeros(reference.size(), CV_8U);
    if (cells_frame.ground.valid && cells_frame.points_camera.type() == CV_32FC3) {
      for (int r = 0; r < reference.rows; ++r) {
        const auto* p = cells_frame.points_camera.ptr<cv::Vec3f>(r);
        const auto* ref = reference.ptr<std::uint8_t>(r);
        auto* a = above.ptr<std::uint8_t>(r);
        for (int c = 0; c < reference.cols; ++c) {
          if (ref[c] == 0) continue;
          a[c] = cells_frame.ground.heightOf(Eigen::Vector3d(p[c][0], p[c][1], p[c][2])) >= above_ground_m_ ? 1 : 0;
        }
      }
    }
    reference_above_ += cv::countNonZero(above);
    if (cells_frame.cell_features.type() == CV_32FC(8) && cells_frame.cell_features.size() == reference.size()) {
      for (int r = 0; r < reference.rows; ++r) {
        const auto* ref = reference.ptr<std::uint8_t>(r);
        const auto* f = cells_frame.cell_features.ptr<float>(r);
        for (int c = 0; c < reference.cols; ++c) {
          if (ref[c] == 0 || (ref[c] > kLowCost && ref[c] < kLethalCost)) continue;
          Pure& pure = ref[c] <= kLowCost ? low_ : lethal_;
          for (int j = 0; j < 8; ++j) pure.features(j) += f[8 * c + j];
          pure.cost += ref[c];
          ++pure.count;
        }
      }
    }
    const cv::Mat common_above = common & above;
    // Where the learners differ: pixels whose reference says traversable, and the others.
    const cv::Mat high = reference >= appearance::kTraversableBelow;
    const cv::Mat above_high = common_above & high, above_low = common_above & ~high;
    const auto add = [&](const cv::Mat& p, const cv::Mat& mask, appearance::CostDifference& d) {
      if (Status st = appearance::addCostDifference(reference, p, mask, d); !st) fail(st.error().message);
    };
    for (std::size_t i = 0; i < learners_.size(); ++i) {
      add(predicted[i], common, all_[i]);
      add(predicted[i], common_above, above_[i]);
      add(predicted[i], above_low, above_low_[i]);
      add(predicted[i], above_high, above_high_[i]);
    }
    ++frames_;
  }

  void print(const std::string& source) const {
    const auto line = [&](const char* points, std::int64_t reference, const std::vector<appearance::CostDifference>& d) {
      std::cout << "source=" << source << " compare=h-table-ii points=" << points << " frames=" << frames_
                << " reference_px=" << reference << " compared_px=" << (d.empty() ? 0 : d.front().samples);
      for (std::size_t i = 0; i < learners_.size(); ++i) {
        std::cout << " " << keyOf(learners_[i]->label) << "_mad=" << d[i].mean() << " " << keyOf(learners_[i]->label)
                  << "_bias=" << d[i].bias();
      }
      std::cout << "\n";
    };
    line("above_ground", reference_above_, above_);
    line("all", reference_all_, all_);
    line("above_ground_reference_below_128", reference_above_, above_low_);
    line("above_ground_reference_from_128", reference_above_, above_high_);
    // The check: colour-predicted geometry ("h") beats the direct colour -> cost baseline ("h-direct").
    const auto find = [&](const std::string& label) -> int {
      for (std::size_t i = 0; i < learners_.size(); ++i) {
        if (learners_[i]->label == label) return static_cast<int>(i);
      }
      return -1;
    };
    const int h = find("h"), direct = find("h-direct");
    if (h >= 0 && direct >= 0) {
      const auto beats = [](const appearance::CostDifference& a, const appearance::CostDifference& b) {
        return a.samples > 0 && a.mean() < b.mean();
      };
      std::cout << "source=" << source << " compare=h-table-ii h_beats_direct_above_ground="
                << (beats(above_[h], above_[direct]) ? "true" : "false")
                << " h_beats_direct_all=" << (beats(all_[h], all_[direct]) ? "true" : "false") << "\n";
    }
    if (low_.count == 0 || lethal_.count == 0) return;
    const Eigen::VectorXd low = low_.features / static_cast<double>(low_.count);
    const Eigen::VectorXd lethal = lethal_.features / static_cast<double>(lethal_.count);
    const auto csv = [](const Eigen::VectorXd& v) {
      std::ostringstream out;
      for (Eigen::Index j = 0; j < v.size(); ++j) out << (j ? "," : "") << v(j);
      return out.str();
    };
    std::cout << "source=" << source << " compare=h-mixture low_px=" << low_.count << " lethal_px=" << lethal_.count
              << " low_mean_features=" << csv(low) << " lethal_mean_features=" << csv(lethal) << "\n";
    for (double w : {0.0, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0}) {
      const Eigen::VectorXd mixed = (1.0 - w) * low + w * lethal;
      const auto cost = model_.cost(mixed);
      const double direct_cost = (1.0 - w) * low_.cost / static_cast<double>(low_.count) +
                                 w * lethal_.cost / static_cast<double>(lethal_.count);
      std::cout << "source=" << source << " compare=h-mixture lethal_share=" << w
                << " h_cost=" << (cost ? *cost : std::numeric_limits<double>::quiet_NaN())
                << " h_direct_cost=" << direct_cost << "\n";
    }
  }

 private:
  static constexpr std::uint8_t kLowCost = 40, kLethalCost = 200;
  struct Pure {
    Eigen::VectorXd features = Eigen::VectorXd::Zero(8);
    double cost = 0.0;
    std::int64_t count = 0;
  };
  std::vector<LearnerScore*> learners_;
  const learn::MlpModel& model_;
  double above_ground_m_;
  Pure low_, lethal_;
  std::vector<appearance::CostDifference> all_, above_, above_low_, above_high_;
  std::int64_t reference_all_ = 0, reference_above_ = 0;
  int frames_ = 0;
};

void printScores(std::vector<LearnerScore>& scores, const std::string& source, double target_min_m, double target_max_m) {
  const LearnerScore* best = nullptr;
  double best_error = 2.0;
  for (LearnerScore& s : scores) {
    const std::string prefix = "source=" + source + " learner=" + s.label;
    for (const appearance::BandStats& b : s.score.bands()) appearance::printBandStats(std::cout, prefix, b);
    const appearance::BandStats target = s.score.combined(target_min_m, target_max_m);
    appearance::printBandStats(std::cout, prefix, target);
    std::cout << prefix << " frames=" << s.frames << " learn_ms_per_frame=" << s.learn_ms / std::max(s.frames, 1)
              << " predict_ms_per_frame=" << s.predict_ms / std::max(s.frames, 1) << "\n";
    const double e = target.balancedError();
    if (std::isfinite(e) && target.coverage() >= 0.8 && e < best_error) {
      best_error = e;
      best = &s;
    }
  }
  const std::string band = appearance::RangeBand{target_min_m, target_max_m}.name();
  if (best) {
    std::cout << "source=" << source << " best=" << best->label << " band=" << band
              << " balanced_error=" << best_error << " target_met=" << (best_error <= 0.15 ? "true" : "false") << "\n";
  } else {
    std::cout << "source=" << source << " best=none band=" << band << " target_met=false (no learner with coverage >= 0.8)\n";
  }
}

struct TimelineOptions {
  double change_at_s = -1.0;   // < 0: no change to recover from
  double useful_error = 0.25;  // a frame's predictions are useful at or below this balanced error ...
  double useful_coverage = 0.5;  // ... with at least this coverage
  double before_s = 5.0;       // "before": the pooled error of this long before the change
  double window_s = 1.0;       // recovery is judged on the pooled error of this long from each frame
  double tolerance = 0.02;     // "within 2 points of before" (issue #7)
};

appearance::BandStats pooled(const std::vector<std::pair<double, appearance::BandStats>>& timeline, double from_s,
                             double to_s) {
  appearance::BandStats out;
  for (const auto& [t, b] : timeline) {
    if (t >= from_s && t < to_s) {
      out.band = b.band;
      out.add(b);
    }
  }
  return out;
}

// --timeline: per second of the run, each learner's target-band balanced
// error and coverage (the frames of [k, k + 1) s pooled), then
//   time_to_useful_s: the first frame's time whose own error <= useful_error
//     at coverage >= useful_coverage (H: "a couple of seconds");
//   with a change at T: before_error (pooled over [T - before_s, T)),
//     peak_error (the worst second in [T, T + 5)), recovery_s: the first
//     frame time t >= T, minus T, from which the pooled error of [t, t +
//     window_s) is within `tolerance` of before_error (issue #7: within 5 s).
void printTimeline(const std::vector<LearnerScore>& scores, const std::string& source, const TimelineOptions& o) {
  for (const LearnerScore& s : scores) {
    if (s.timeline.empty()) continue;
    const std::string prefix = "source=" + source + " learner=" + s.label;
    const double t0 = s.timeline.front().first;
    const double t_end = s.timeline.back().first;
    for (int k = 0; t0 + k <= t_end; ++k) {
      const appearance::BandStats b = pooled(s.timeline, t0 + k, t0 + k + 1);
      std::cout << prefix << " timeline_s=" << k << " balanced_error=" << b.balancedError()
                << " coverage=" << b.coverage() << " labelled=" << b.traversable + b.obstacle << "\n";
    }
    double useful = std::numeric_limits<double>::quiet_NaN();
    for (const auto& [t, b] : s.timeline) {
      if (b.balancedError() <= o.useful_error && b.coverage() >= o.useful_coverage) {
        useful = t - t0;
        break;
      }
    }
    std::cout << prefix << " time_to_useful_s=" << useful << " useful_error=" << o.useful_error
              << " useful_coverage=" << o.useful_coverage << "\n";
    if (o.change_at_s < 0.0) continue;
    const double change = t0 + o.change_at_s;
    const double before = pooled(s.timeline, change - o.before_s, change).balancedError();
    double peak = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 5; ++k) {
      const double e = pooled(s.timeline, change + k, change + k + 1).balancedError();
      if (std::isfinite(e) && !(e <= peak)) peak = e;
    }
    double recovery = std::numeric_limits<double>::quiet_NaN();
    for (const auto& [t, b] : s.timeline) {
      if (t < change || t + o.window_s > t_end + 1e-9) continue;
      if (pooled(s.timeline, t, t + o.window_s).balancedError() <= before + o.tolerance) {
        recovery = t - change;
        break;
      }
    }
    std::cout << prefix << " change_at_s=" << o.change_at_s << " before_error=" << before << " peak_error=" << peak
              << " recovery_s=" << recovery
              << " recovered_within_5s=" << (std::isfinite(recovery) && recovery <= 5.0 ? "true" : "false") << "\n";
  }
}

}  // namespace

void addAppearanceCommands(CLI::App& predict, CLI::App& eval) {
  // ---- farsight predict appearance -------------------------------------------------
  struct PredictArgs {
    std::string image, depth, calib, out, sequence, labels_out;
    std::string learner{appearance::kDefaultAppearanceLearner};
    double near_range_m = 12.0;
    ConfigOptions config;
  };
  auto p = std::make_shared<PredictArgs>();
  CLI::App* pc = predict.add_subcommand("appearance", "learn near-to-far from depth, write the last frame's cost PNG");
  pc->add_option("--image", p->image, "RGB image of the (last) frame")->required()->check(CLI::ExistingFile);
  pc->add_option("--depth", p->depth, "depth PNG: uint16, metres * 256, 0 = none")->required()->check(CLI::ExistingFile);
  pc->add_option("--calib", p->calib, "calibration: YAML (fx, fy, cx, cy, width, height[, ground_plane]) or ORFD txt")
      ->required()
      ->check(CLI::ExistingFile);
  pc->add_option("--near-range", p->near_range_m, "depth below this [m] acts as stereo range")->capture_default_str();
  pc->add_option("--out", p->out, "output PNG: uint8, 0 = no prediction, 1-255 H cost, >= 128 not traversable")->required();
  pc->add_option("--learner", p->learner, "learner name (" + [] {
    std::string s;
    for (const auto& n : appearance::appearanceLearnerNames()) s += (s.empty() ? "" : ", ") + n;
    return s;
  }() + ")")->capture_default_str();
  pc->add_option("--sequence", p->sequence, "learn over this folder's frames in order first (ORFD layout or <t>.png + <t>_depth.png)")
      ->check(CLI::ExistingDirectory);
  pc->add_option("--labels-out", p->labels_out, "also write the last frame's near-range labels (label_cost) as PNG");
  addConfigOptions(*pc, p->config);
  pc->callback([p] {
    if (!(p->near_range_m > 0.0)) fail("--near-range: must be > 0");
    const config::ConfigReader config = loadConfig(p->config);
    const appearance::NearRangeGeometryConfig geometry_config = readNearGeometryConfig(config, p->near_range_m);
    const appearance::HorizonPriorConfig horizon_prior = readHorizonPriorConfig(config);
    auto learners = makeLearners({p->learner}, config, appearance::LearnerContext{p->near_range_m});
    AppearanceLearner& learner = *learners.front().learner;
    // The H learners learn from the near range's cells (label_cost = their geometric cost).
    std::optional<appearance::NearRangeGeometry> geometry;
    if (learnsFromCells(learner)) geometry.emplace(makeNearGeometry(geometry_config));
    const auto supervised = [&](AppearanceFrame frame) {
      if (geometry) geometry->apply(frame);
      return frame;
    };
    int frames = 0;
    if (!p->sequence.empty()) {
      auto entries = appearance::listSequence(p->sequence);
      if (!entries) fail(entries.error().message);
      std::error_code ec;
      for (const auto& e : *entries) {
        if (fs::equivalent(e.image_path, p->image, ec)) continue;  // the last frame comes below
        learner.learn(supervised(loadLabelledFrame(e.image_path, e.depth_path,
                                                   e.calib_path.empty() ? p->calib : e.calib_path, stampOf(e.stem),
                                                   p->near_range_m)));
        ++frames;
      }
    }
    const AppearanceFrame frame = supervised(loadLabelledFrame(p->image, p->depth, p->calib, 0.0, p->near_range_m));
    learner.learn(frame);
    const cv::Mat own = learner.predict(frame);
    const cv::Mat cost = appearance::withHorizonPrior(frame, own, horizon_prior);
    ++frames;
    if (!cv::imwrite(p->out, cost)) fail(p->out + ": cannot write");
    if (!p->labels_out.empty() && !cv::imwrite(p->labels_out, frame.label_cost)) fail(p->labels_out + ": cannot write");
    std::cout << "out=" << p->out << " learner=" << learner.name() << " frames=" << frames
              << " ground_plane=" << (frame.ground.valid ? "valid" : "none") << " ground_normal="
              << frame.ground.normal.x() << "," << frame.ground.normal.y() << "," << frame.ground.normal.z()
              << " camera_height_m=" << frame.ground.offset_m
              << " labelled_px=" << cv::countNonZero(frame.label_cost) << " predicted_px=" << cv::countNonZero(cost)
              << " not_traversable_px=" << cv::countNonZero(cost >= appearance::kTraversableBelow) << "\n";
  });

  // ---- farsight eval appearance ----------------------------------------------------
  struct EvalArgs {
    std::string dataset, sim, dump_dir;
    std::vector<std::string> learners;  // empty: every learner the build has
    double near_range_m = 0.0;  // 0: the source's default (ORFD 20 m, simulator 12 m)
    std::string bands;
    double seconds = 30.0, rate_hz = 2.0, speed_mps = 1.0;
    int width = 640, height = 480, head = 0;
    std::string labels = "height";
    bool compare_h = false, timeline = false, place_truth = false;
    TimelineOptions timeline_options;
    ConfigOptions config;
  };
  auto a = std::make_shared<EvalArgs>();
  CLI::App* ec = eval.add_subcommand("appearance", "balanced error and coverage per range band of every appearance learner");
  auto* dataset_opt = ec->add_option("--dataset", a->dataset, "ORFD-style folder (e.g. ../shared/data/orfd)")
                          ->check(CLI::ExistingDirectory);
  ec->add_option("--sim", a->sim, "simulator scenario name or YAML, scored against ground truth")->excludes(dataset_opt);
  ec->add_option("--learner", a->learners, "learners to score, NAME or NAME@VARIANT (default: all)")->expected(1, -1);
  ec->add_option("--near-range", a->near_range_m, "near range [m] (default ORFD 20, simulator 12)");
  ec->add_option("--bands", a->bands, "range bands MIN-MAX,... [m] (default ORFD 20-30,30-45,45-70; sim 12-25,25-40,40-70)");
  ec->add_option("--seconds", a->seconds, "simulated run length [s]")->capture_default_str();
  ec->add_option("--rate", a->rate_hz, "simulator frames per second")->capture_default_str();
  ec->add_option("--speed", a->speed_mps, "simulated driving speed [m/s]")->capture_default_str();
  ec->add_option("--width", a->width, "simulator image width")->capture_default_str();
  ec->add_option("--height", a->height, "simulator image height")->capture_default_str();
  ec->add_option("--head", a->head, "with --sim: the robot's stereo head whose left camera is scored (0: the left head, which looks right)")->capture_default_str();
  ec->add_option("--dump", a->dump_dir, "write every frame's image, labels, truth and predictions here (created)");
  ec->add_option("--labels", a->labels,
                 "supervision of the learners other than h / h-direct (which always learn from the near range's "
                 "cells): height (the near-range height rule, as the N learners' stereo labels), geometry (the "
                 "geometry MLP's cost of each point's cell, the live service's frame labels) or truth (with --sim: "
                 "the truth itself inside the near range); geometry and truth set the N learners' supervision: cells")
      ->check(CLI::IsMember({"height", "geometry", "truth"}))
      ->capture_default_str();
  ec->add_flag("--compare-h", a->compare_h,
               "H Table II: mean absolute difference of h's and h-direct's cost (predicted before learning each "
               "frame) from the geometric cost of the near range's cells (default learners: h h-direct)");
  ec->add_flag("--place-truth", a->place_truth,
               "with --sim: also place the truth's own pixels (obstacle 255, traversable 25) as the service places "
               "costs (placed_band lines of learner=truth-pixels): the error the placement alone adds");
  ec->add_flag("--timeline", a->timeline, "per second: each learner's target-band balanced error, time to useful predictions");
  ec->add_option("--change-at", a->timeline_options.change_at_s,
                 "with --timeline: time [s from the run's start] of a change (e.g. the scenario's lighting) to measure recovery from");
  ec->add_option("--useful-error", a->timeline_options.useful_error,
                 "with --timeline: a frame is useful at or below this balanced error")
      ->capture_default_str();
  addConfigOptions(*ec, a->config);
  ec->callback([a] {
    if (!a->dump_dir.empty()) {
      std::error_code mk;
      fs::create_directories(a->dump_dir, mk);
      if (mk) fail("--dump " + a->dump_dir + ": " + mk.message());
    }
    if (a->dataset.empty() == a->sim.empty()) fail("give one of --dataset or --sim");
    const bool sim = !a->sim.empty();
    if (a->labels == "truth" && !sim) fail("--labels truth needs --sim (a dataset has no truth beyond its depth)");
    const double near = a->near_range_m > 0.0 ? a->near_range_m : (sim ? 12.0 : 20.0);
    auto bands = appearance::parseBands(!a->bands.empty() ? a->bands : (sim ? "12-25,25-40,40-70" : "20-30,30-45,45-70"));
    if (!bands) fail(bands.error().message);
    // The target bands: 20-45 m on ORFD, 12-40 m in the simulator.
    const double target_min = sim ? 12.0 : 20.0, target_max = sim ? 40.0 : 45.0;

    const config::ConfigReader config = loadConfig(a->config);
    const appearance::NearRangeGeometryConfig geometry_config = readNearGeometryConfig(config, near);
    const appearance::PlacementConfig placement = readPlacementConfig(config);
    const appearance::HorizonPriorConfig horizon_prior = readHorizonPriorConfig(config);
    std::vector<LearnerScore> scores;
    // The near-range supervision itself against the truth (inside the near range only): the
    // height rule's labels and the cells' geometric costs (>= 128: not traversable).
    appearance::BandedScore supervision({appearance::RangeBand{0.0, near}});
    appearance::BandedScore cell_supervision({appearance::RangeBand{0.0, near}});
    const bool all = a->learners.empty() && !a->compare_h;
    std::vector<std::string> labels = a->learners;
    if (labels.empty()) labels = a->compare_h ? std::vector<std::string>{"h", "h-direct"} : appearance::appearanceLearnerNames();
    // --labels geometry | truth: the N learners learn the labels this command makes (supervision: cells).
    const appearance::LearnerContext context{near, a->labels != "height"};
    for (auto& [label, learner] : makeLearners(labels, config, context, all)) {
      LearnerScore& s = scores.emplace_back(label, std::move(learner), appearance::BandedScore(*bands));
      s.from_cells = learnsFromCells(*s.learner) || a->labels == "geometry";
    }
    std::optional<appearance::NearRangeGeometry> geometry;
    if (std::any_of(scores.begin(), scores.end(), [](const LearnerScore& s) { return s.from_cells; })) {
      geometry.emplace(makeNearGeometry(geometry_config));
    }
    std::optional<HComparison> comparison;
    if (a->compare_h) {
      std::vector<LearnerScore*> h_learners;
      for (LearnerScore& s : scores) {
        if (dynamic_cast<const appearance::HistogramLearner*>(&appearance::unsmoothed(*s.learner)) != nullptr) h_learners.push_back(&s);
      }
      if (h_learners.empty()) fail("--compare-h: no h learner among --learner");
      comparison.emplace(std::move(h_learners), geometry_config.geometry.above_ground_m, geometry->model());
    }
    // --place-truth: a perfect per-pixel classifier, placed like the learners' costs.
    std::optional<LearnerScore> truth_pixels;
    if (a->place_truth) {
      if (!sim) fail("--place-truth needs --sim (the placed cells are scored against the simulator's world)");
      truth_pixels.emplace("truth-pixels", nullptr, appearance::BandedScore(*bands));
    }
    const appearance::RangeBand target_band{target_min, target_max};
    double cells_ms = 0.0;
    int cell_pixels = 0, frames_seen = 0;
    // One frame through every learner: the cells' supervision for those that
    // learn from it, H Table II's predict-then-learn comparison, the scores.
    const auto process = [&](const AppearanceFrame& frame, const cv::Mat& truth, const cv::Mat& truth_depth, int index,
                             const SimFrame* sim_frame) {
      // --labels truth: the truth inside the near range replaces the height
      // rule's labels (a perfect supervisor: what is left is the learner's own error).
      AppearanceFrame truth_labelled;
      if (a->labels == "truth") {
        truth_labelled = frame;
        truth_labelled.label_cost = truthCosts(truth, truth_depth < near);
      }
      const AppearanceFrame& labelled = a->labels == "truth" ? truth_labelled : frame;
      dumpFrame(a->dump_dir, index, labelled, truth);
      if (Status st = supervision.add(truth, truth_depth, labelled.label_cost); !st) fail(st.error().message);
      AppearanceFrame cells_frame;
      if (geometry) {
        const auto t0 = Clock::now();
        cells_frame = frame;  // shares the image and points; apply() replaces label_cost and cell_features
        cell_pixels += geometry->apply(cells_frame).pixels;
        cells_ms += msSince(t0);
        if (Status st = cell_supervision.add(truth, truth_depth, cells_frame.label_cost); !st) fail(st.error().message);
      }
      ++frames_seen;
      if (comparison) comparison->add(cells_frame);
      if (truth_pixels && sim_frame) {
        const cv::Mat perfect = truthCosts(truth, cv::Mat(truth.size(), CV_8UC1, cv::Scalar(255)));
        scorePlaced(*truth_pixels, frame, perfect, *sim_frame, placement);
      }
      for (LearnerScore& s : scores) {
        const FramePrediction predicted = learnAndScore(s, s.from_cells ? cells_frame : labelled, truth, truth_depth,
                                                        horizon_prior, a->dump_dir, index);
        if (sim_frame) scorePlaced(s, frame, predicted.own, *sim_frame, placement);
        if (a->timeline) {
          appearance::BandedScore one({target_band});
          if (Status st = one.add(truth, truth_depth, predicted.image); !st) fail(st.error().message);
          s.timeline.emplace_back(frame.stamp_s, one.bands().front());
        }
      }
    };

    std::string source;
    if (sim) {
      auto scenario = sim::loadScenarioByNameOrPath(a->sim);
      if (!scenario) fail(scenario.error().message);
      source = "sim:" + scenario->name;
      SimFrameSource::Options options;
      options.width = a->width;
      options.height = a->height;
      options.rate_hz = a->rate_hz;
      options.speed_mps = a->speed_mps;
      options.head = a->head;
      options.near_range_m = near;
      auto frames = SimFrameSource::create(*scenario, options);
      if (!frames) fail(frames.error().message);
      const auto score_placed = [&](LearnerScore& s) {
        for (const appearance::RangeBand& b : *bands) s.placed.emplace_back((*frames)->world(), std::vector<double>{b.min_m, b.max_m});
        s.placed.emplace_back((*frames)->world(), std::vector<double>{target_min, target_max});
      };
      for (LearnerScore& s : scores) score_placed(s);
      if (truth_pixels) score_placed(*truth_pixels);
      const int count = std::max(1, static_cast<int>(std::lround(a->seconds * a->rate_hz)));
      for (int i = 0; i < count; ++i) {
        auto f = (*frames)->next();
        if (!f) fail(f.error().message);
        process(f->frame, f->truth, f->truth_depth_m, i, &*f);
      }
    } else {
      source = "dataset:" + fs::path(a->dataset).lexically_normal().filename().string();
      if (source == "dataset:") source = "dataset:" + fs::path(a->dataset).lexically_normal().parent_path().filename().string();
      int index = 0;
      for (const std::string& dir : sequenceDirs(a->dataset)) {
        auto entries = appearance::listSequence(dir);
        if (!entries) fail(entries.error().message);
        for (auto& s : scores) s.learner->reset();  // each sequence is its own run
        for (const auto& e : *entries) {
          if (e.calib_path.empty()) fail(dir + ": frame " + e.stem + " has no calib/" + e.stem + ".txt");
          const AppearanceFrame frame = loadLabelledFrame(e.image_path, e.depth_path, e.calib_path, stampOf(e.stem), near);
          const cv::Mat truth = appearance::classifyHeights(frame.points_camera, frame.ground, appearance::HeightRule{},
                                                            0.0, std::numeric_limits<double>::infinity());
          cv::Mat depth;
          cv::extractChannel(frame.points_camera, depth, 2);
          process(frame, truth, depth, index, nullptr);
          ++index;
        }
      }
    }
    std::cout << "source=" << source << " near_range_m=" << near << " learners=" << scores.size()
              << " horizon_prior=" << (horizon_prior.enabled ? "on" : "off")
              << " horizon_min_elevation_deg=" << horizon_prior.min_elevation_deg << "\n";
    appearance::printBandStats(std::cout, "source=" + source + " supervision=near-range-labels", supervision.bands().front());
    if (geometry) {
      appearance::printBandStats(std::cout, "source=" + source + " supervision=near-range-cells",
                                 cell_supervision.bands().front());
      std::cout << "source=" << source << " near_geometry_range_m=" << geometry_config.near_range_m
                << " cell_px_per_frame=" << cell_pixels / std::max(frames_seen, 1)
                << " cells_ms_per_frame=" << cells_ms / std::max(frames_seen, 1) << "\n";
    }
    printScores(scores, source, target_min, target_max);
    for (const LearnerScore& s : scores) printPlaced(s, source, a->dump_dir);
    if (truth_pixels) printPlaced(*truth_pixels, source, a->dump_dir);
    if (comparison) comparison->print(source);
    if (a->timeline) printTimeline(scores, source, a->timeline_options);
  });
}

}  // namespace farsight::cli

#include "tools/farsight/appearance_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "common/grid/cell_index.hpp"
#include "tools/farsight/cli_options.hpp"

namespace farsight::cli {

namespace fs = std::filesystem;
using appearance::AppearanceFrame;

void scorePlaced(LearnerScore& s, const std::vector<appearance::PlacedCell>& cells, const SimFrame& sim_frame,
                 double cell_size_m) {
  for (const appearance::PlacedCell& c : cells) {
    const Eigen::Vector2d odom = grid::cellCenter(c.index, cell_size_m);
    const Eigen::Vector2d map = (sim_frame.T_map_odom * Eigen::Vector3d(odom.x(), odom.y(), 0.0)).head<2>();
    const bool flagged = c.lethal || c.cost >= appearance::kTraversableBelow;
    for (LayerScore& band : s.placed) band.addCell(map, cell_size_m, flagged, sim_frame.robot_map);
  }
}

void scorePlaced(LearnerScore& s, const AppearanceFrame& frame, const cv::Mat& cost, const SimFrame& sim_frame,
                 const appearance::PlacementConfig& placement) {
  auto cells = appearance::rasteriseCosts(frame, cost, placement);
  if (!cells) fail(s.label + ": placement: " + cells.error().message);
  std::vector<appearance::PlacedCell> placed;
  for (const appearance::RasterCell& c : *cells) placed.push_back({c.index, c.cost, false});
  scorePlaced(s, placed, sim_frame, placement.cell_size_m);
}

void printPlaced(const LearnerScore& s, const std::string& source, const std::string& dump_dir) {
  if (!dump_dir.empty() && !s.placed.empty()) {
    const std::string path = (fs::path(dump_dir) / ("placed_" + s.label + ".png")).string();
    if (Status st = s.placed.back().writeVerdictPng(path); !st) std::cerr << "warning: " << st.error().message << "\n";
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

void dumpFrame(const std::string& dir, int index, const AppearanceFrame& frame, const cv::Mat& truth) {
  if (dir.empty()) return;
  const std::string base = (fs::path(dir) / std::to_string(index)).string();
  cv::imwrite(base + "_image.png", frame.image_bgr);
  cv::imwrite(base + "_labels.png", frame.label_cost);
  cv::imwrite(base + "_truth.png", truth * 100);
}

cv::Mat truthCosts(const cv::Mat& truth, const cv::Mat& where) {
  cv::Mat cost(truth.size(), CV_8UC1, cv::Scalar(appearance::kNoPrediction));
  cost.setTo(25, (truth == static_cast<std::uint8_t>(appearance::HeightClass::kTraversable)) & where);
  cost.setTo(255, (truth == static_cast<std::uint8_t>(appearance::HeightClass::kObstacle)) & where);
  return cost;
}

std::string keyOf(const std::string& label) {
  std::string k = label;
  std::replace_if(k.begin(), k.end(), [](char c) { return c == '-' || c == '@' || c == '.'; }, '_');
  return k;
}

HComparison::HComparison(std::vector<LearnerScore*> learners, double above_ground_m, const learn::MlpModel& model)
    : learners_(std::move(learners)),
      model_(model),
      above_ground_m_(above_ground_m),
      all_(learners_.size()),
      above_(learners_.size()),
      above_low_(learners_.size()),
      above_high_(learners_.size()) {}

void HComparison::add(const AppearanceFrame& cells_frame) {
  const cv::Mat& reference = cells_frame.label_cost;
  if (reference.empty()) return;
  cv::Mat common = reference > 0;
  reference_all_ += cv::countNonZero(common);
  std::vector<cv::Mat> predicted;
  for (LearnerScore* s : learners_) {
    predicted.push_back(s->pipeline->learner().predict(cells_frame));  // before learn(): predict-then-learn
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

void HComparison::print(const std::string& source) const {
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


void printScores(const std::vector<LearnerScore>& scores, const std::string& source, double target_min_m, double target_max_m) {
  const LearnerScore* best = nullptr;
  double best_error = 2.0;
  for (const LearnerScore& s : scores) {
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


namespace {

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

}  // namespace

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


}  // namespace farsight::cli

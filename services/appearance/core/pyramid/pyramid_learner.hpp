#pragma once
// N - Hadsell et al., "Online Learning for Offroad Robots: Using Spatial
// Label Propagation to Learn Long-Range Traversability" (RSS 2007), behind
// the AppearanceLearner interface as "n-rbf" and "n-cnn". Per frame (N §IV-A):
//  1. the distance-normalised pyramid (36 horizon-levelled bands around
//     footlines 2^(1/6) apart, 20 px high) and overlapping windows on it,
//     each window placed on the ground (camera frame, then odom);
//  2. a feature vector per window: RBF layer over 120 K-means centres, or the
//     offline-trained CNN (N Table I);
//  3. windows inside the stereo range take the frame's label_cost (share of
//     their footprint pixels >= 128 -> obstacle);
//  4. each labelled, unoccluded window queries the quad-tree of past views
//     within propagation_radius_m: those earlier (far) views get its label;
//  5. labelled and propagated samples go into two ring buffers (traversable /
//     not); the logistic regression trains on a balanced epoch of both by
//     SGD with weight decay towards the default weights;
//  6. the unlabelled windows are stored in the quad-tree (at most one view
//     per place and scale; bounded, oldest dropped);
// and predict() classifies every window and paints its cost, 1 + floor(254 p)
// with p = P(not traversable) (so >= 128 iff p >= 0.5), on the image pixels
// whose ground distance is nearest its band's footline.
//
// learn() and predict() on the same frame share one pyramid and feature pass
// (a frame is recognised by its image buffer, size, stamp, pose and plane).
// Frames wider than max_image_width are area-downscaled first (the costs are
// painted back at full size). Bad input (no or implausible ground plane,
// wrong image type or size, a frame of one colour) is a counted skip: learn()
// does nothing, predict() returns all kNoPrediction. NaN points are ignored.
// Deterministic for a seed. Not thread safe.
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/pyramid/balanced_ring_buffers.hpp"
#include "services/appearance/core/pyramid/distance_pyramid.hpp"
#include "services/appearance/core/pyramid/online_logistic.hpp"
#include "services/appearance/core/pyramid/pyramid_model.hpp"
#include "services/appearance/core/pyramid/rbf_features.hpp"
#include "services/appearance/core/pyramid/view_quad_tree.hpp"

namespace farsight::config {
class ConfigReader;
}

namespace farsight::appearance::pyramid {

enum class PyramidFeatureKind { kRbf, kCnn };

// PyramidLearnerConfig::model_path that loads no model (n-rbf learns its centres online).
inline constexpr std::string_view kNoPyramidModel = "none";

struct PyramidLearnerConfig {
  PyramidFeatureKind features = PyramidFeatureKind::kCnn;
  PyramidConfig pyramid;
  int window_stride_px = 4;     // band columns between windows (even: the CNN's S0 grid)
  int max_image_width = 320;    // wider frames are downscaled to this first [px]
  // Model file (pyramid_model.proto): the CNN weights (required for n-cnn),
  // RBF centres, default classifier weights. Empty: the shipped model
  // (defaultPyramidModelPath()). kNoPyramidModel ("none"): no model; n-rbf
  // learns its centres from the first frames and starts from zero weights.
  std::string model_path;
  RbfConfig rbf;                 // window size and K-means of centres learned online
  int rbf_init_min_patches = 2000;  // centres are learned once this many windows were seen

  // Window labels from label_cost over the window's footprint (the image
  // area nearest its footline point: stride wide, half a scale step deep).
  double min_label_fraction = 0.05;  // labelled share of the footprint
  int min_label_pixels = 3;
  double obstacle_fraction = 0.5;    // labelled pixels >= 128 that make the window an obstacle

  // Spatial label propagation (N §IV-C).
  bool propagate_labels = true;
  double propagation_radius_m = 0.35;  // r of N's query [m]
  int max_stored_views = 150000;       // bounded memory: the oldest view is dropped
  // A labelled window whose footprint's measured depth is below this share of
  // its footline depth sees something in front of its ground point: it is
  // trained on but not used as a query point.
  double occlusion_depth_ratio = 0.85;

  // Ring buffers and SGD (N §IV-C, §IV-D).
  int buffer_capacity = 3000;    // per class
  int min_samples_per_class = 20;
  // Chosen on simulator drives (docs/decisions.md, "Strong weight decay"): with offline-trained defaults, near
  // labels alone pull far predictions off unless the decay keeps them close.
  double learning_rate = 0.005;
  double weight_decay = 0.05;    // towards the default weights (trained ones, from the model)
  // Without trained defaults (n-rbf without a model) learning starts from
  // zero: faster, and the decay towards zero is plain, weak L2.
  double untrained_learning_rate = 0.02;
  double untrained_weight_decay = 1e-4;
  int epochs_per_frame = 1;
  int max_sgd_steps_per_frame = 6000;

  // Output: pixels above a column's farthest painted ground (objects standing
  // there reaching above the horizon, terrain rising beyond the fitted plane)
  // take that ground's cost, up to the image rows of an object
  // max_object_height_m tall standing at its distance (open sky stays
  // unpredicted). kObstacles extends only obstacle costs.
  enum class ExtendUpward { kNone, kObstacles, kAll };
  ExtendUpward extend_upward = ExtendUpward::kObstacles;
  double max_object_height_m = 6.0;
  double min_image_stddev = 2.0;  // 8-bit counts; flatter frames count as one colour
  std::uint32_t seed = 1;

  Status validate() const;  // errors name the field: "n.window_stride_px: must be even"
};

// Reads the keys of PyramidLearnerConfig from a YAML section (same names;
// pyramid.* and rbf.* as sub-sections; features: rbf | cnn). Errors are
// recorded in the reader, named by key.
void readPyramidLearnerConfig(const config::ConfigReader& section, PyramidLearnerConfig& config);

struct PyramidLearnerStats {
  std::uint64_t frames_learned = 0;
  std::uint64_t frames_skipped_no_plane = 0;   // invalid or implausible ground plane
  std::uint64_t frames_skipped_bad_image = 0;  // wrong type or size
  std::uint64_t frames_skipped_one_colour = 0;
  std::uint64_t frames_bad_supervision = 0;    // label_cost / points_camera of the wrong type or size (ignored)
  std::uint64_t labelled_windows = 0;          // over all frames
  std::uint64_t propagated_samples = 0;        // earlier views trained on through the quad-tree
  std::uint64_t sgd_steps = 0;
  int buffer_traversable = 0;
  int buffer_obstacle = 0;
  std::size_t stored_views = 0;
  std::uint64_t dropped_views = 0;
  double last_loss = 0.0;  // mean cross-entropy of the last frame's SGD epoch
  // Last frame: windows and stage times [ms].
  int windows = 0;
  int bands = 0;
  double ms_pyramid = 0.0, ms_features = 0.0, ms_label = 0.0, ms_propagate = 0.0, ms_train = 0.0,
         ms_classify = 0.0, ms_paint = 0.0;
};

class PyramidLearner final : public AppearanceLearner {
 public:
  // Loads config.model_path (empty: the shipped model; "none": no model).
  // Errors: bad config, unreadable model, n-cnn without CNN weights, model
  // geometry or window size not matching.
  static Result<std::unique_ptr<PyramidLearner>> create(const PyramidLearnerConfig& config);
  static Result<std::unique_ptr<PyramidLearner>> create(const PyramidLearnerConfig& config, const PyramidModel& model);

  std::string_view name() const override { return kind_ == PyramidFeatureKind::kCnn ? "n-cnn" : "n-rbf"; }
  void learn(const AppearanceFrame& frame) override;
  cv::Mat predict(const AppearanceFrame& frame) override;
  void reset() override;

  // The pyramid (bands, windows) of the last prepared frame; null when that
  // frame was skipped.
  const Pyramid* lastPyramid() const { return state_.valid ? &state_.pyramid : nullptr; }
  const PyramidLearnerStats& stats() const { return stats_; }
  const OnlineLogistic& classifier() const { return *classifier_; }
  const PyramidLearnerConfig& config() const { return config_; }
  // True once predict() returns costs (default weights loaded, or trained).
  bool ready() const { return ready_; }

 private:
  // Identity of a frame: buffer, size, stamp, pose and plane. Compared
  // bytewise so a NaN plane still matches itself (one skip per frame).
  struct FrameKey {
    const void* data = nullptr;
    int rows = 0, cols = 0;
    std::array<double, 22> values{};  // stamp, T_odom_camera (16), normal (3), offset, valid
    bool same(const FrameKey& o) const {
      return data == o.data && rows == o.rows && cols == o.cols &&
             std::memcmp(values.data(), o.values.data(), sizeof(double) * values.size()) == 0;
    }
  };
  struct FrameState {
    FrameKey key;
    bool prepared = false;
    bool valid = false;
    double scale = 1.0;         // working / input resolution
    int input_rows = 0, input_cols = 0;
    std::optional<PyramidGeometry> geometry;
    Pyramid pyramid;
    FeatureMatrix features;     // one row per window
    bool has_features = false;
  };

  PyramidLearner(const PyramidLearnerConfig& config, std::unique_ptr<WindowFeatureExtractor> extractor,
                 Eigen::VectorXf default_weights, bool defaults_trained);
  // Validates and builds the pyramid and features of a frame (cached).
  FrameState& prepare(const AppearanceFrame& frame);
  void computeFeatures(FrameState& st);
  void collectRbfPatches(const FrameState& st);
  void ensureClassifier(int dim);
  // learn()'s steps, in order.
  // Per window: label -1 unlabelled, 0 traversable, 1 obstacle; occluded 1
  // where the labelled points lie well in front of the window's ground (its
  // label is not propagated to earlier views).
  struct WindowLabels {
    std::vector<std::int8_t> label;
    std::vector<std::uint8_t> occluded;
    int count = 0;  // labelled windows
  };
  // The label and depth masks as integral images at the working resolution
  // (scratch_mats_[0..3]).
  void integrateSupervision(const AppearanceFrame& frame, const FrameState& st, bool has_labels, bool has_points);
  WindowLabels labelWindows(const FrameState& st, bool has_labels) const;
  // Labelled windows into the buffers; with propagate_labels, their label to
  // the stored views of the same place too (N §IV-C).
  void pushAndPropagateLabels(const AppearanceFrame& frame, const FrameState& st, const WindowLabels& labels);
  void storeUnlabelledViews(const AppearanceFrame& frame, const FrameState& st, const WindowLabels& labels,
                            std::uint32_t frame_id);  // N §IV-A
  void train();
  WindowLayout layout() const;

  PyramidLearnerConfig config_;
  PyramidFeatureKind kind_;
  std::unique_ptr<WindowFeatureExtractor> extractor_;  // null until RBF centres are learned
  bool extractor_from_model_ = false;
  Eigen::VectorXf default_weights_;
  bool defaults_trained_ = false;
  std::unique_ptr<OnlineLogistic> classifier_;
  std::unique_ptr<BalancedRingBuffers> buffers_;
  std::unique_ptr<ViewMemory> memory_;
  PyramidBuilder builder_;
  FrameState state_;
  FeatureMatrix rbf_patches_;  // windows collected for online K-means
  Eigen::Index rbf_patch_count_ = 0;
  std::mt19937 rng_;
  std::uint32_t frame_counter_ = 0;
  bool ready_ = false;
  PyramidLearnerStats stats_;
  std::vector<float> scratch_;
  std::array<cv::Mat, 8> scratch_mats_;  // supervision masks and integral images, reused
};

// The learner for a config-key name: "n-rbf" or "n-cnn" (sets
// config.features). Errors: another name, or PyramidLearner::create's.
Result<std::unique_ptr<AppearanceLearner>> makePyramidLearner(std::string_view name, PyramidLearnerConfig config);

}  // namespace farsight::appearance::pyramid

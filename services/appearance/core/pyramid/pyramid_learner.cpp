#include "services/appearance/core/pyramid/pyramid_learner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "services/appearance/core/pyramid/pyramid_cnn.hpp"

namespace farsight::appearance::pyramid {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// N's probability -> H's cost scale: 1 + floor(254 p), so p >= 0.5 <=> cost >= 128.
std::uint8_t costOfProbability(float p) {
  const float c = 1.0f + std::floor(254.0f * std::clamp(p, 0.0f, 1.0f));
  return static_cast<std::uint8_t>(std::clamp(c, 1.0f, 255.0f));
}

// Sum of an integral image over pixels [x0, x1] x [y0, y1] (inclusive).
template <typename T>
double rectSum(const cv::Mat& integral, int x0, int y0, int x1, int y1) {
  return static_cast<double>(integral.at<T>(y1 + 1, x1 + 1)) - integral.at<T>(y0, x1 + 1) -
         integral.at<T>(y1 + 1, x0) + integral.at<T>(y0, x0);
}

}  // namespace

Status PyramidLearnerConfig::validate() const {
  if (Status s = pyramid.validate(); !s) return makeError("n." + s.error().message);
  if (Status s = rbf.validate(); !s) return makeError("n." + s.error().message);
  if (window_stride_px < 1 || window_stride_px > 64) return makeError("n.window_stride_px: must be within 1..64");
  if (max_image_width < 32) return makeError("n.max_image_width: must be >= 32");
  if (rbf_init_min_patches < rbf.centre_count) return makeError("n.rbf_init_min_patches: must be >= rbf.centre_count");
  if (!(min_label_fraction >= 0.0 && min_label_fraction <= 1.0)) return makeError("n.min_label_fraction: must be within 0..1");
  if (min_label_pixels < 1) return makeError("n.min_label_pixels: must be >= 1");
  if (!(obstacle_fraction > 0.0 && obstacle_fraction <= 1.0)) return makeError("n.obstacle_fraction: must be within (0, 1]");
  if (!(propagation_radius_m > 0.0) || !std::isfinite(propagation_radius_m)) {
    return makeError("n.propagation_radius_m: must be > 0");
  }
  if (max_stored_views < 1) return makeError("n.max_stored_views: must be >= 1");
  if (!(occlusion_depth_ratio > 0.0 && occlusion_depth_ratio <= 1.0)) {
    return makeError("n.occlusion_depth_ratio: must be within (0, 1]");
  }
  if (buffer_capacity < 1) return makeError("n.buffer_capacity: must be >= 1");
  if (min_samples_per_class < 1) return makeError("n.min_samples_per_class: must be >= 1");
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) return makeError("n.learning_rate: must be > 0");
  if (!(untrained_learning_rate > 0.0) || !std::isfinite(untrained_learning_rate)) {
    return makeError("n.untrained_learning_rate: must be > 0");
  }
  if (!(weight_decay >= 0.0) || !std::isfinite(weight_decay)) return makeError("n.weight_decay: must be >= 0");
  if (!(untrained_weight_decay >= 0.0) || !std::isfinite(untrained_weight_decay)) {
    return makeError("n.untrained_weight_decay: must be >= 0");
  }
  if (epochs_per_frame < 0) return makeError("n.epochs_per_frame: must be >= 0");
  if (max_sgd_steps_per_frame < 2) return makeError("n.max_sgd_steps_per_frame: must be >= 2");
  if (!(min_image_stddev >= 0.0)) return makeError("n.min_image_stddev: must be >= 0");
  if (!(max_object_height_m >= 0.0)) return makeError("n.max_object_height_m: must be >= 0");
  return okStatus();
}

Result<std::unique_ptr<PyramidLearner>> PyramidLearner::create(const PyramidLearnerConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  if (config.model_path != kNoPyramidModel) {
    const std::string path = config.model_path.empty() ? defaultPyramidModelPath() : config.model_path;
    auto model = loadPyramidModel(path);
    if (!model) return makeError("n.model_path: " + model.error().message);
    return create(config, *model);
  }
  if (config.features == PyramidFeatureKind::kCnn) {
    return makeError("n.model_path: n-cnn needs a model file with CNN weights (farsight-train-pyramid), not 'none'");
  }
  const int dim = config.rbf.centre_count;
  return std::unique_ptr<PyramidLearner>(new PyramidLearner(config, nullptr, Eigen::VectorXf::Zero(dim + 1), false));
}

Result<std::unique_ptr<PyramidLearner>> PyramidLearner::create(const PyramidLearnerConfig& config,
                                                               const PyramidModel& model) {
  if (Status s = config.validate(); !s) return s.error();
  if (Status s = model.validate(); !s) return makeError("model: " + s.error().message);
  if (Status s = checkModelGeometry(model.pyramid, config.pyramid); !s) return makeError("n." + s.error().message);
  std::unique_ptr<WindowFeatureExtractor> extractor;
  Eigen::VectorXf defaults;
  if (config.features == PyramidFeatureKind::kCnn) {
    if (!model.cnn) return makeError("n.model_path: the model has no CNN weights (needed by n-cnn)");
    auto cnn = PyramidCnn::create(*model.cnn);
    if (!cnn) return makeError("model: " + cnn.error().message);
    defaults = model.cnn->output_weights;
    extractor = std::make_unique<PyramidCnn>(std::move(*cnn));
  } else if (model.rbf) {
    if (model.rbf->window_rows != config.rbf.window_rows || model.rbf->window_cols != config.rbf.window_cols) {
      return makeError("n.rbf.window_rows/window_cols: differ from the model's RBF window");
    }
    auto rbf = RbfFeatures::create(model.rbf->window_rows, model.rbf->window_cols, model.rbf->centres, model.rbf->betas);
    if (!rbf) return makeError("model: " + rbf.error().message);
    defaults = model.rbf->default_weights;
    extractor = std::make_unique<RbfFeatures>(std::move(*rbf));
  } else {
    defaults = Eigen::VectorXf::Zero(config.rbf.centre_count + 1);
  }
  const int rows = extractor ? extractor->windowRows() : config.rbf.window_rows;
  const int row0 = config.pyramid.footline_row - (rows - 1) / 2;
  if (row0 < 0 || row0 + rows > config.pyramid.band_rows) {
    return makeError("n.pyramid.footline_row: a " + std::to_string(rows) + "-row window around it leaves the band");
  }
  const bool trained = extractor != nullptr;
  auto learner = std::unique_ptr<PyramidLearner>(new PyramidLearner(config, std::move(extractor), defaults, trained));
  learner->extractor_from_model_ = trained;
  return learner;
}

PyramidLearner::PyramidLearner(const PyramidLearnerConfig& config, std::unique_ptr<WindowFeatureExtractor> extractor,
                               Eigen::VectorXf default_weights, bool defaults_trained)
    : config_(config),
      kind_(config.features),
      extractor_(std::move(extractor)),
      default_weights_(std::move(default_weights)),
      defaults_trained_(defaults_trained),
      rng_(config.seed) {
  if (extractor_) ensureClassifier(extractor_->dim());
  ready_ = defaults_trained_;
}

void PyramidLearner::ensureClassifier(int dim) {
  if (default_weights_.size() != dim + 1) default_weights_ = Eigen::VectorXf::Zero(dim + 1);
  classifier_ = std::make_unique<OnlineLogistic>(default_weights_);
  buffers_ = std::make_unique<BalancedRingBuffers>(dim, config_.buffer_capacity);
  memory_ = std::make_unique<ViewMemory>(dim, config_.max_stored_views, extractor_->minValue(), extractor_->maxValue());
  scratch_.resize(static_cast<std::size_t>(dim));
}

void PyramidLearner::reset() {
  if (!extractor_from_model_) {
    extractor_.reset();
    rbf_patch_count_ = 0;
    classifier_.reset();
    buffers_.reset();
    memory_.reset();
  } else {
    classifier_->reset();
    buffers_->clear();
    memory_->clear();
  }
  rng_.seed(config_.seed);
  frame_counter_ = 0;
  ready_ = defaults_trained_;
  state_ = FrameState{};
}

WindowLayout PyramidLearner::layout() const {
  WindowLayout l;
  l.cols = extractor_ ? extractor_->windowCols() : config_.rbf.window_cols;
  l.rows = extractor_ ? extractor_->windowRows() : config_.rbf.window_rows;
  l.stride = config_.window_stride_px;
  return l;
}

PyramidLearner::FrameState& PyramidLearner::prepare(const AppearanceFrame& frame) {
  FrameKey key;
  key.data = frame.image_bgr.data;
  key.rows = frame.image_bgr.rows;
  key.cols = frame.image_bgr.cols;
  key.values[0] = frame.stamp_s;
  std::copy(frame.T_odom_camera.matrix().data(), frame.T_odom_camera.matrix().data() + 16, key.values.begin() + 1);
  std::copy(frame.ground.normal.data(), frame.ground.normal.data() + 3, key.values.begin() + 17);
  key.values[20] = frame.ground.offset_m;
  key.values[21] = frame.ground.valid ? 1.0 : 0.0;
  if (state_.prepared && state_.key.same(key)) return state_;
  state_.key = key;
  state_.prepared = true;
  state_.valid = false;
  state_.has_features = false;
  state_.input_rows = frame.image_bgr.rows;
  state_.input_cols = frame.image_bgr.cols;

  const cv::Mat& image = frame.image_bgr;
  const PinholeCamera& cam = frame.camera;
  if (image.empty() || image.type() != CV_8UC3 || cam.width != image.cols || cam.height != image.rows) {
    ++stats_.frames_skipped_bad_image;
    return state_;
  }
  const auto t0 = Clock::now();
  // Working resolution (the speed target is set at 320x240).
  PinholeCamera work = cam;
  cv::Mat work_image = image;
  if (image.cols > config_.max_image_width) {
    const int w = config_.max_image_width;
    const int h = std::max(1, static_cast<int>(std::lround(image.rows * static_cast<double>(w) / image.cols)));
    const double sx = static_cast<double>(w) / image.cols;
    const double sy = static_cast<double>(h) / image.rows;
    work.fx = cam.fx * sx;
    work.fy = cam.fy * sy;
    work.cx = (cam.cx + 0.5) * sx - 0.5;
    work.cy = (cam.cy + 0.5) * sy - 0.5;
    work.width = w;
    work.height = h;
    cv::resize(image, work_image, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  }
  state_.scale = static_cast<double>(work.width) / image.cols;
  auto geometry = PyramidGeometry::create(work, frame.ground);
  if (!geometry) {
    ++stats_.frames_skipped_no_plane;
    return state_;
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(work_image, mean, stddev);
  if (std::max({stddev[0], stddev[1], stddev[2]}) < config_.min_image_stddev) {
    ++stats_.frames_skipped_one_colour;
    return state_;
  }
  state_.geometry = *geometry;
  if (Status s = builder_.build(work_image, *state_.geometry, config_.pyramid, layout(), state_.pyramid); !s) {
    ++stats_.frames_skipped_bad_image;
    return state_;
  }
  if (state_.pyramid.valid_windows == 0) {
    ++stats_.frames_skipped_no_plane;  // no footline inside the image: the plane cannot be this camera's
    return state_;
  }
  state_.valid = true;
  stats_.ms_pyramid = msSince(t0);
  stats_.bands = static_cast<int>(state_.pyramid.bands.size());
  stats_.windows = static_cast<int>(state_.pyramid.windows.size());

  const auto t1 = Clock::now();
  if (!extractor_) collectRbfPatches(state_);
  if (extractor_) computeFeatures(state_);
  stats_.ms_features = msSince(t1);
  return state_;
}

void PyramidLearner::collectRbfPatches(const FrameState& st) {
  // N: the RBF centres are trained in advance with K-means; without a model
  // they are learned once from the first frames' windows.
  const RbfConfig& rc = config_.rbf;
  const int dim = rc.window_rows * rc.window_cols * 3;
  const Eigen::Index cap = rc.max_training_patches;
  if (rbf_patches_.rows() != cap || rbf_patches_.cols() != dim) rbf_patches_.resize(cap, dim);
  const Pyramid& p = st.pyramid;
  for (const PyramidWindow& w : p.windows) {
    if (!w.valid) continue;
    Eigen::Index slot = rbf_patch_count_;
    if (slot >= cap) {
      // Reservoir sampling keeps the collection uniform over all frames seen.
      slot = std::uniform_int_distribution<Eigen::Index>(0, rbf_patch_count_)(rng_);
      if (slot >= cap) {
        ++rbf_patch_count_;
        continue;
      }
    }
    copyWindow(p.images[static_cast<std::size_t>(w.band)], p.row0, w.col0, rc.window_rows, rc.window_cols,
               rbf_patches_.row(slot).data());
    ++rbf_patch_count_;
  }
  if (rbf_patch_count_ < config_.rbf_init_min_patches) return;
  const FeatureMatrix patches = rbf_patches_.topRows(std::min(rbf_patch_count_, cap));
  auto rbf = RbfFeatures::train(patches, rc);
  rbf_patches_.resize(0, 0);
  rbf_patch_count_ = 0;
  if (!rbf) return;  // only from degenerate input (validated config): collect afresh from later frames
  extractor_ = std::make_unique<RbfFeatures>(std::move(*rbf));
  ensureClassifier(extractor_->dim());
}

void PyramidLearner::computeFeatures(FrameState& st) {
  const Pyramid& p = st.pyramid;
  st.features.resize(static_cast<Eigen::Index>(p.windows.size()), extractor_->dim());
  std::vector<int> col0;
  for (std::size_t b = 0; b < p.bands.size(); ++b) {
    const int begin = p.band_window_begin[b];
    const int end = p.band_window_begin[b + 1];
    if (end == begin) continue;
    col0.clear();
    for (int i = begin; i < end; ++i) col0.push_back(p.windows[static_cast<std::size_t>(i)].col0);
    extractor_->computeBand(p.images[b], p.row0, col0.data(), end - begin, st.features, begin);
  }
  st.has_features = true;
}

void PyramidLearner::learn(const AppearanceFrame& frame) {
  FrameState& st = prepare(frame);
  if (!st.valid) return;
  ++stats_.frames_learned;
  const std::uint32_t frame_id = ++frame_counter_;
  if (!st.has_features) return;

  const auto t_label = Clock::now();
  const cv::Size input_size(st.input_cols, st.input_rows);
  const bool has_labels = !frame.label_cost.empty() && frame.label_cost.type() == CV_8UC1 &&
                          frame.label_cost.size() == input_size;
  const bool has_points = !frame.points_camera.empty() && frame.points_camera.type() == CV_32FC3 &&
                          frame.points_camera.size() == input_size;
  if ((!frame.label_cost.empty() && !has_labels) || (!frame.points_camera.empty() && !has_points)) {
    ++stats_.frames_bad_supervision;
  }
  integrateSupervision(frame, st, has_labels, has_points);
  const WindowLabels labels = labelWindows(st, has_labels);
  stats_.labelled_windows += static_cast<std::uint64_t>(labels.count);
  stats_.ms_label = msSince(t_label);

  const auto t_prop = Clock::now();
  pushAndPropagateLabels(frame, st, labels);
  storeUnlabelledViews(frame, st, labels, frame_id);
  stats_.ms_propagate = msSince(t_prop);

  const auto t_train = Clock::now();
  train();
  stats_.ms_train = msSince(t_train);
  stats_.buffer_traversable = buffers_->size(false);
  stats_.buffer_obstacle = buffers_->size(true);
  stats_.stored_views = memory_->size();
  stats_.dropped_views = memory_->dropped();
}

void PyramidLearner::integrateSupervision(const AppearanceFrame& frame, const FrameState& st, bool has_labels,
                                          bool has_points) {
  // Supervision is counted at the working resolution: masks are area-averaged
  // down (so sparse labels, as from a lidar, keep their weight) and summed
  // over each window's footprint with integral images.
  const cv::Size input_size(st.input_cols, st.input_rows);
  const cv::Size work_size(st.geometry->camera().width, st.geometry->camera().height);
  const auto toWork = [&work_size, &input_size](const cv::Mat& in, cv::Mat& out) {
    if (work_size == input_size) {
      in.copyTo(out);
    } else {
      cv::resize(in, out, work_size, 0, 0, cv::INTER_AREA);
    }
  };
  // Members, not locals: per-frame megabyte allocations page-fault every frame.
  cv::Mat& labelled_int = scratch_mats_[0];
  cv::Mat& obstacle_int = scratch_mats_[1];
  cv::Mat& depth_int = scratch_mats_[2];
  cv::Mat& depth_count_int = scratch_mats_[3];
  cv::Mat& mask = scratch_mats_[4];
  cv::Mat& full = scratch_mats_[5];
  cv::Mat& full2 = scratch_mats_[6];
  cv::Mat& tmp = scratch_mats_[7];
  depth_int.release();
  if (has_labels) {
    cv::compare(frame.label_cost, 0, mask, cv::CMP_GT);
    mask.convertTo(full, CV_32F, 1.0 / 255.0);
    toWork(full, tmp);
    cv::integral(tmp, labelled_int, CV_64F);
    cv::compare(frame.label_cost, kTraversableBelow, mask, cv::CMP_GE);
    mask.convertTo(full, CV_32F, 1.0 / 255.0);
    toWork(full, tmp);
    cv::integral(tmp, obstacle_int, CV_64F);
  }
  if (has_labels && has_points) {
    full.create(input_size, CV_32F);   // depth where measured, else 0
    full2.create(input_size, CV_32F);  // 1 where measured
    for (int r = 0; r < input_size.height; ++r) {
      const cv::Vec3f* q = frame.points_camera.ptr<cv::Vec3f>(r);
      float* zr = full.ptr<float>(r);
      float* vr = full2.ptr<float>(r);
      for (int c = 0; c < input_size.width; ++c) {
        const bool ok = std::isfinite(q[c][0]) && std::isfinite(q[c][1]) && std::isfinite(q[c][2]) && q[c][2] > 0.0f;
        zr[c] = ok ? q[c][2] : 0.0f;
        vr[c] = ok ? 1.0f : 0.0f;
      }
    }
    toWork(full, tmp);
    cv::integral(tmp, depth_int, CV_64F);
    toWork(full2, tmp);
    cv::integral(tmp, depth_count_int, CV_64F);
  }
}

PyramidLearner::WindowLabels PyramidLearner::labelWindows(const FrameState& st, bool has_labels) const {
  const Pyramid& p = st.pyramid;
  WindowLabels labels;
  labels.label.assign(p.windows.size(), -1);
  labels.occluded.assign(p.windows.size(), 0);
  if (!has_labels) return labels;
  const cv::Mat& labelled_int = scratch_mats_[0];
  const cv::Mat& obstacle_int = scratch_mats_[1];
  const cv::Mat& depth_int = scratch_mats_[2];
  const cv::Mat& depth_count_int = scratch_mats_[3];
  const PyramidGeometry& g = *st.geometry;
  const cv::Size input_size(st.input_cols, st.input_rows);
  const cv::Size work_size(g.camera().width, g.camera().height);
  // Input pixels per working pixel.
  const double pixel_area = static_cast<double>(input_size.area()) / static_cast<double>(work_size.area());
  const double half_step = std::sqrt(config_.pyramid.scale_ratio);
  const int max_x = work_size.width - 1;
  const int max_y = work_size.height - 1;
  for (std::size_t i = 0; i < p.windows.size(); ++i) {
    const PyramidWindow& w = p.windows[i];
    if (!w.valid) continue;
    const BandGeometry& band = p.bands[static_cast<std::size_t>(w.band)];
    // Footprint: the image area nearest this window's footline point.
    const double hw = 0.5 * config_.window_stride_px / band.scale;
    const double dv_far = g.footlineLevelledRow(band.distance_m * half_step) - band.footline_v_levelled;
    const double dv_near = g.footlineLevelledRow(band.distance_m / half_step) - band.footline_v_levelled;
    const int x0 = std::clamp(static_cast<int>(std::lround(w.pixel.x() - hw)), 0, max_x);
    const int x1 = std::clamp(static_cast<int>(std::lround(w.pixel.x() + hw)), x0, max_x);
    const int y0 = std::clamp(static_cast<int>(std::lround(w.pixel.y() + dv_far)), 0, max_y);
    const int y1 = std::clamp(static_cast<int>(std::lround(w.pixel.y() + dv_near)), y0, max_y);
    const double area = static_cast<double>(x1 - x0 + 1) * (y1 - y0 + 1);
    const double n_lab = rectSum<double>(labelled_int, x0, y0, x1, y1);
    if (n_lab * pixel_area < config_.min_label_pixels || n_lab < config_.min_label_fraction * area) continue;
    const double n_obs = rectSum<double>(obstacle_int, x0, y0, x1, y1);
    labels.label[i] = n_obs >= config_.obstacle_fraction * n_lab ? 1 : 0;
    ++labels.count;
    if (!depth_int.empty()) {
      const double n_z = rectSum<double>(depth_count_int, x0, y0, x1, y1);
      if (n_z > 1e-9) {
        const double mean_z = rectSum<double>(depth_int, x0, y0, x1, y1) / n_z;
        labels.occluded[i] = mean_z < config_.occlusion_depth_ratio * band.depth_m ? 1 : 0;
      }
    }
  }
  return labels;
}

void PyramidLearner::pushAndPropagateLabels(const AppearanceFrame& frame, const FrameState& st,
                                            const WindowLabels& labels) {
  const Pyramid& p = st.pyramid;
  const Eigen::Isometry3f T = frame.T_odom_camera.cast<float>();
  const auto radius = static_cast<float>(config_.propagation_radius_m);
  for (std::size_t i = 0; i < p.windows.size(); ++i) {
    const std::int8_t label = labels.label[i];
    if (label < 0) continue;
    const bool obstacle = label == 1;
    buffers_->push(obstacle, st.features.row(static_cast<Eigen::Index>(i)).data());
    if (!config_.propagate_labels || labels.occluded[i]) continue;
    const Eigen::Vector2f xy = (T * p.windows[i].ground_camera).head<2>();
    if (!xy.allFinite()) continue;
    // N §IV-C step 3: every earlier view of this place gets the stereo label.
    memory_->query(xy, radius, [&](std::uint32_t slot, StoredView& view) {
      if (view.label == label) return;
      view.label = label;
      memory_->features(slot, scratch_.data());
      buffers_->push(obstacle, scratch_.data());
      ++stats_.propagated_samples;
    });
  }
}

void PyramidLearner::storeUnlabelledViews(const AppearanceFrame& frame, const FrameState& st,
                                          const WindowLabels& labels, std::uint32_t frame_id) {
  // N §IV-A step 1: this frame's unlabelled views go into the quad-tree, at
  // most one per place (half the query radius) and pyramid scale, so a place
  // keeps a view from each distance it was seen at.
  const Pyramid& p = st.pyramid;
  const Eigen::Isometry3f T = frame.T_odom_camera.cast<float>();
  const auto radius = static_cast<float>(config_.propagation_radius_m);
  const float same_scale = static_cast<float>(std::log(config_.pyramid.scale_ratio) * 0.5);
  for (std::size_t i = 0; i < p.windows.size(); ++i) {
    const PyramidWindow& w = p.windows[i];
    if (!w.valid || labels.label[i] >= 0) continue;
    const Eigen::Vector2f xy = (T * w.ground_camera).head<2>();
    if (!xy.allFinite()) continue;
    const auto range = static_cast<float>(p.bands[static_cast<std::size_t>(w.band)].distance_m);
    bool seen = false;
    memory_->query(xy, 0.5f * radius, [&](std::uint32_t, StoredView& view) {
      seen = seen || std::abs(std::log(view.range_m / range)) < same_scale;
    });
    if (!seen) memory_->add(xy, range, frame_id, st.features.row(static_cast<Eigen::Index>(i)).data());
  }
}

void PyramidLearner::train() {
  if (buffers_->size(false) < config_.min_samples_per_class || buffers_->size(true) < config_.min_samples_per_class) {
    return;
  }
  std::vector<BalancedRingBuffers::Ref> order;
  const auto lr = static_cast<float>(defaults_trained_ ? config_.learning_rate : config_.untrained_learning_rate);
  const auto decay = static_cast<float>(defaults_trained_ ? config_.weight_decay : config_.untrained_weight_decay);
  double loss = 0.0;
  std::size_t steps = 0;
  for (int e = 0; e < config_.epochs_per_frame; ++e) {
    buffers_->epochOrder(rng_, config_.max_sgd_steps_per_frame, order);
    for (const auto& ref : order) {
      loss += classifier_->sgdStep(buffers_->sample(ref.obstacle, ref.index), ref.obstacle, lr, decay);
    }
    steps += order.size();
  }
  if (steps == 0) return;
  stats_.sgd_steps += steps;
  stats_.last_loss = loss / static_cast<double>(steps);
  ready_ = true;
}

cv::Mat PyramidLearner::predict(const AppearanceFrame& frame) {
  FrameState& st = prepare(frame);
  const cv::Size input_size(std::max(0, frame.image_bgr.cols), std::max(0, frame.image_bgr.rows));
  cv::Mat out = cv::Mat::zeros(input_size, CV_8UC1);
  if (!st.valid || !st.has_features || !ready_) return out;

  const auto t_classify = Clock::now();
  const Pyramid& p = st.pyramid;
  Eigen::VectorXf prob;
  classifier_->predict(st.features, prob);
  std::vector<std::uint8_t> cost(p.windows.size(), kNoPrediction);
  for (std::size_t i = 0; i < p.windows.size(); ++i) {
    if (p.windows[i].valid) cost[i] = costOfProbability(prob[static_cast<Eigen::Index>(i)]);
  }
  stats_.ms_classify = msSince(t_classify);

  const auto t_paint = Clock::now();
  const PyramidGeometry& g = *st.geometry;
  const PinholeCamera& cam = g.camera();
  cv::Mat work = cv::Mat::zeros(cam.height, cam.width, CV_8UC1);
  // Band of each levelled row, tabulated at quarter pixels: -1 none, -2 beyond the farthest band.
  const Eigen::Vector2d c(cam.cx, cam.cy);
  double v_min = std::numeric_limits<double>::infinity(), v_max = -v_min;
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(0, 0), Eigen::Vector2d(cam.width - 1, 0),
                                   Eigen::Vector2d(0, cam.height - 1), Eigen::Vector2d(cam.width - 1, cam.height - 1)}) {
    const double v = g.toLevelled(q).y();
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  constexpr double kLutStep = 0.25;
  const int lut_size = static_cast<int>(std::ceil((v_max - v_min) / kLutStep)) + 2;
  std::vector<int> lut(static_cast<std::size_t>(lut_size), -2);
  const double log_ratio = std::log(config_.pyramid.scale_ratio);
  for (int i = 0; i < lut_size; ++i) {
    double d = 0.0;
    if (!g.distanceAtLevelledRow(v_min + i * kLutStep, d)) continue;
    const long k = std::lround(std::log(d / config_.pyramid.min_distance_m) / log_ratio);
    if (k < 0) {
      lut[static_cast<std::size_t>(i)] = -1;
    } else if (k < config_.pyramid.scale_count) {
      lut[static_cast<std::size_t>(i)] = p.band_of_scale[static_cast<std::size_t>(k)];
    }
  }
  const Eigen::Vector2d& t = g.footlineDirection();
  const Eigen::Vector2d& m = g.downNormal();
  const double stride = config_.window_stride_px;
  const double pad = p.bands.empty() ? 0.0 : p.bands.front().pad_cols;
  for (int r = 0; r < cam.height; ++r) {
    std::uint8_t* row = work.ptr<std::uint8_t>(r);
    for (int col = 0; col < cam.width; ++col) {
      const Eigen::Vector2d d(col - c.x(), r - c.y());
      const double v_l = m.dot(d);
      const int li = static_cast<int>(std::lround((v_l - v_min) / kLutStep));
      const int b = lut[static_cast<std::size_t>(std::clamp(li, 0, lut_size - 1))];
      if (b < 0) continue;
      const BandGeometry& band = p.bands[static_cast<std::size_t>(b)];
      const int begin = p.band_window_begin[static_cast<std::size_t>(b)];
      const int count = p.band_window_begin[static_cast<std::size_t>(b) + 1] - begin;
      if (count == 0) continue;
      const double bx = band.bandColumn(t.dot(d));
      const int j = std::clamp(static_cast<int>(std::lround((bx - pad) / stride)), 0, count - 1);
      row[col] = cost[static_cast<std::size_t>(begin + j)];
    }
  }
  if (config_.extend_upward != PyramidLearnerConfig::ExtendUpward::kNone) {
    // Above the farthest ground in a column stand the objects whose feet are
    // there, or the terrain rises beyond the plane: both continue upwards
    // for at most an object's height.
    for (int col = 0; col < cam.width; ++col) {
      int top = 0;
      while (top < cam.height && work.at<std::uint8_t>(top, col) == kNoPrediction) ++top;
      if (top == cam.height) continue;
      const std::uint8_t v = work.at<std::uint8_t>(top, col);
      if (v < kTraversableBelow && config_.extend_upward == PyramidLearnerConfig::ExtendUpward::kObstacles) continue;
      double d = 0.0;
      if (!g.distanceAtLevelledRow(g.toLevelled(Eigen::Vector2d(col, top)).y(), d)) continue;
      const int rows = static_cast<int>(std::ceil(config_.max_object_height_m * cam.fy / g.depthOfDistance(d)));
      for (int r = std::max(0, top - rows); r < top; ++r) work.at<std::uint8_t>(r, col) = v;
    }
  }
  if (work.size() == input_size) {
    out = work;
  } else {
    cv::resize(work, out, input_size, 0, 0, cv::INTER_NEAREST);
  }
  stats_.ms_paint = msSince(t_paint);
  return out;
}

Result<std::unique_ptr<AppearanceLearner>> makePyramidLearner(std::string_view name, PyramidLearnerConfig config) {
  if (name == "n-rbf") {
    config.features = PyramidFeatureKind::kRbf;
  } else if (name == "n-cnn") {
    config.features = PyramidFeatureKind::kCnn;
  } else {
    return makeError("learner: '" + std::string(name) + "' is not an N learner (n-rbf, n-cnn)");
  }
  auto learner = PyramidLearner::create(config);
  if (!learner) return learner.error();
  return std::unique_ptr<AppearanceLearner>(std::move(*learner));
}

}  // namespace farsight::appearance::pyramid

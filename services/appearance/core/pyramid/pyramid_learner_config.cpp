// YAML keys of PyramidLearnerConfig (the "n" section of the appearance
// service's config): the field names, with pyramid.* and rbf.* as sub-sections.
#include "common/config/config_reader.hpp"
#include "services/appearance/core/pyramid/pyramid_learner.hpp"

namespace farsight::appearance::pyramid {

void readPyramidLearnerConfig(const config::ConfigReader& r, PyramidLearnerConfig& c) {
  if (r.has("features")) {
    std::string kind = c.features == PyramidFeatureKind::kCnn ? "cnn" : "rbf";
    r.read("features", kind);
    if (kind == "cnn") {
      c.features = PyramidFeatureKind::kCnn;
    } else if (kind == "rbf") {
      c.features = PyramidFeatureKind::kRbf;
    } else {
      r.fail("features", "must be rbf or cnn, got '" + kind + "'");
    }
  }
  const config::ConfigReader p = r.section("pyramid");
  p.read("min_distance_m", c.pyramid.min_distance_m);
  p.read("scale_count", c.pyramid.scale_count);
  p.read("scale_ratio", c.pyramid.scale_ratio);
  p.read("band_rows", c.pyramid.band_rows);
  p.read("band_height_m", c.pyramid.band_height_m);
  p.read("footline_row", c.pyramid.footline_row);
  p.read("detail_distance_m", c.pyramid.detail_distance_m);
  p.read("ground_mean_target", c.pyramid.ground_mean_target);
  const config::ConfigReader b = r.section("rbf");
  b.read("centre_count", c.rbf.centre_count);
  b.read("window_cols", c.rbf.window_cols);
  b.read("window_rows", c.rbf.window_rows);
  b.read("kmeans_iterations", c.rbf.kmeans_iterations);
  b.read("max_training_patches", c.rbf.max_training_patches);
  b.read("seed", c.rbf.seed);
  r.read("window_stride_px", c.window_stride_px);
  r.read("max_image_width", c.max_image_width);
  r.read("model_path", c.model_path);
  r.read("rbf_init_min_patches", c.rbf_init_min_patches);
  r.read("min_label_fraction", c.min_label_fraction);
  r.read("min_label_pixels", c.min_label_pixels);
  r.read("obstacle_fraction", c.obstacle_fraction);
  r.read("propagate_labels", c.propagate_labels);
  r.read("propagation_radius_m", c.propagation_radius_m);
  r.read("max_stored_views", c.max_stored_views);
  r.read("occlusion_depth_ratio", c.occlusion_depth_ratio);
  r.read("buffer_capacity", c.buffer_capacity);
  r.read("min_samples_per_class", c.min_samples_per_class);
  r.read("learning_rate", c.learning_rate);
  r.read("untrained_learning_rate", c.untrained_learning_rate);
  r.read("weight_decay", c.weight_decay);
  r.read("untrained_weight_decay", c.untrained_weight_decay);
  r.read("epochs_per_frame", c.epochs_per_frame);
  r.read("max_sgd_steps_per_frame", c.max_sgd_steps_per_frame);
  if (r.has("extend_upward")) {
    std::string mode = "obstacles";
    r.read("extend_upward", mode);
    if (mode == "none") {
      c.extend_upward = PyramidLearnerConfig::ExtendUpward::kNone;
    } else if (mode == "obstacles") {
      c.extend_upward = PyramidLearnerConfig::ExtendUpward::kObstacles;
    } else if (mode == "all") {
      c.extend_upward = PyramidLearnerConfig::ExtendUpward::kAll;
    } else {
      r.fail("extend_upward", "must be none, obstacles or all, got '" + mode + "'");
    }
  }
  r.read("max_object_height_m", c.max_object_height_m);
  r.read("min_image_stddev", c.min_image_stddev);
  r.read("seed", c.seed);
  if (Status s = c.validate(); !s) {
    // validate() names "n.<field>: ..."; record it against this section.
    const std::string& msg = s.error().message;
    const auto colon = msg.find(':');
    std::string key = colon == std::string::npos ? msg : msg.substr(0, colon);
    if (key.rfind("n.", 0) == 0) key = key.substr(2);
    r.fail(key, colon == std::string::npos ? msg : msg.substr(colon + 2));
  }
}

}  // namespace farsight::appearance::pyramid

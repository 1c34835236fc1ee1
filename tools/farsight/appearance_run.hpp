#pragma once
// What `farsight predict appearance` and `farsight eval appearance` share:
// the service's pipeline built from a service YAML, the stand-in for
// farsight-geometry on frames that come without it, and frames from depth
// files. Both commands run each frame through AppearancePipeline, the code
// farsight-appearance runs (services/appearance/core/appearance_pipeline.hpp).

#include <memory>
#include <string>
#include <vector>

#include "common/config/config_reader.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/appearance_pipeline.hpp"
#include "services/appearance/core/learner_factory.hpp"
#include "tools/offline/near_range_geometry.hpp"

namespace farsight::cli {

// The pipeline's keys of a farsight-appearance YAML (the service's own
// `heads` and `max_pending_frames` are accepted and ignored), with
// near_range_m the command's when it is > 0. Errors: fail().
appearance::AppearancePipelineConfig readPipelineConfig(const config::ConfigReader& config, double near_range_m);

// The `near-geometry:` section (NearRangeGeometryConfig: near_range_m,
// min_points_per_cell, model_path, reference_focal_px, geometry: {GeometryConfig keys}).
offline::NearRangeGeometryConfig readNearGeometryConfig(const config::ConfigReader& config, double near_range_m);
offline::NearRangeGeometry makeNearGeometry(const offline::NearRangeGeometryConfig& config);

// A learner label is NAME or NAME@VARIANT: the learner NAME configured from
// the section named by the whole label, so one run can compare settings
// (--learner j-mog j-mog@wide --set j-mog@wide.regularisation=1e-4). Each
// gets its own pipeline with `pipeline`'s other keys.
struct NamedPipeline {
  std::string label;
  appearance::AppearancePipeline pipeline;
};

// context: how far the N learners' stereo labels reach and whether they
// learn the frame's own labels instead. skip_unavailable: a learner that
// cannot be built (e.g. n-cnn without its model file) is reported
// (learner=... skipped="...") and left out instead of stopping the run.
// Checks the config for unknown keys (ConfigReader::finish) last.
std::vector<NamedPipeline> makePipelines(const std::vector<std::string>& labels, const config::ConfigReader& config,
                                         const appearance::AppearancePipelineConfig& pipeline,
                                         const appearance::LearnerContext& context, bool skip_unavailable = false);

// Whether the learner (or a member of a combination) is an H learner, which
// learns from the near range's cells (features and geometric cost).
bool learnsFromCells(const appearance::AppearanceLearner& learner);

// One file-based frame: image + depth + calibration (a per-frame file if the
// sequence has one), the ground plane fitted from the depth within
// near_range_m when the calibration has none. No labels yet.
appearance::AppearanceFrame loadDepthFrame(const std::string& image, const std::string& depth, const std::string& calib_path,
                                           double stamp_s, double near_range_m);

// The near-range height rule's labels (what the N learners teach themselves
// from stereo) as the frame's label_cost.
void labelByHeight(appearance::AppearanceFrame& frame, double near_range_m);

// ORFD names frames by their millisecond timestamp; 0 for other names.
double stampOf(const std::string& stem);

// Sequence folders under `dataset`: itself if it holds frames, else every
// sub-folder that does (ORFD: y0613_1242/), by name. Errors: fail().
std::vector<std::string> sequenceDirs(const std::string& dataset);

}  // namespace farsight::cli

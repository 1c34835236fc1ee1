#pragma once
// Building an AppearanceLearner by its stable name from its YAML section
// (STYLE.md §2): "h", "h-direct", "j-kmeans", "j-mog", "n-rbf", "n-cnn"
// (the last two from farsight::appearance_pyramid). Not thread safe
// (reads the ConfigReader).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/kmeans_learner.hpp"
#include "services/appearance/core/mog_learner.hpp"

namespace farsight::appearance {

// The service's default learner (why: docs/decisions.md, "The default is h+n-cnn, combined by min"): H's
// colour-predicted geometry and N's pyramid with the offline-trained
// convolutional features (taught by stereo labels, as every N learner by
// default), combined.
inline constexpr std::string_view kDefaultAppearanceLearner = "h+n-cnn";

// The single learners makeAppearanceLearner accepts, in report order, and
// last the default combination.
std::vector<std::string> appearanceLearnerNames();

// What the caller knows that a learner's section does not say.
struct LearnerContext {
  // How far the caller trusts its stereo (or the depth that plays it) for
  // labels [m]: the N learners' stereo labels end here unless their
  // section's stereo_labels.near_range_m says otherwise.
  double near_range_m = 12.0;
  // The N learners learn the frame's own labels (label_cost) unless their
  // section's `supervision` says otherwise: for a caller whose frames carry
  // the labels it wants taught (eval --labels geometry | truth).
  bool frame_labels = false;
};

// `section` holds the learner's own keys (those of its Config; absent keys
// keep their defaults), e.g. the `j-kmeans:` mapping of a service file.
// Names joined by '+' ("h+n-rbf") make a CombinedLearner: each member is
// built from the sub-section of its name (`h+n-rbf: {combine: min, h: {...},
// n-rbf: {...}}`), `combine` is min (default), mean or refine (with
// refine_radius_fraction; combined_learner.hpp). A section with
// `superpixels: {enabled: true}` smooths that learner's costs over the
// image's superpixels (superpixel_smoothing.hpp; a combination's section
// smooths the combined costs, a member's that member's).
// Errors: an unknown name (the message lists the known ones), a member named
// twice or empty, or a value that
// fails validation (named by its key). Type errors and unknown keys are
// recorded in the reader: call ConfigReader::finish() after building.
Result<std::unique_ptr<AppearanceLearner>> makeAppearanceLearner(std::string_view name,
                                                                 const config::ConfigReader& section = {},
                                                                 const LearnerContext& context = {});

// The config readers behind the factory (defaults overwritten by the keys present).
KMeansLearnerConfig readKMeansLearnerConfig(const config::ConfigReader& section);
MogLearnerConfig readMogLearnerConfig(const config::ConfigReader& section);

}  // namespace farsight::appearance

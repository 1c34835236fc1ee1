#include "services/appearance/core/learner_factory.hpp"

#include <cstdint>
#include <memory>

#include "common/learn/model_io.hpp"
#include "services/appearance/core/combined_learner.hpp"
#include "services/appearance/core/histogram_learner.hpp"
#include "services/appearance/core/label_certainty.hpp"
#include "services/appearance/core/superpixel_smoothing.hpp"
#include "services/geometry/core/cell_classifier.hpp"

#include "services/appearance/core/pyramid/pyramid_learner.hpp"

namespace farsight::appearance {

namespace {

void readChroma(const config::ConfigReader& section, ChromaOptions& c) {
  const config::ConfigReader s = section.section("chroma");
  s.read("blur_radius_px", c.blur_radius_px);
  s.read("min_intensity_sum", c.min_intensity_sum);
}

using Maker = Result<std::unique_ptr<AppearanceLearner>> (*)(const config::ConfigReader&, const LearnerContext&);

template <typename Learner>
Result<std::unique_ptr<AppearanceLearner>> upcast(Result<std::unique_ptr<Learner>> made) {
  if (!made) return made.error();
  return std::unique_ptr<AppearanceLearner>(std::move(*made));
}

Result<std::unique_ptr<AppearanceLearner>> makeKMeans(const config::ConfigReader& section, const LearnerContext&) {
  return upcast(KMeansLearner::create(readKMeansLearnerConfig(section)));
}

Result<std::unique_ptr<AppearanceLearner>> makeMog(const config::ConfigReader& section, const LearnerContext&) {
  return upcast(MogLearner::create(readMogLearnerConfig(section)));
}

HistogramLearnerConfig readHistogramConfig(const config::ConfigReader& s) {
  HistogramLearnerConfig c;
  s.read("chroma_bins", c.chroma_bins);
  s.read("intensity_bins", c.intensity_bins);
  s.read("min_samples", c.min_samples);
  s.read("min_rate", c.min_rate);
  s.read("max_updates_per_frame", c.max_updates_per_frame);
  s.read("model_path", c.model_path);
  return c;
}

template <HistogramLearner::Mode kMode>
Result<std::unique_ptr<AppearanceLearner>> makeHistogram(const config::ConfigReader& section, const LearnerContext&) {
  const HistogramLearnerConfig c = readHistogramConfig(section);
  std::shared_ptr<const learn::MlpModel> model;
  if (kMode == HistogramLearner::Mode::kPredictedGeometry) {
    auto loaded = learn::loadMlpModel(c.model_path.empty() ? geometry::defaultGeometryModelPath() : c.model_path);
    if (!loaded) return makeError("h.model_path: " + loaded.error().message);
    model = std::make_shared<const learn::MlpModel>(std::move(*loaded));
  }
  return upcast(HistogramLearner::create(c, kMode, std::move(model)));
}

// The name decides the window features, whatever the section's `features` says.
// Supervision (`supervision:`): `stereo` (the default unless the caller asks
// for frame_labels; N's own: N §III), the
// height rule on the frame's points (StereoLabelsLearner; settings in
// `stereo_labels:`, whose near_range_m is the caller's unless it is set), or
// `cells`, the frame's label_cost (the geometry classifier's cells in the
// live service, which end at its grid's 5.5 m). Either way the N learners
// learn from certain labels only (label_certainty.hpp), unless the section's
// label_certainty.disparity_sigma_px is 0.
template <pyramid::PyramidFeatureKind kKind>
Result<std::unique_ptr<AppearanceLearner>> makePyramid(const config::ConfigReader& section, const LearnerContext& context) {
  pyramid::PyramidLearnerConfig c;
  pyramid::readPyramidLearnerConfig(section, c);
  c.features = kKind;
  LabelCertaintyConfig certainty;
  certainty.read(section.section("label_certainty"));
  if (Status s = certainty.validate(); !s) return makeError("label_certainty." + s.error().message);
  bool stereo_supervision = !context.frame_labels;
  section.readChoice("supervision", stereo_supervision, {{"cells", false}, {"stereo", true}});
  NearRangeLabelerConfig stereo_labels;
  stereo_labels.near_range_m = context.near_range_m;
  stereo_labels.read(section.section("stereo_labels"));
  auto labeler = NearRangeLabeler::create(stereo_labels);
  if (!labeler) return makeError("stereo_" + labeler.error().message);

  auto learner = upcast(pyramid::PyramidLearner::create(c));
  if (!learner) return learner;
  if (certainty.disparity_sigma_px > 0.0) {
    learner = std::unique_ptr<AppearanceLearner>(std::make_unique<CertainLabelsLearner>(std::move(*learner), certainty));
  }
  if (stereo_supervision) {
    learner = std::unique_ptr<AppearanceLearner>(std::make_unique<StereoLabelsLearner>(std::move(*learner), *labeler));
  }
  return learner;
}

struct Entry {
  std::string_view name;
  Maker make;
};

// One line per learner; the pyramid learners join when the build has them.
const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries{
      {"h", &makeHistogram<HistogramLearner::Mode::kPredictedGeometry>},
      {"h-direct", &makeHistogram<HistogramLearner::Mode::kDirectCost>},
      {"j-kmeans", &makeKMeans},
      {"j-mog", &makeMog},
      {"n-rbf", &makePyramid<pyramid::PyramidFeatureKind::kRbf>},
      {"n-cnn", &makePyramid<pyramid::PyramidFeatureKind::kCnn>},
  };
  return entries;
}

}  // namespace

KMeansLearnerConfig readKMeansLearnerConfig(const config::ConfigReader& s) {
  KMeansLearnerConfig c;
  s.read("clusters", c.clusters);
  s.read("sigma_candidates", c.sigma_candidates);
  s.read("traversable_share", c.traversable_share);
  s.read("share_from_labels", c.share_from_labels);
  s.read("max_samples_per_frame", c.max_samples_per_frame);
  s.read("buffer_samples", c.buffer_samples);
  s.read("min_samples", c.min_samples);
  s.read("min_spread", c.min_spread);
  s.read("iterations", c.iterations);
  readChroma(s, c.chroma);
  s.read("seed", c.seed);
  return c;
}

MogLearnerConfig readMogLearnerConfig(const config::ConfigReader& s) {
  MogLearnerConfig c;
  s.read("components", c.components);
  s.read("em_iterations", c.em_iterations);
  s.read("regularisation", c.regularisation);
  s.read("traversable_prior", c.traversable_prior);
  s.read("log_ratio_offset", c.log_ratio_offset);
  s.read("llr_scale", c.llr_scale);
  s.read("max_samples_per_frame", c.max_samples_per_frame);
  s.read("buffer_samples_per_class", c.buffer_samples_per_class);
  s.read("min_samples_per_class", c.min_samples_per_class);
  s.read("min_spread", c.min_spread);
  readChroma(s, c.chroma);
  s.read("seed", c.seed);
  return c;
}

std::vector<std::string> appearanceLearnerNames() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.emplace_back(e.name);
  names.emplace_back(kDefaultAppearanceLearner);
  return names;
}

namespace {

Result<std::unique_ptr<AppearanceLearner>> makeUnsmoothed(std::string_view name, const config::ConfigReader& section,
                                                          const LearnerContext& context) {
  if (name.find('+') != std::string_view::npos) {
    // "h+n-rbf": each member from its own sub-section, `combine` the rule.
    CombinedLearner::Rule rule = CombinedLearner::Rule::kMin;
    section.readChoice("combine", rule,
                       {{"min", CombinedLearner::Rule::kMin}, {"mean", CombinedLearner::Rule::kMean}, {"refine", CombinedLearner::Rule::kRefine}});
    double refine_radius_fraction = CombinedLearner::kDefaultRefineRadiusFraction;
    section.read("refine_radius_fraction", refine_radius_fraction);
    if (!CombinedLearner::isValidRefineRadiusFraction(refine_radius_fraction)) {
      return makeError("appearance learner '" + std::string(name) + "': refine_radius_fraction must lie in (0, 0.25]");
    }
    std::vector<std::unique_ptr<AppearanceLearner>> members;
    std::string_view rest = name;
    while (true) {
      const auto plus = rest.find('+');
      const std::string_view member = rest.substr(0, plus);
      if (member.empty()) return makeError("appearance learner '" + std::string(name) + "': an empty member name");
      for (const auto& m : members) {
        if (m->name() == member) return makeError("appearance learner '" + std::string(name) + "': '" + std::string(member) + "' twice");
      }
      auto made = makeAppearanceLearner(member, section.section(std::string(member)), context);
      if (!made) return made.error();
      members.push_back(std::move(*made));
      if (plus == std::string_view::npos) break;
      rest = rest.substr(plus + 1);
    }
    return std::unique_ptr<AppearanceLearner>(std::make_unique<CombinedLearner>(std::move(members), rule, refine_radius_fraction));
  }
  for (const Entry& e : registry()) {
    if (e.name == name) return e.make(section, context);
  }
  std::string known;
  for (const Entry& e : registry()) known += (known.empty() ? "" : ", ") + std::string(e.name);
  return makeError("appearance learner '" + std::string(name) + "': unknown (known: " + known + ")");
}

}  // namespace

Result<std::unique_ptr<AppearanceLearner>> makeAppearanceLearner(std::string_view name, const config::ConfigReader& section,
                                                                 const LearnerContext& context) {
  SuperpixelSmoothingConfig superpixels;
  superpixels.read(section.section("superpixels"));
  if (Status s = superpixels.validate(); !s) return makeError("superpixels." + s.error().message);
  auto learner = makeUnsmoothed(name, section, context);
  if (!learner || !superpixels.enabled) return learner;
  return std::unique_ptr<AppearanceLearner>(std::make_unique<SuperpixelSmoothedLearner>(std::move(*learner), superpixels));
}

}  // namespace farsight::appearance

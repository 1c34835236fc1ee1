// The geometry classifier's offline tools (H §II.A, §III.B):
//   farsight label --sim ...             labelled cells from simulator runs
//   farsight label --capture/--list/--relabel   hand labelling (tools/offline/hand_labels.hpp)
//   farsight train geometry --data ...   the MLP, by scaled conjugate gradient
//   farsight cv geometry --data ...      4-fold comparison with the baselines (H Fig. 4)
//   farsight saliency geometry ...       Optimal Cell Damage per input (H Table I)
//   farsight eval geometry ...           the MLP vs height variation alone on simulator truth
// Every command ends with key=value lines.

#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <string>
#include <vector>

#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/grid/cell_index.hpp"
#include "common/runtime/clock.hpp"
#include "common/learn/cross_validation.hpp"
#include "common/learn/model_io.hpp"
#include "common/learn/saliency.hpp"
#include "common/learn/train.hpp"
#include "services/geometry/core/lethal_threshold.hpp"
#include "tools/farsight/cli_options.hpp"
#include "tools/farsight/cli_participant.hpp"
#include "tools/farsight/commands.hpp"
#include "tools/farsight/progress_bar.hpp"
#include "services/geometry/dds/geometry_messages.hpp"
#include "tools/offline/hand_labels.hpp"
#include "tools/offline/sim_cell_labeler.hpp"
#include "tools/offline/sim_geometry_eval.hpp"

namespace farsight::cli {
namespace {

// Feature columns a model is trained on: H's eight (the default, as H), J's
// five voxel features, or all thirteen.
Result<learn::LabelledSet> withFeatures(const learn::LabelledSet& set, const std::string& which) {
  std::size_t first = 0, count = set.feature_names.size();
  if (which == "h") {
    count = 8;
  } else if (which == "j") {
    first = 8;
    count = 5;
  } else if (which != "all") {
    return makeError("--features: unknown value '" + which + "' (one of h, j, all)");
  }
  if (set.feature_names.size() < first + count) {
    return makeError("data set has " + std::to_string(set.feature_names.size()) + " features, '" + which +
                     "' needs " + std::to_string(first + count));
  }
  learn::LabelledSet out;
  out.name = set.name;
  out.class_names = set.class_names;
  out.feature_names.assign(set.feature_names.begin() + static_cast<std::ptrdiff_t>(first),
                           set.feature_names.begin() + static_cast<std::ptrdiff_t>(first + count));
  out.samples.reserve(set.samples.size());
  for (const auto& s : set.samples) {
    learn::LabelledSample t = s;
    t.features.assign(s.features.begin() + static_cast<std::ptrdiff_t>(first),
                      s.features.begin() + static_cast<std::ptrdiff_t>(first + count));
    out.samples.push_back(std::move(t));
  }
  return out;
}

// One or more data sets (e.g. simulator cells and hand-labelled ones), joined.
learn::LabelledSet loadSet(const std::string& command, const std::vector<std::string>& paths, const std::string& features) {
  auto set = learn::loadLabelledSet(paths.front());
  if (!set) fail(command + ": " + set.error().message);
  for (std::size_t i = 1; i < paths.size(); ++i) {
    auto more = learn::loadLabelledSet(paths[i]);
    if (!more) fail(command + ": " + more.error().message);
    if (Status s = set->append(*more); !s) fail(command + ": " + paths[i] + ": " + s.error().message);
    set->name += "+" + more->name;
  }
  auto selected = withFeatures(*set, features);
  if (!selected) fail(command + ": " + selected.error().message);
  return std::move(*selected);
}

void printClassCounts(const learn::LabelledSet& set) {
  const auto counts = set.classCounts();
  std::printf("samples=%d\n", set.size());
  for (std::size_t k = 0; k < counts.size(); ++k) {
    std::printf("class_%s=%d\n", set.class_names[k].c_str(), counts[k]);
  }
}

// The cells farsight-geometry publishes, each with the class it gave, its
// place and stamp, until `seconds` pass or `frames` messages arrived.
learn::LabelledSet captureCells(double seconds, int frames, std::optional<int> domain) {
  bus::Participant participant(cliParticipantOptions("farsight/label", domain));
  bus::Reader<msg::CellFeatures> reader(participant, topics::kGeometryCells,
                                        bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 64}});
  learn::LabelledSet set;
  set.name = "capture";
  set.feature_names = geometry::cellFeatureNames();
  for (std::string_view n : learn::kCostClassNames) set.class_names.emplace_back(n);
  int received = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline && (frames <= 0 || received < frames)) {
    reader.take([&](const msg::CellFeatures& m) {
      ++received;
      const double stamp_s = runtime::toSeconds(m.header.stamp);
      const std::string source(bus::view(m.source));
      for (const auto& c : geometry::fromMsg(m)) {
        learn::LabelledSample sample;
        for (int k = 0; k < static_cast<int>(set.feature_names.size()); ++k) {
          sample.features.push_back(geometry::cellFeatureColumn(c.record, k));
        }
        sample.label = static_cast<int>(std::max_element(c.activations.begin(), c.activations.end()) - c.activations.begin());
        sample.source = source;
        const Eigen::Vector2d centre_map = grid::cellCenter(c.record.cell, m.resolution_m);
        sample.origin = learn::SampleOrigin{stamp_s, centre_map.x(), centre_map.y()};
        set.samples.push_back(std::move(sample));
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // A cell with a non-finite feature (rejected by the service's readers too) is dropped here, counted.
  const auto before = set.samples.size();
  std::erase_if(set.samples, [](const learn::LabelledSample& s) {
    return std::any_of(s.features.begin(), s.features.end(), [](double f) { return !std::isfinite(f); });
  });
  std::printf("captured_frames=%d\ncaptured_cells=%zu\nnon_finite_cells=%zu\n", received, set.samples.size(),
              before - set.samples.size());
  return set;
}

void addLabel(CLI::App& app) {
  struct Args {
    bool sim = false;
    std::vector<std::string> scenarios;
    double seconds = 60.0;
    double period = 0.5;
    int max_per_class = 0;
    int width = 320, height = 240;
    std::uint32_t seed = 1;
    std::string out;
    bool capture = false;
    int frames = 0;
    std::optional<int> domain;
    std::string list, relabel, labels;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("label", "Collect labelled geometry cells: from simulator truth, or by hand from the bus");
  auto* sim = cmd->add_flag("--sim", args->sim, "Label cells of simulator runs from the world's ground truth");
  auto* capture = cmd->add_flag("--capture", args->capture,
                                "Record the cells farsight-geometry publishes (with its class, place, stamp) to --out");
  auto* list = cmd->add_option("--list", args->list, "Print a capture as CSV (stamp, place, class, features)")
                   ->check(CLI::ExistingFile);
  auto* relabel = cmd->add_option("--relabel", args->relabel, "Capture to label by the regions of --labels")
                      ->check(CLI::ExistingFile);
  cmd->add_option("--labels", args->labels, "Labels file (YAML regions in map; tools/offline/hand_labels.hpp)")
      ->check(CLI::ExistingFile)
      ->needs(relabel);
  sim->excludes(capture, list, relabel);
  capture->excludes(list, relabel);
  list->excludes(relabel);
  cmd->add_option("--scenario", args->scenarios, "--sim: scenario(s) to drive through (default: all bundled)");
  cmd->add_option("--seconds", args->seconds, "--sim: simulated seconds per scenario; --capture: seconds to listen")
      ->capture_default_str();
  cmd->add_option("--period", args->period, "--sim: seconds between labelled frames")->capture_default_str();
  cmd->add_option("--max-per-class", args->max_per_class, "--sim: keep at most this many cells per class per scenario (0 = all)")
      ->capture_default_str();
  cmd->add_option("--width", args->width, "--sim: image width [px]")->capture_default_str();
  cmd->add_option("--height", args->height, "--sim: image height [px]")->capture_default_str();
  cmd->add_option("--seed", args->seed, "--sim: wandering and subsampling seed")->capture_default_str();
  cmd->add_option("--frames", args->frames, "--capture: stop after this many cell messages (0 = --seconds only)");
  cmd->add_option("-d,--domain", args->domain, "--capture: DDS domain id (default: FARSIGHT_DOMAIN_ID, ROS_DOMAIN_ID, 0)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--out", args->out, "Data set to write (Protobuf)");
  cmd->callback([args] {
    const auto save = [&](const learn::LabelledSet& set) {
      if (args->out.empty()) fail("label: --out is required");
      if (Status s = learn::saveLabelledSet(set, args->out); !s) fail("label: " + s.error().message);
      std::printf("out=%s\n", args->out.c_str());
      printClassCounts(set);
    };
    if (!args->list.empty()) {
      auto captured = learn::loadLabelledSet(args->list);
      if (!captured) fail("label: " + captured.error().message);
      std::fputs(offline::captureCsv(*captured).c_str(), stdout);
      return;
    }
    if (!args->relabel.empty()) {
      if (args->labels.empty()) fail("label: --relabel needs --labels");
      auto captured = learn::loadLabelledSet(args->relabel);
      if (!captured) fail("label: " + captured.error().message);
      auto regions = offline::readLabelRegions(args->labels, captured->class_names);
      if (!regions) fail("label: " + regions.error().message);
      auto labelled = offline::applyHandLabels(*captured, *regions, args->labels);
      if (!labelled) fail("label: " + labelled.error().message);
      save(*labelled);
      return;
    }
    if (args->capture) {
      if (args->out.empty()) fail("label: --out is required");
      save(captureCells(args->seconds, args->frames, args->domain));
      return;
    }
    if (!args->sim) fail("label: one of --sim, --capture, --list, --relabel is required");
    offline::SimLabelConfig config;
    if (!args->scenarios.empty()) config.scenarios = args->scenarios;
    config.seconds_per_scenario = args->seconds;
    config.frame_period_s = args->period;
    config.max_per_class_per_scenario = args->max_per_class;
    config.seed = args->seed;
    config.sim_stereo.sim.cameras.width = args->width;
    config.sim_stereo.sim.cameras.height = args->height;
    if (args->out.empty()) fail("label: --out is required");
    ProgressBar bar("label");
    auto set = offline::collectSimLabels(config, [&](const offline::SimLabelProgress& p) {
      bar.update(p.sim_time_s / p.scenario_seconds, p.scenario + " cells=" + std::to_string(p.cells));
    });
    bar.finish();
    if (!set) fail("label: " + set.error().message);
    save(*set);
  });
}

void addTrain(CLI::App& train) {
  struct Args {
    std::vector<std::string> data;
    std::string out, features = "h";
    learn::TrainConfig config;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = train.add_subcommand("geometry", "Train the geometry MLP (H §II.A) by scaled conjugate gradient");
  cmd->add_option("--data", args->data, "Labelled-cell data set(s) (farsight label), joined")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Model file to write (Protobuf)")->required();
  cmd->add_option("--features", args->features, "Inputs: h (H's eight), j (J's five), all")->capture_default_str();
  cmd->add_option("--hidden", args->config.hidden_units, "Hidden tanh units")->capture_default_str();
  cmd->add_option("--decay", args->config.weight_decay, "Weight decay alpha")->capture_default_str();
  cmd->add_option("--iterations", args->config.iterations, "SCG iterations")->capture_default_str();
  cmd->add_option("--seed", args->config.seed, "Weight initialisation seed")->capture_default_str();
  cmd->callback([args] {
    const learn::LabelledSet set = loadSet("train geometry", args->data, args->features);
    printClassCounts(set);
    ProgressBar bar("train");
    auto trained = learn::train(set, args->config, [&](const learn::TrainProgress& p) {
      bar.update(static_cast<double>(p.iteration) / p.max_iterations, "error " + std::to_string(p.error));
      return true;
    });
    bar.finish();
    if (!trained) fail("train geometry: " + trained.error().message);
    if (Status s = learn::saveMlpModel(trained->model, args->out); !s) fail("train geometry: " + s.error().message);
    std::printf("%s", trained->report.text(set.class_names).c_str());
    std::printf("out=%s\ntraining_error_pct=%.2f\nerror_per_sample=%.4f\niterations=%d\n", args->out.c_str(),
                trained->report.training_error_pct, trained->report.error_per_sample, trained->report.iterations);
  });
}

void addCrossValidate(CLI::App& cv) {
  struct Args {
    std::vector<std::string> data;
    std::string features = "h";
    learn::CrossValidationConfig config;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = cv.add_subcommand("geometry", "4-fold cross-validation of the MLP against the baselines (H Fig. 4)");
  cmd->add_option("--data", args->data, "Labelled-cell data set(s) (farsight label), joined")->required()->check(CLI::ExistingFile);
  cmd->add_option("--features", args->features, "Inputs: h (H's eight), j (J's five), all")->capture_default_str();
  cmd->add_option("--folds", args->config.folds, "Folds")->capture_default_str();
  cmd->add_option("--seed", args->config.seed, "Fold assignment seed")->capture_default_str();
  cmd->add_option("--hidden", args->config.mlp_hidden_units, "MLP hidden sizes to compare")->capture_default_str();
  cmd->add_option("--frame-cells", args->config.frame_cells, "Cells per frame for the timing")->capture_default_str();
  cmd->callback([args] {
    const learn::LabelledSet set = loadSet("cv geometry", args->data, args->features);
    printClassCounts(set);
    auto report = learn::crossValidate(set, args->config, [](const learn::CrossValidationProgress& p) {
      std::fprintf(stderr, "\r%-14s fold %d/%d", p.classifier.c_str(), p.fold + 1, p.folds);
    });
    std::fprintf(stderr, "\n");
    if (!report) fail("cv geometry: " + report.error().message);
    std::printf("%s%s", report->table().c_str(), report->keyValues().c_str());
  });
}

void addSaliency(CLI::App& saliency) {
  struct Args {
    std::vector<std::string> data;
    std::string model, features = "h";
  };
  auto args = std::make_shared<Args>();
  auto* cmd = saliency.add_subcommand("geometry", "Optimal Cell Damage saliency of each input (H Table I)");
  cmd->add_option("--model", args->model, "Model file (farsight train geometry)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--data", args->data, "Labelled-cell data set(s), joined")->required()->check(CLI::ExistingFile);
  cmd->add_option("--features", args->features, "Inputs the model was trained on")->capture_default_str();
  cmd->callback([args] {
    auto model = learn::loadMlpModel(args->model);
    if (!model) fail("saliency geometry: " + model.error().message);
    const learn::LabelledSet set = loadSet("saliency geometry", args->data, args->features);
    auto s = learn::ocdSaliency(*model, set);
    if (!s) fail("saliency geometry: " + s.error().message);
    std::printf("%s", s->keyValues().c_str());
  });
}

void addEvalGeometry(CLI::App& eval) {
  struct Args {
    std::vector<std::string> scenarios{"tall_grass"};
    std::string model;
    double seconds = 40.0;
    double period = 0.5;
    double lethal_threshold = geometry::LethalThresholdConfig{}.initial_threshold;
    double step_height = 0.3;
    std::uint32_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = eval.add_subcommand("geometry", "The geometry MLP vs height variation alone on simulator truth (tall grass)");
  cmd->add_option("--scenario", args->scenarios, "Scenario(s) to drive through")->capture_default_str();
  cmd->add_option("--model", args->model, "Model file (default: the shipped model)")->check(CLI::ExistingFile);
  cmd->add_option("--seconds", args->seconds, "Simulated seconds per scenario")->capture_default_str();
  cmd->add_option("--period", args->period, "Seconds between evaluated frames")->capture_default_str();
  cmd->add_option("--lethal-threshold", args->lethal_threshold, "H cost from which a cell is lethal")->capture_default_str();
  cmd->add_option("--step-height", args->step_height, "Height variation [m] the fixed height baseline calls lethal")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Wandering seed")->capture_default_str();
  cmd->callback([args] {
    auto classifier = geometry::CellClassifier::load(args->model.empty() ? geometry::defaultGeometryModelPath() : args->model);
    if (!classifier) fail("eval geometry: " + classifier.error().message);
    offline::SimLabelConfig config;
    config.scenarios = args->scenarios;
    config.seconds_per_scenario = args->seconds;
    config.frame_period_s = args->period;
    config.seed = args->seed;
    auto e = offline::evaluateGeometryOnSim(config, *classifier, args->lethal_threshold, args->step_height);
    if (!e) fail("eval geometry: " + e.error().message);
    std::printf("lethal_threshold=%.1f\n", e->lethal_threshold);
    std::printf("step_height_m=%.3f\n", e->step_height_m);
    std::printf("equal_recall_height_m=%.3f\n", e->equal_recall_height_m);
    const auto print = [](const char* name, const offline::CellTally& t) {
      using T = offline::CellTally;
      std::printf("%s_cells=%d\n", name, t.cells);
      std::printf("%s_lethal_pct_mlp=%.2f\n", name, T::pct(t.lethal_by_mlp, t.cells));
      std::printf("%s_lethal_pct_step_height=%.2f\n", name, T::pct(t.lethal_by_step, t.cells));
      std::printf("%s_lethal_pct_equal_recall_height=%.2f\n", name, T::pct(t.lethal_by_equal_recall, t.cells));
    };
    print("tall_grass", e->tall_grass);
    print("tall_grass_interior", e->tall_grass_interior);
    print("obstacle", e->lethal);
    print("other", e->traversable);
    std::printf("tall_grass_mean_height_variation_m=%.3f\n", e->mean_tall_grass_height_variation_m);
    std::printf("tall_grass_mean_cost=%.1f\n", e->mean_tall_grass_cost);
  });
}

}  // namespace

void addGeometryCommands(CLI::App& app, const CommandGroups& groups) {
  addLabel(app);
  addTrain(*groups.train);
  addCrossValidate(*groups.cv);
  addSaliency(*groups.saliency);
  addEvalGeometry(*groups.eval);
}

}  // namespace farsight::cli

// farsight: the command-line tool. Each subcommand lives in its own
// cmd_<name>.cpp (see commands.hpp).

#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>

#include "common/runtime/logging.hpp"
#include "common/runtime/service.hpp"
#include "tools/farsight/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app("FarSight: self-supervised long-range terrain traversability", "farsight");
  app.set_version_flag("-V,--version", farsight::runtime::versionLine("farsight"));
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")->capture_default_str();
  app.parse_complete_callback([&] {
    if (farsight::Status s = farsight::runtime::initLogging({"farsight", "", log_level}); !s) {
      throw CLI::ValidationError("--log-level", s.error().message);
    }
  });

  farsight::cli::CommandGroups groups;
  groups.eval = app.add_subcommand("eval", "Evaluate a component against ground truth");
  groups.eval->require_subcommand(1);
  groups.train = app.add_subcommand("train", "Train a model offline");
  groups.train->require_subcommand(1);
  groups.cv = app.add_subcommand("cv", "Cross-validate a classifier against baselines");
  groups.cv->require_subcommand(1);
  groups.saliency = app.add_subcommand("saliency", "Saliency of a model's inputs");
  groups.saliency->require_subcommand(1);
  farsight::cli::addEvalStereoCommands(*groups.eval);
  farsight::cli::addGeometryCommands(app, groups);
  groups.predict = app.add_subcommand("predict", "Run a component offline on recorded frames");
  groups.predict->require_subcommand(1);
  farsight::cli::addPredictAppearanceCommand(*groups.predict);
  farsight::cli::addEvalAppearanceCommand(*groups.eval);
  farsight::cli::addHealthCommand(app);
  farsight::cli::addSimSnapshotCommand(app);
  farsight::cli::addSimTestCommand(app);
  farsight::cli::addMapCommands(app);
  farsight::cli::addDemoCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}

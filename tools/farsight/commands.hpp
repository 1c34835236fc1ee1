#pragma once
// Subcommands of the `farsight` command-line tool. Each lives in its own
// cmd_<name>.cpp and adds itself to the parent CLI11 app; main.cpp only calls
// these functions, so a new subcommand never edits another one's file.

#include "common/core/cli11.hpp"

namespace farsight::cli {

// Parent subcommands ("eval", "train", ...) are created once in main.cpp and
// passed to the functions that add children to them.
struct CommandGroups {
  CLI::App* eval = nullptr;      // farsight eval <what>
  CLI::App* train = nullptr;     // farsight train <what>
  CLI::App* cv = nullptr;        // farsight cv <what>
  CLI::App* saliency = nullptr;  // farsight saliency <what>
  CLI::App* predict = nullptr;   // farsight predict <what>
};

void addHealthCommand(CLI::App& app);  // farsight health
void addDemoCommand(CLI::App& app);    // farsight demo
void addSimSnapshotCommand(CLI::App& app);  // farsight sim-snapshot
void addSimTestCommand(CLI::App& app);      // farsight sim-test
void addMapCommands(CLI::App& app);         // farsight map export
void addEvalStereoCommands(CLI::App& eval);  // farsight eval stereo, stereo-middlebury
// farsight label, train geometry, cv geometry, saliency geometry, eval geometry
void addGeometryCommands(CLI::App& app, const CommandGroups& groups);
void addPredictAppearanceCommand(CLI::App& predict);  // farsight predict appearance
void addEvalAppearanceCommand(CLI::App& eval);        // farsight eval appearance

}  // namespace farsight::cli

// farsight-stereo-eval: the `farsight eval stereo*` subcommands as a
// stand-alone binary, for developing the stereo core without the full CLI.
//   farsight-stereo-eval stereo-middlebury [--data DIR] [--set k=v ...]
//   farsight-stereo-eval stereo --left L --right R --calib C.yaml --out D.pfm

// GCC 12 reports a false -Wnull-dereference inside CLI11's inlined string
// splitting (CLI/StringTools.hpp).
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>

namespace farsight::cli {
void addEvalStereoCommands(CLI::App& eval);
}

int main(int argc, char** argv) {
  CLI::App app{"FarSight stereo evaluation"};
  app.require_subcommand(1);
  farsight::cli::addEvalStereoCommands(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}

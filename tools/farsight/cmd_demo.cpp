// farsight demo: the whole system on the simulator's default scenario.
// Until the simulator and the services of the core loop land, it says so
// plainly and fails, rather than pretending.

#include <cstdio>

#include "tools/farsight/commands.hpp"

namespace farsight::cli {

void addDemoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Run the whole system on the simulator and write a report");
  cmd->callback([] {
    std::fprintf(stderr,
                 "farsight demo: the simulator and the perception services are not built yet; "
                 "only the bus foundation exists (see README, 'Status').\n");
    throw CLI::RuntimeError(3);
  });
}

}  // namespace farsight::cli

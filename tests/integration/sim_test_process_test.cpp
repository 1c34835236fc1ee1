// `farsight sim-test` as a user runs it: the whole stereo-only system
// (simulator, both stereo heads, geometry, map, planner as processes) for a
// few sim seconds. A run into a folder an earlier run used must not start
// from what that one left: farsight-map restores the newest snapshot it
// finds in its folder, and a restored map changes the course. It also writes
// trap.csv and the cul-de-sac summary keys on a scenario with a trap.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/binary_path.hpp"
#include "tests/support/shell_command.hpp"

namespace farsight {
namespace {

test::CommandResult runSimTest(const std::string& args) {
  return test::runShellCommand(test::binaryPath("farsight") + " sim-test " + args);
}

std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(SimTestProcess, ARunIntoAUsedFolderStartsFromNothingAndRepeatsTheFirst) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("farsight-sim-test-" + std::to_string(getpid()));
  std::filesystem::remove_all(out);
  // Snapshots every sim second, so the first run surely leaves some.
  const std::string args = "--scenario culdesac --layers stereo --runs 1 --max-time 3 --out " + out.string() +
                           " --map-yaml '{snapshots: {interval_s: 1}}'";
  const test::CommandResult first = runSimTest(args);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::filesystem::path run = out / "run0";
  ASSERT_TRUE(std::filesystem::exists(run / "map-snapshots"));
  ASSERT_FALSE(std::filesystem::is_empty(run / "map-snapshots")) << "the first run left no snapshot to test with";
  const std::string first_path = readFile(run / "path.csv");
  ASSERT_GT(first_path.size(), 20u);
  // culdesac has a trap: its marking per costmap, and the series' summary of it.
  const std::string trap = readFile(run / "trap.csv");
  EXPECT_EQ(trap.rfind("t_s,distance_m,marked_share,widest_gap_sectors,sectors\n", 0), 0u) << trap;
  EXPECT_GT(std::count(trap.begin(), trap.end(), '\n'), 1) << "no costmap row in trap.csv";
  EXPECT_NE(first.output.find("\nculdesac_detected_mean_m="), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("\nculdesac_detected_15m_runs=0\n"), std::string::npos) << first.output;  // 3 s: 25 m away

  const test::CommandResult second = runSimTest(args);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const std::string map_log = readFile(run / "logs" / "map.log");
  EXPECT_EQ(map_log.find("restored map snapshot"), std::string::npos) << map_log;
  EXPECT_EQ(readFile(run / "path.csv"), first_path) << "the same seed drives the same path";
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace farsight

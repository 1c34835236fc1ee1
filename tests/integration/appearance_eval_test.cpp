// `farsight eval appearance` as a user runs it: its key=value lines on stdout.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "tests/support/binary_path.hpp"
#include "tests/support/shell_command.hpp"

namespace farsight {
namespace {

test::CommandResult runEval(const std::string& args) {
  return test::runShellCommand(test::binaryPath("farsight") + " eval appearance " + args);
}

// The near-range supervision's balanced error, from its key=value line.
double supervisionError(const std::string& output) {
  std::smatch m;
  const std::regex line(R"(supervision=near-range-labels band=0-12 balanced_error=([0-9.naif]+))");
  if (!std::regex_search(output, m, line)) return -1.0;
  return std::stod(m[1].str());
}

// Two simulator frames, small, one learner: a few seconds.
constexpr const char* kShortSim = "--sim culdesac --width 160 --height 120 --rate 2 --seconds 1 --learner n-rbf";

TEST(AppearanceEval, TruthLabelsReplaceTheHeightRulesInsideTheNearRange) {
  const test::CommandResult height = runEval(std::string(kShortSim) + " --labels height");
  ASSERT_EQ(height.exit_code, 0) << height.output;
  const test::CommandResult truth = runEval(std::string(kShortSim) + " --labels truth");
  ASSERT_EQ(truth.exit_code, 0) << truth.output;
  // The height rule errs at the foot of every bale (a few per cent);
  // the truth is its own perfect score.
  EXPECT_GT(supervisionError(height.output), 0.005) << height.output;
  EXPECT_EQ(supervisionError(truth.output), 0.0) << truth.output;
  EXPECT_NE(truth.output.find("learner=n-rbf band=12-40 "), std::string::npos) << truth.output;
}

TEST(AppearanceEval, TruthLabelsNeedTheSimulator) {
  const test::CommandResult run = runEval("--dataset " + ::testing::TempDir() + " --labels truth --learner n-rbf");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("--labels truth needs --sim"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace farsight

// `farsight eval appearance` as a user runs it: its key=value lines on stdout.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include <opencv2/imgcodecs.hpp>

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

// A learner's 12-40 m balanced error, from its key=value line; -1 if missing.
double bandError(const std::string& output, const std::string& learner) {
  std::smatch m;
  const std::regex line("learner=" + learner + R"( band=12-40 balanced_error=([0-9.]+))");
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

// The N learners learn from stereo labels by default (their height rule out
// to stereo_labels.near_range_m, 12 m); in the eval the depth below
// --near-range plays stereo, so they learn the eval's own labels to its near
// range: the same scores as when taught those labels (supervision: cells),
// and a near range the user sets wins.
TEST(AppearanceEval, NLearnersLearnStereoLabelsToTheEvalsNearRange) {
  const test::CommandResult run = runEval(
      "--sim culdesac --width 160 --height 120 --rate 2 --seconds 2 --near-range 8 --labels height --learner n-rbf n-rbf@cells "
      "n-rbf@own --set n-rbf@cells.supervision=cells --set n-rbf@own.stereo_labels.near_range_m=12");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const double stereo = bandError(run.output, "n-rbf"), cells = bandError(run.output, "n-rbf@cells");
  ASSERT_GE(stereo, 0.0) << run.output;
  EXPECT_EQ(stereo, cells) << run.output;
  EXPECT_NE(bandError(run.output, "n-rbf@own"), stereo) << run.output;
}

// The shipped N model (make models) is trained under many lights, so its
// default weights alone (online learning off) judge open_field under a low
// evening sun at exposure 0.6 about as well as under the morning sun. A model
// trained under the scenarios' own light failed here: n-rbf called all dusk
// ground an obstacle (52 % against 13 %), n-cnn 21 against 7 %, and online
// learning then had to start over after a lighting change.
TEST(AppearanceEval, ShippedNModelJudgesALowSunAsTheDaySun) {
  const std::string args = "--width 320 --height 240 --rate 2 --seconds 6 --learner n-rbf n-cnn"
                           " --set n-rbf.epochs_per_frame=0 --set n-cnn.epochs_per_frame=0";
  const test::CommandResult day = runEval("--sim open_field " + args);
  ASSERT_EQ(day.exit_code, 0) << day.output;
  const test::CommandResult dusk = runEval("--sim open_field_dusk " + args);
  ASSERT_EQ(dusk.exit_code, 0) << dusk.output;
  for (const std::string learner : {"n-rbf", "n-cnn"}) {
    const double e_day = bandError(day.output, learner), e_dusk = bandError(dusk.output, learner);
    ASSERT_GE(e_day, 0.0) << day.output;
    ASSERT_GE(e_dusk, 0.0) << dusk.output;
    // Measured (session 17): n-rbf 14.4 / 17.5 %, n-cnn 8.0 / 12.8 %.
    EXPECT_LT(e_dusk, e_day + 0.08) << learner << "\n" << day.output << dusk.output;
    EXPECT_LT(e_dusk, 0.25) << learner << "\n" << dusk.output;
  }
}

// The value of one key on a learner's 12-40 m line; -1 if missing.
double bandValue(const std::string& output, const std::string& learner, const std::string& key) {
  std::smatch m;
  const std::regex line("learner=" + learner + " band=12-40 [^\\n]*" + key + R"(=([0-9.]+))");
  if (!std::regex_search(output, m, line)) return -1.0;
  return std::stod(m[1].str());
}

// Every placed_band line, in order: what the map would get.
std::string placedLines(const std::string& output) {
  std::string lines;
  const std::regex line(R"(source=[^\n]* placed_band=[^\n]*)");
  for (auto it = std::sregex_iterator(output.begin(), output.end(), line); it != std::sregex_iterator(); ++it) {
    lines += it->str() + "\n";
  }
  return lines;
}

// forest_path's trees rise above the horizon, where N has no windows and H
// calls lit canopies by their colour: the cost image's horizon prior judges
// those pixels (coverage up, obstacle error down), and the cells placed
// into the map are the same with and without it.
TEST(AppearanceEval, TheHorizonPriorJudgesTheImageAboveTheHorizonAndLeavesTheMapAlone) {
  const std::string args = "--sim forest_path --width 160 --height 120 --rate 2 --seconds 3 --learner h n-rbf";
  const test::CommandResult with = runEval(args);
  ASSERT_EQ(with.exit_code, 0) << with.output;
  const test::CommandResult without = runEval(args + " --set horizon_prior.enabled=false");
  ASSERT_EQ(without.exit_code, 0) << without.output;
  EXPECT_NE(with.output.find("horizon_prior=on"), std::string::npos) << with.output;
  EXPECT_NE(without.output.find("horizon_prior=off"), std::string::npos) << without.output;
  for (const std::string learner : {"h", "n-rbf"}) {
    const double cov_with = bandValue(with.output, learner, "coverage");
    const double cov_without = bandValue(without.output, learner, "coverage");
    ASSERT_GE(cov_with, 0.0) << with.output;
    ASSERT_GE(cov_without, 0.0) << without.output;
    // Measured (session 18): h 82 -> 96 %, n-rbf 79 -> 99 %; obstacle error 5.5 -> 3.0 %, 2.3 -> 1.8 %.
    EXPECT_GT(cov_with, cov_without + 0.05) << learner << "\n" << with.output << without.output;
    EXPECT_LT(bandValue(with.output, learner, "obstacle_error"), bandValue(without.output, learner, "obstacle_error"))
        << learner << "\n" << with.output << without.output;
  }
  const std::string placed = placedLines(with.output);
  EXPECT_NE(placed.find("learner=n-rbf placed_band=12-40"), std::string::npos) << with.output;
  EXPECT_EQ(placed, placedLines(without.output));
}

// --head picks the stereo head scored; the robot has two.
TEST(AppearanceEval, ScoresTheHeadItIsGiven) {
  const test::CommandResult right = runEval(std::string(kShortSim) + " --head 1");
  ASSERT_EQ(right.exit_code, 0) << right.output;
  const test::CommandResult left = runEval(kShortSim);
  ASSERT_EQ(left.exit_code, 0) << left.output;
  // The heads are yawed 20 degrees across the track, each to the other side: other pixels, other scores.
  EXPECT_GE(bandError(right.output, "n-rbf"), 0.0) << right.output;
  EXPECT_NE(bandValue(right.output, "n-rbf", "labelled"), bandValue(left.output, "n-rbf", "labelled"));
  const test::CommandResult third = runEval(std::string(kShortSim) + " --head 2");
  EXPECT_NE(third.exit_code, 0);
  EXPECT_NE(third.output.find("--head: 2 is not one of the robot's 2 stereo heads"), std::string::npos) << third.output;
}

TEST(AppearanceEval, TruthLabelsNeedTheSimulator) {
  const test::CommandResult run = runEval("--dataset " + ::testing::TempDir() + " --labels truth --learner n-rbf");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("--labels truth needs --sim"), std::string::npos) << run.output;
}

// `farsight predict appearance` on ORFD's frames with the default learner:
// learns over the sequence, writes the last frame's uint8 cost image (0 = no
// prediction, >= 128 not traversable) and names what it was given wrong.
TEST(PredictAppearance, LearnsOverAnOrfdSequenceAndWritesTheLastFramesCosts) {
  const std::filesystem::path seq = std::filesystem::path(test::dataDir()) / "orfd" / "y0613_1242";
  if (!std::filesystem::is_directory(seq)) GTEST_SKIP() << "no " << seq << " (shared/data absent)";
  const std::string frame = "1623721492790";
  const std::string out = ::testing::TempDir() + "/predict_cost.png";
  const std::string args = " --image " + (seq / "image_data" / (frame + ".png")).string() + " --depth " +
                           (seq / "dense_depth" / (frame + ".png")).string() + " --near-range 20 --out " + out;
  const std::string calib = " --calib " + (seq / "calib" / (frame + ".txt")).string();
  const test::CommandResult run =
      test::runShellCommand(test::binaryPath("farsight") + " predict appearance" + args + calib + " --sequence " + seq.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("learner=h+n-cnn frames=6 ground_plane=valid"), std::string::npos) << run.output;
  const cv::Mat cost = cv::imread(out, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(cost.type(), CV_8UC1);
  EXPECT_EQ(cost.size(), cv::Size(1280, 720));
  // Nearly every pixel is judged; the trees that fill most of the far field are not traversable.
  EXPECT_GT(cv::countNonZero(cost), 0.9 * cost.total());
  EXPECT_GT(cv::countNonZero(cost >= 128), 0.2 * cost.total());
  EXPECT_GT(cv::countNonZero((cost > 0) & (cost < 128)), 0.1 * cost.total());

  const test::CommandResult missing =
      test::runShellCommand(test::binaryPath("farsight") + " predict appearance" + args + " --calib /nonexistent/calib.yaml");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("/nonexistent/calib.yaml"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace farsight

// ConfigReader: defaults stay, present keys overwrite, and every mistake is
// reported with the full path of the key.

#include <gtest/gtest.h>

#include <fstream>
#include <optional>

#include "common/config/config_reader.hpp"
#include "common/config/overlay.hpp"

namespace farsight::runtime {
namespace {

using config::overlayYaml;

struct SgbmConfig {
  int block_size = 5;
  double baseline_m = 0.11;
  bool wls = true;
  std::string mode = "3way";
  std::vector<int> sizes{1, 2};
  std::optional<double> max_range_m;

  void read(const ConfigReader& c) {
    c.read("block_size", block_size);
    c.read("baseline_m", baseline_m);
    c.read("wls", wls);
    c.read("mode", mode);
    c.read("sizes", sizes);
    c.read("max_range_m", max_range_m);
    if (block_size % 2 == 0) c.fail("block_size", "must be odd");
  }
};

TEST(ConfigReader, AbsentKeysKeepTheirDefaults) {
  auto config = ConfigReader::fromString("other: {}\n");
  ASSERT_TRUE(config.ok());
  SgbmConfig sgbm;
  sgbm.read(config->section("sgbm"));
  config->section("other");
  EXPECT_EQ(sgbm.block_size, 5);
  EXPECT_EQ(sgbm.mode, "3way");
  EXPECT_FALSE(sgbm.max_range_m.has_value());
  EXPECT_TRUE(config->finish().ok());
}

TEST(ConfigReader, PresentKeysOverwrite) {
  auto config = ConfigReader::fromString(
      "sgbm:\n  block_size: 7\n  baseline_m: 0.12\n  wls: false\n  mode: hh\n  sizes: [3, 4, 5]\n  max_range_m: 12\n");
  ASSERT_TRUE(config.ok());
  SgbmConfig sgbm;
  sgbm.read(config->section("sgbm"));
  std::vector<int> sizes;
  EXPECT_TRUE(config->section("sgbm").read("sizes", sizes));
  EXPECT_EQ(sgbm.block_size, 7);
  EXPECT_DOUBLE_EQ(sgbm.baseline_m, 0.12);
  EXPECT_FALSE(sgbm.wls);
  EXPECT_EQ(sgbm.mode, "hh");
  EXPECT_EQ(sgbm.sizes, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(sgbm.max_range_m, 12.0);
  EXPECT_TRUE(config->finish().ok());
}

TEST(ConfigReader, EveryMistakeNamesItsKey) {
  auto config = ConfigReader::fromString(
      "sgbm:\n  block_size: five\n  baseline_m: [1]\n  wls: maybe\n  sizes: [1, x]\n  blok_size: 3\n"
      "unknown_section:\n  a: 1\n");
  ASSERT_TRUE(config.ok());
  SgbmConfig sgbm;
  sgbm.read(config->section("sgbm"));
  // read() says whether it set the value.
  int block_size = 0;
  double absent = 0.0;
  std::vector<int> sizes;
  EXPECT_FALSE(config->section("sgbm").read("block_size", block_size));
  EXPECT_FALSE(config->section("sgbm").read("absent", absent));
  EXPECT_FALSE(config->section("sgbm").read("sizes", sizes));
  const Status s = config->finish();
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_NE(m.find("sgbm.block_size: expected an integer, got 'five'"), std::string::npos) << m;
  EXPECT_NE(m.find("sgbm.baseline_m: expected a number"), std::string::npos) << m;
  EXPECT_NE(m.find("sgbm.wls: expected true or false, got 'maybe'"), std::string::npos) << m;
  EXPECT_NE(m.find("sgbm.sizes: expected a list, each item an integer, got 'x' at [1]"), std::string::npos) << m;
  EXPECT_NE(m.find("sgbm.blok_size: unknown key"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown_section: unknown key"), std::string::npos) << m;
  // A value that failed to parse keeps its default.
  EXPECT_EQ(sgbm.block_size, 5);
}

TEST(ConfigReader, AKeyGivenTwiceIsAnError) {
  // The second `sgbm` (line 3) would be dropped without a word: yaml-cpp reads the first.
  auto config = ConfigReader::fromString("sgbm: {block_size: 7}\nother: 1\nsgbm: {block_size: 9, wls: false}\n");
  ASSERT_TRUE(config.ok());
  SgbmConfig sgbm;
  sgbm.read(config->section("sgbm"));
  int other = 0;
  config->read("other", other);
  const Status s = config->finish();
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_NE(m.find("sgbm: given twice (line 3)"), std::string::npos) << m;
  EXPECT_EQ(m.find("unknown key"), std::string::npos) << m;  // not a confusing "sgbm.wls: unknown key"
}

TEST(OverlayYaml, MergesMappingsAtEveryDepthAndReplacesTheRest) {
  auto merged = overlayYaml("goal: [1, 2]\nsnapshots: {directory: /a, keep: 3}\nheads: [left, right]\n",
                            "snapshots: {interval_s: 5}\nheads: [left]\ncost: {weight: 10}\n", "--map-yaml");
  ASSERT_TRUE(merged.ok()) << merged.error().message;
  auto config = ConfigReader::fromString(*merged);
  ASSERT_TRUE(config.ok());
  std::vector<double> goal;
  std::vector<std::string> heads;
  std::string directory;
  int keep = 0;
  double interval_s = 0.0, weight = 0.0;
  config->read("goal", goal);
  config->read("heads", heads);
  config->section("snapshots").read("directory", directory);
  config->section("snapshots").read("keep", keep);
  config->section("snapshots").read("interval_s", interval_s);
  config->section("cost").read("weight", weight);
  EXPECT_TRUE(config->finish().ok()) << config->finish().error().message;  // every key once
  EXPECT_EQ(goal, (std::vector<double>{1, 2}));
  EXPECT_EQ(heads, (std::vector<std::string>{"left"}));
  EXPECT_EQ(directory, "/a");
  EXPECT_EQ(keep, 3);
  EXPECT_DOUBLE_EQ(interval_s, 5.0);
  EXPECT_DOUBLE_EQ(weight, 10.0);
}

TEST(OverlayYaml, EmptyExtraKeepsTheBaseAndBadExtraNamesItsOrigin) {
  auto same = overlayYaml("a: 1\n", "", "--planner-yaml");
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(*same, "a: 1\n");
  auto invalid = overlayYaml("a: 1\n", "cost: {weight: 10", "--planner-yaml");
  ASSERT_FALSE(invalid.ok());
  EXPECT_NE(invalid.error().message.find("--planner-yaml: invalid YAML"), std::string::npos) << invalid.error().message;
  auto list = overlayYaml("a: 1\n", "[1, 2]", "--planner-yaml");
  ASSERT_FALSE(list.ok());
  EXPECT_NE(list.error().message.find("--planner-yaml: must be a mapping"), std::string::npos) << list.error().message;
}

// --set section.sub.key=value as a mapping laid over the file's config:
// the named key changes, its siblings stay; bad items are named.
TEST(ConfigOverlay, SetItemsBecomeNestedMappings) {
  auto item = config::setItemToYaml("j-mog.chroma.blur_radius_px=2");
  ASSERT_TRUE(item.ok()) << item.error().message;
  auto merged = overlayYaml("j-mog: {components: 5, chroma: {blur_radius_px: 1, space: rg}}\n", *item, "--set");
  ASSERT_TRUE(merged.ok()) << merged.error().message;
  auto config = ConfigReader::fromString(*merged);
  ASSERT_TRUE(config.ok());
  int components = 0, blur = 0;
  std::string space;
  config->section("j-mog").read("components", components);
  config->section("j-mog").section("chroma").read("blur_radius_px", blur);
  config->section("j-mog").section("chroma").read("space", space);
  EXPECT_EQ(components, 5);
  EXPECT_EQ(blur, 2);
  EXPECT_EQ(space, "rg");

  auto top = config::setItemToYaml("preset=quality");
  ASSERT_TRUE(top.ok());
  auto top_config = ConfigReader::fromString(*top);
  ASSERT_TRUE(top_config.ok());
  std::string preset;
  top_config->read("preset", preset);
  EXPECT_EQ(preset, "quality");

  for (const std::string bad : {"no-equals", "a..b=1", ".a=1", "a.=1", "=1", "a=[1, 2"}) {
    auto r = config::setItemToYaml(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find(bad), std::string::npos) << r.error().message;
  }
}

TEST(ConfigReader, ValidationFailuresNameTheKey) {
  auto config = ConfigReader::fromString("sgbm:\n  block_size: 4\n");
  ASSERT_TRUE(config.ok());
  SgbmConfig sgbm;
  sgbm.read(config->section("sgbm"));
  const Status s = config->finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("sgbm.block_size: must be odd"), std::string::npos);
}

TEST(ConfigReader, IntegersAreStrict) {
  auto config = ConfigReader::fromString("a: 1.5\nb: -3\n");
  ASSERT_TRUE(config.ok());
  int a = 0;
  unsigned b = 0;
  config->read("a", a);
  config->read("b", b);
  const Status s = config->finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("a: expected an integer, got '1.5'"), std::string::npos);
  EXPECT_NE(s.error().message.find("b: expected a non-negative integer, got '-3'"), std::string::npos);
}

TEST(ConfigReader, FileProblemsNameTheFile) {
  auto missing = ConfigReader::fromFile("/nonexistent/farsight.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/farsight.yaml: cannot open"), std::string::npos);

  const std::string path = ::testing::TempDir() + "/bad.yaml";
  std::ofstream(path) << "a: 1\nb: [1, 2\n";
  auto invalid = ConfigReader::fromFile(path);
  ASSERT_FALSE(invalid.ok());
  EXPECT_NE(invalid.error().message.find(path + ":"), std::string::npos) << invalid.error().message;
  EXPECT_NE(invalid.error().message.find("invalid YAML"), std::string::npos);

  auto list = ConfigReader::fromString("- 1\n- 2\n", "list.yaml");
  ASSERT_FALSE(list.ok());
  EXPECT_NE(list.error().message.find("list.yaml: the top level must be a mapping"), std::string::npos);
}

TEST(ConfigReader, SectionThatIsNotAMappingIsAnError) {
  auto config = ConfigReader::fromString("sgbm: 3\n");
  ASSERT_TRUE(config.ok());
  SgbmConfig sgbm;
  sgbm.read(config->section("sgbm"));
  const Status s = config->finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("sgbm: expected a mapping"), std::string::npos);
}

enum class Mode { kSgbm, kHh, kThreeWay };

TEST(ConfigReader, ChoicesMapNamesToValues) {
  auto config = ConfigReader::fromString("a: hh\nb: 3way\n");
  ASSERT_TRUE(config.ok());
  const std::vector<std::pair<std::string, Mode>> modes{{"sgbm", Mode::kSgbm}, {"hh", Mode::kHh}, {"3way", Mode::kThreeWay}};
  Mode a = Mode::kSgbm;
  Mode b = Mode::kSgbm;
  Mode absent = Mode::kThreeWay;
  EXPECT_TRUE(config->readChoice("a", a, modes));
  EXPECT_TRUE(config->readChoice("b", b, {{"3way", Mode::kThreeWay}}));  // an inline list works too
  EXPECT_FALSE(config->readChoice("c", absent, modes));
  EXPECT_EQ(a, Mode::kHh);
  EXPECT_EQ(b, Mode::kThreeWay);
  EXPECT_EQ(absent, Mode::kThreeWay);  // absent keeps the default
  EXPECT_TRUE(config->finish().ok()) << config->finish().error().message;  // both keys count as read
}

TEST(ConfigReader, UnknownChoiceListsTheChoicesInOrder) {
  auto config = ConfigReader::fromString("sgbm:\n  mode: fast\n  other: [hh]\n  none:\n");
  ASSERT_TRUE(config.ok());
  const ConfigReader sgbm = config->section("sgbm");
  Mode mode = Mode::kHh;
  Mode other = Mode::kHh;
  Mode none = Mode::kHh;
  const std::vector<std::pair<std::string, Mode>> modes{{"sgbm", Mode::kSgbm}, {"hh", Mode::kHh}};
  EXPECT_FALSE(sgbm.readChoice("mode", mode, modes));
  EXPECT_FALSE(sgbm.readChoice("other", other, modes));
  EXPECT_FALSE(sgbm.readChoice("none", none, modes));
  EXPECT_EQ(mode, Mode::kHh);  // a bad value keeps the default
  const Status s = config->finish();
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_NE(m.find("\n  sgbm.mode: unknown value 'fast' (one of sgbm, hh)\n"), std::string::npos) << m;
  EXPECT_NE(m.find("\n  sgbm.other: expected one of sgbm, hh, got a list\n"), std::string::npos) << m;
  EXPECT_NE(m.find("\n  sgbm.none: expected one of sgbm, hh, got nothing"), std::string::npos) << m;
  EXPECT_EQ(m.find("unknown key"), std::string::npos) << m;
}

TEST(ConfigReader, ListItemsAreSectionsNamedByIndex) {
  auto config = ConfigReader::fromString(
      "objects:\n"
      "  - {radius_m: 1.5}\n"
      "  - {radius_m: wide, colour: red}\n"
      "  - 7\n"
      "  - {radius_m: 2, extra: {deep: 1}}\n"
      "sizes: [1, 2]\n"
      "scalar: 3\n");
  ASSERT_TRUE(config.ok());
  std::vector<double> radii;
  for (const ConfigReader& item : config->items("objects")) {
    double r = 0.0;
    item.read("radius_m", r);
    radii.push_back(r);
  }
  std::vector<int> sizes;
  config->read("sizes", sizes);
  EXPECT_TRUE(config->items("absent").empty());
  EXPECT_TRUE(config->items("scalar").empty());
  EXPECT_EQ(radii, (std::vector<double>{1.5, 0.0, 2.0}));  // the non-mapping item is left out
  const Status s = config->finish();
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_NE(m.find("objects[1].radius_m: expected a number, got 'wide'"), std::string::npos) << m;
  EXPECT_NE(m.find("objects[2]: expected a mapping of keys to values, got '7'"), std::string::npos) << m;
  EXPECT_NE(m.find("scalar: expected a list, got '3'"), std::string::npos) << m;
  EXPECT_NE(m.find("objects[1].colour: unknown key"), std::string::npos) << m;
  EXPECT_NE(m.find("objects[3].extra: unknown key"), std::string::npos) << m;
  EXPECT_EQ(m.find("objects[0]"), std::string::npos) << m;
  EXPECT_EQ(m.find("sizes"), std::string::npos) << m;
}

TEST(ConfigReader, ItemsOfAListNobodyReadAreNotChecked) {
  // The whole list is one unknown key; its items are not reported one by one.
  auto config = ConfigReader::fromString("objects:\n  - {a: 1}\n");
  ASSERT_TRUE(config.ok());
  const Status s = config->finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("objects: unknown key"), std::string::npos);
  EXPECT_EQ(s.error().message.find("objects[0]"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace farsight::runtime

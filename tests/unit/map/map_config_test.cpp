// readMapCoreConfig: every section read, errors naming the key.

#include <gtest/gtest.h>

#include "services/map/core/map_config.hpp"

namespace farsight::map {
namespace {

TEST(MapConfigTest, ReadsEverySection) {
  auto reader = config::ConfigReader::fromString(R"(
layers:
  resolution_m: 0.25
  tile_size_cells: 32
  height_variation_threshold_m: 0.15
  stereo: {confidence_half_life_s: 12, max_age_s: 600}
  appearance: {max_age_s: 60}
octree: {resolution_m: 0.05, max_range_m: 8, ray_cast_free_space: false}
snapshots: {directory: /tmp/snaps, interval_s: 5, keep: 2}
export: {occupied_thresh: 0.7, free_thresh: 0.2}
)");
  ASSERT_TRUE(reader.ok());
  MapCoreConfig c;
  readMapCoreConfig(*reader, c);
  ASSERT_TRUE(reader->finish().ok()) << reader->finish().error().message;
  EXPECT_DOUBLE_EQ(c.layers.resolution_m, 0.25);
  EXPECT_EQ(c.layers.tile_size_cells, 32);
  EXPECT_DOUBLE_EQ(c.layers.height_variation_threshold_m, 0.15);
  EXPECT_DOUBLE_EQ(c.layers.stereo_decay.confidence_half_life_s, 12.0);
  EXPECT_DOUBLE_EQ(c.layers.stereo_decay.max_age_s, 600.0);
  EXPECT_DOUBLE_EQ(c.layers.appearance_decay.max_age_s, 60.0);
  EXPECT_DOUBLE_EQ(c.layers.slip_decay.max_age_s, 0.0);  // default kept
  EXPECT_DOUBLE_EQ(c.octree.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(c.octree.max_range_m, 8.0);
  EXPECT_FALSE(c.octree.ray_cast_free_space);
  EXPECT_EQ(c.snapshots.directory, "/tmp/snaps");
  EXPECT_EQ(c.snapshots.keep, 2);
  EXPECT_DOUBLE_EQ(c.export_map.occupied_thresh, 0.7);
}

TEST(MapConfigTest, InvalidValuesAndUnknownKeysNameTheKey) {
  auto reader = config::ConfigReader::fromString(R"(
layers: {stereo: {max_age_s: -1}}
octree: {max_rnage_m: 3}
)");
  ASSERT_TRUE(reader.ok());
  MapCoreConfig c;
  readMapCoreConfig(*reader, c);
  const Status st = reader->finish();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("layers.stereo.max_age_s: must be >= 0"), std::string::npos)
      << st.error().message;
  EXPECT_NE(st.error().message.find("octree.max_rnage_m: unknown key"), std::string::npos) << st.error().message;

  auto typed = config::ConfigReader::fromString("snapshots: {keep: many}\n");
  ASSERT_TRUE(typed.ok());
  readMapCoreConfig(*typed, c);
  const Status st2 = typed->finish();
  ASSERT_FALSE(st2.ok());
  EXPECT_NE(st2.error().message.find("snapshots.keep: expected an integer"), std::string::npos) << st2.error().message;
}

}  // namespace
}  // namespace farsight::map

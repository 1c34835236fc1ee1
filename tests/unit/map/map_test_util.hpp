#pragma once
// Helpers of the map core tests: a fresh scratch directory per test and
// short builders for layer inputs.

#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "services/map/core/cell_layers.hpp"

namespace farsight::map::test {

inline std::filesystem::path scratchRoot() {
  return std::filesystem::temp_directory_path() / ("farsight-map-test-" + std::to_string(::getpid()));
}

// Removes this process's scratch directories after the last test.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(scratchRoot(), ec);
  }
};
inline const bool kScratchCleanupRegistered = (::testing::AddGlobalTestEnvironment(new ScratchCleanup), true);

// An empty directory unique to the running test (removed first if present).
inline std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = scratchRoot() / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline GeometryCell geometryCell(int ix, int iy, std::uint8_t cost, float confidence, float height_variation_m = 0.0f,
                                 bool lethal = false) {
  GeometryCell g;
  g.cell = {ix, iy};
  g.cost = cost;
  g.confidence = confidence;
  g.height_variation_m = height_variation_m;
  g.lethal = lethal;
  return g;
}

// A width x height patch at origin, every cell known with `cost`.
inline CostPatch uniformPatch(CellIndex origin, int width, int height, std::uint8_t cost, double stamp_s,
                              std::uint8_t flags = kPatchKnown) {
  CostPatch p;
  p.stamp_s = stamp_s;
  p.origin = origin;
  p.width = width;
  p.height = height;
  p.cost.assign(static_cast<std::size_t>(width * height), cost);
  p.flags.assign(static_cast<std::size_t>(width * height), flags);
  return p;
}

}  // namespace farsight::map::test

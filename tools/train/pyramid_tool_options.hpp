#pragma once
// Shared by farsight-train-pyramid and farsight-bench-pyramid: --set
// key=value overrides of the N learner's config (keys as in
// readPyramidLearnerConfig, sub-sections dotted at any depth:
// "pyramid.band_height_m=1.5", "features=rbf"), read as one YAML overlay
// (config::setItemToYaml, as the farsight CLI's --set), and comma lists.
#include <string>
#include <vector>

#include "common/config/config_reader.hpp"
#include "common/config/overlay.hpp"
#include "services/appearance/core/pyramid/pyramid_learner.hpp"

namespace farsight::train {

// Lays each item over `config` in order; errors name the item or the key.
inline Status applyPyramidOverrides(const std::vector<std::string>& items, appearance::pyramid::PyramidLearnerConfig& config) {
  std::string yaml = "{}";
  for (const std::string& item : items) {
    auto mapping = config::setItemToYaml(item);
    if (!mapping) return mapping.error();
    auto merged = config::overlayYaml(yaml, *mapping, "--set " + item);
    if (!merged) return merged.error();
    yaml = *merged;
  }
  auto reader = config::ConfigReader::fromString(yaml, "--set");
  if (!reader) return reader.error();
  appearance::pyramid::readPyramidLearnerConfig(*reader, config);
  return reader->finish();
}

// "a,b,,c" -> {a, b, c}.
inline std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace farsight::train

#pragma once
// Shared by the pyramid tools: --set key=value overrides of the learner's
// config (keys as in readPyramidLearnerConfig, sub-sections dotted:
// "pyramid.band_height_m=1.5", "features=rbf").
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/config/config_reader.hpp"
#include "services/appearance/core/pyramid/pyramid_learner.hpp"

namespace farsight::appearance::pyramid::tools {

inline Status applyOverrides(const std::vector<std::string>& items, PyramidLearnerConfig& config) {
  YAML::Node root(YAML::NodeType::Map);
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) return makeError("--set " + item + ": expected [section.]key=value");
    const std::string key = item.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(item.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      return makeError("--set " + item + ": " + e.what());
    }
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      root[key] = value;
    } else {
      root[key.substr(0, dot)][key.substr(dot + 1)] = value;
    }
  }
  auto reader = config::ConfigReader::fromString(YAML::Dump(root), "--set");
  if (!reader) return reader.error();
  readPyramidLearnerConfig(*reader, config);
  return reader->finish();
}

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

}  // namespace farsight::appearance::pyramid::tools

#include "common/config/overlay.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <sstream>
#include <vector>

namespace farsight::config {
namespace {

// Lays `extra` over `base` in place.
void overlay(YAML::Node base, const YAML::Node& extra) {
  for (const auto& entry : extra) {
    const std::string key = entry.first.as<std::string>();
    YAML::Node existing = base[key];
    if (existing.IsMap() && entry.second.IsMap()) overlay(existing, entry.second);
    else base[key] = YAML::Clone(entry.second);
  }
}

Result<YAML::Node> parseMapping(const std::string& text, const std::string& origin) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return makeError(origin + ": invalid YAML: " + e.what());
  }
  if (node.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) return makeError(origin + ": must be a mapping (key: value, ...)");
  return node;
}

}  // namespace

Result<std::string> overlayYaml(const std::string& base, const std::string& extra, const std::string& extra_origin) {
  auto extra_node = parseMapping(extra, extra_origin);
  if (!extra_node) return extra_node.error();
  if (extra_node->size() == 0) return base;
  auto base_node = parseMapping(base, "the base configuration");
  if (!base_node) return base_node.error();
  overlay(*base_node, *extra_node);
  YAML::Emitter out;
  out << *base_node;
  return std::string(out.c_str()) + "\n";
}

Result<std::string> setItemToYaml(const std::string& item) {
  const auto eq = item.find('=');
  if (eq == std::string::npos) return makeError("--set " + item + ": expected key=value (section.key=value)");
  std::vector<std::string> path;
  std::stringstream keys(item.substr(0, eq));
  for (std::string key; std::getline(keys, key, '.');) path.push_back(key);
  if (path.empty() || item[eq - 1] == '.' ||
      std::any_of(path.begin(), path.end(), [](const std::string& k) { return k.empty(); })) {
    return makeError("--set " + item + ": empty key in '" + item.substr(0, eq) + "'");
  }
  YAML::Node value;
  try {
    value = YAML::Load(item.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    return makeError("--set " + item + ": invalid YAML value: " + e.what());
  }
  // Innermost first: {key: value}, then {section: {key: value}}, ...
  for (auto key = path.rbegin(); key != path.rend(); ++key) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[*key] = value;
    value = parent;
  }
  YAML::Emitter out;
  out << YAML::Flow << value;
  return std::string(out.c_str()) + "\n";
}

}  // namespace farsight::config

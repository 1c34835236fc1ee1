#include "common/config/config_reader.hpp"

#include <fstream>
#include <sstream>

namespace farsight::config {

ConfigReader::ConfigReader() : ConfigReader(std::make_shared<State>(), YAML::Node(YAML::NodeType::Map), "") {
  state_->origin = "<defaults>";
  state_->root = node_;
}

ConfigReader::ConfigReader(std::shared_ptr<State> state, YAML::Node node, std::string prefix)
    : state_(std::move(state)), node_(std::move(node)), prefix_(std::move(prefix)) {}

Result<ConfigReader> ConfigReader::fromString(const std::string& yaml, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    return makeError(origin + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);  // an empty file means all defaults
  if (!root.IsMap()) return makeError(origin + ": the top level must be a mapping of keys to values");
  auto state = std::make_shared<State>();
  state->origin = origin;
  state->root = root;
  return ConfigReader(std::move(state), root, "");
}

Result<ConfigReader> ConfigReader::fromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return makeError(path + ": cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  return fromString(text.str(), path);
}

std::string ConfigReader::path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

bool ConfigReader::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

ConfigReader ConfigReader::section(const std::string& key) const {
  const std::string full = path(key);
  YAML::Node child = node_.IsMap() ? node_[key] : YAML::Node();
  if (!child.IsDefined() || child.IsNull()) {
    if (child.IsDefined()) state_->visited.insert(full);
    return ConfigReader(state_, YAML::Node(YAML::NodeType::Map), full);
  }
  state_->visited.insert(full);
  if (!child.IsMap()) {
    state_->errors.push_back(full + ": expected a mapping of keys to values");
    return ConfigReader(state_, YAML::Node(YAML::NodeType::Map), full);
  }
  return ConfigReader(state_, child, full);
}

std::vector<ConfigReader> ConfigReader::items(const std::string& key) const {
  std::vector<ConfigReader> out;
  const YAML::Node list = node_.IsMap() ? node_[key] : YAML::Node();
  if (!list.IsDefined()) return out;
  const std::string full = path(key);
  state_->visited.insert(full);
  if (list.IsNull()) return out;
  if (!list.IsSequence()) {
    state_->errors.push_back(full + ": expected a list, got " + describeValue(list));
    return out;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string item = full + "[" + std::to_string(i) + "]";
    if (!list[i].IsMap()) {
      state_->errors.push_back(item + ": expected a mapping of keys to values, got " + describeValue(list[i]));
      continue;
    }
    state_->visited.insert(item);
    out.push_back(ConfigReader(state_, list[i], item));
  }
  return out;
}

std::optional<std::size_t> ConfigReader::choiceIndex(const std::string& key,
                                                     const std::vector<std::string>& names) const {
  const YAML::Node child = node_.IsMap() ? node_[key] : YAML::Node();
  if (!child.IsDefined()) return std::nullopt;
  const std::string full = path(key);
  state_->visited.insert(full);
  std::string listed;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (child.IsScalar() && child.Scalar() == names[i]) return i;
    listed += (i == 0 ? "" : ", ") + names[i];
  }
  if (child.IsScalar()) {
    state_->errors.push_back(full + ": unknown value '" + child.Scalar() + "' (one of " + listed + ")");
  } else {
    state_->errors.push_back(full + ": expected one of " + listed + ", got " + describeValue(child));
  }
  return std::nullopt;
}

std::string ConfigReader::describeValue(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

YAML::Node ConfigReader::subtree(const std::string& key) const {
  if (!node_.IsMap() || !node_[key].IsDefined()) return YAML::Node();
  const std::string full = path(key);
  state_->visited.insert(full);
  state_->opaque.insert(full);
  return node_[key];
}

void ConfigReader::fail(const std::string& key, const std::string& message) const {
  state_->errors.push_back(path(key) + ": " + message);
}

void ConfigReader::collectUnknown(const YAML::Node& node, const std::string& prefix,
                                  std::vector<std::string>& out) const {
  if (node.IsSequence()) {
    // Only the items handed out by items() are records whose keys are checked.
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item = prefix + "[" + std::to_string(i) + "]";
      if (state_->visited.count(item)) collectUnknown(node[i], item, out);
    }
    return;
  }
  if (!node.IsMap()) return;
  std::set<std::string> keys;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    // yaml-cpp reads the first of two equal keys and silently drops the
    // second, so a config appended to another would lose its overrides.
    if (!keys.insert(key).second) {
      out.push_back(full + ": given twice (line " + std::to_string(entry.first.Mark().line + 1) +
                    "); write each key once");
      continue;
    }
    if (!state_->visited.count(full)) {
      out.push_back(full + ": unknown key");
      continue;
    }
    if (state_->opaque.count(full)) continue;  // its owner checks it
    collectUnknown(entry.second, full, out);
  }
}

Status ConfigReader::finish() const {
  std::vector<std::string> problems = state_->errors;
  collectUnknown(state_->root, "", problems);
  if (problems.empty()) return okStatus();
  std::string message = state_->origin + ": invalid configuration";
  for (const auto& p : problems) message += "\n  " + p;
  return makeError(message);
}

}  // namespace farsight::config

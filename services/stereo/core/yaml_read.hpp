#pragma once
// Internal: small YAML readers shared by the stereo core's config loaders.
// Errors name the dotted key path ("sgbm.block_size: ...").

#include <algorithm>
#include <initializer_list>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/core/result.hpp"

// Returns the error of a Status-valued expression from the enclosing function.
#define FARSIGHT_TRY(expr)           \
  do {                               \
    if (auto st_ = (expr); !st_) {   \
      return st_.error();            \
    }                                \
  } while (false)

namespace farsight::stereo::detail {

// Reads one scalar `key` of `node` into `out` if present; the error names the
// dotted path.
template <typename T>
inline Status readScalar(const YAML::Node& node, const std::string& key, const std::string& path, T& out) {
  const YAML::Node value = node[key];
  if (!value) return okStatus();
  try {
    out = value.as<T>();
  } catch (const YAML::Exception&) {
    return makeError(path + key + ": cannot read '" + (value.IsScalar() ? value.Scalar() : std::string("<map>")) +
                     "' as the expected type");
  }
  return okStatus();
}

template <typename Enum>
inline Status readEnum(const YAML::Node& node, const std::string& key, const std::string& path,
                       const std::map<std::string, Enum>& names, Enum& out) {
  std::string text;
  if (!node[key]) return okStatus();
  if (auto st = readScalar(node, key, path, text); !st) return st;
  auto it = names.find(text);
  if (it == names.end()) {
    std::string choices;
    for (const auto& [name, unused] : names) choices += (choices.empty() ? "" : ", ") + name;
    return makeError(path + key + ": unknown value '" + text + "' (one of " + choices + ")");
  }
  out = it->second;
  return okStatus();
}

inline Status checkKeys(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> keys) {
  if (!node.IsMap()) return makeError((path.empty() ? std::string("stereo config") : path.substr(0, path.size() - 1)) +
                                      ": must be a map");
  for (const auto& item : node) {
    const auto key = item.first.as<std::string>();
    if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return key == k; }) == keys.end()) {
      return makeError(path + key + ": unknown key");
    }
  }
  return okStatus();
}

// Prefixes an error with "<section>." so nested loaders name the full path.
template <typename T>
Result<T> withPrefix(Result<T> r, const std::string& prefix) {
  if (r.ok()) return r;
  return makeError(prefix + r.error().message);
}

}  // namespace farsight::stereo::detail

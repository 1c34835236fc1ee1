#pragma once
// ConfigReader: a service's YAML file read into Config structs whose
// defaults live in the code (STYLE.md §2). Reading a key that is present
// overwrites the default; a value of the wrong type, and any key in the file
// that nothing read (a typo), is an error that names the key's full path:
//   "stereo.sgbm.block_size: expected an integer, got 'five'"
//   "stereo.sgbm.blok_size: unknown key"
//   "stereo.ground_plane.method: unknown value 'lsq' (one of ransac_wedge, hough)"
//
// Usage:
//   auto config = ConfigReader::fromFile(path);          // Result<ConfigReader>
//   auto sgbm = config->section("sgbm");
//   sgbm.read("block_size", cfg.block_size);
//   if (Status s = config->finish(); !s) ...               // all errors at once
//
// Not thread safe; used during configure only.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/core/result.hpp"

namespace farsight::config {

class ConfigReader {
 public:
  // An empty configuration: every value keeps its default.
  ConfigReader();

  // Missing file, unreadable file or invalid YAML: an error with the path
  // (and line) of the problem. The top level must be a mapping.
  static Result<ConfigReader> fromFile(const std::string& path);
  static Result<ConfigReader> fromString(const std::string& yaml, const std::string& origin = "<string>");

  // The mapping under `key` (an empty one if absent; an error if not a mapping).
  ConfigReader section(const std::string& key) const;
  bool has(const std::string& key) const;

  // Overwrites `value` with the key's value if present. Supported: bool,
  // integers, floating point, std::string, std::vector of those, std::optional.
  // Returns true if the key is present and of the right type (value set), so
  // a caller can check what was read further ("must be [x, y, z]").
  template <typename T>
  bool read(const std::string& key, T& value) const;

  // Reads a string `key` that must name one of `choices` and stores the
  // matching value; anything else is an error listing the choices in the
  // order given: "ground_plane.method: unknown value 'lsq' (one of
  // ransac_wedge, hough)". Returns true if the key is present and valid (an
  // absent key keeps the default and returns false).
  template <typename T>
  bool readChoice(const std::string& key, T& value,
                  const std::vector<std::pair<std::string, std::type_identity_t<T>>>& choices) const;

  // The mappings listed under `key`, each a section whose path is "key[i]"
  // ("objects[2].radius_m"), so lists of records get the same checks as
  // sections. None if absent or null; "key: expected a list" if not a list,
  // and an item that is not a mapping is reported and left out.
  std::vector<ConfigReader> items(const std::string& key) const;

  // The raw YAML under `key` (a null node if absent) for a component that
  // parses and validates its own section; the whole subtree counts as read.
  YAML::Node subtree(const std::string& key) const;

  // Records a validation error for `key` (relative to this section), e.g. from
  // a Config::validate(): "stereo.baseline_m: must be > 0".
  void fail(const std::string& key, const std::string& message) const;

  // All type errors, validation errors and unknown keys, one per line; ok if none.
  Status finish() const;

  // Reads `key` like read() and records an error unless lo <= value <= hi.
  template <typename T>
  void readInRange(const std::string& key, T& value, T lo, T hi) const {
    read(key, value);
    if (!(value >= lo && value <= hi)) {
      fail(key, "must be within " + formatNumber(lo) + ".." + formatNumber(hi) + ", got " + formatNumber(value));
    }
  }

  // Full dotted path of `key` in this section ("stereo.sgbm.block_size").
  std::string path(const std::string& key) const;

 private:
  struct State {
    std::string origin;
    std::vector<std::string> errors;
    std::set<std::string> visited;  // full paths of keys read or sections entered
    std::set<std::string> opaque;   // subtrees handed out whole
    YAML::Node root;
  };
  ConfigReader(std::shared_ptr<State> state, YAML::Node node, std::string prefix);

  template <typename T>
  static std::string formatNumber(T v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  template <typename T>
  static bool convert(const YAML::Node& node, T& out, std::string& expected);
  // "'five'", "a list", "a mapping" or "nothing", for "..., got <this>".
  static std::string describeValue(const YAML::Node& node);
  // Index of the choice `key` names; nullopt (with the error recorded) if it
  // names none, nullopt without error if the key is absent.
  std::optional<std::size_t> choiceIndex(const std::string& key, const std::vector<std::string>& names) const;
  void collectUnknown(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) const;

  std::shared_ptr<State> state_;
  YAML::Node node_;
  std::string prefix_;
};

namespace detail {
template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};
template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};
}  // namespace detail

// What a value of type T looks like, for error messages.
template <typename T>
std::string describeType() {
  if constexpr (detail::IsOptional<T>::value) {
    return describeType<typename T::value_type>() + " or null";
  } else if constexpr (detail::IsVector<T>::value) {
    return "a list, each item " + describeType<typename T::value_type>();
  } else if constexpr (std::is_same_v<T, bool>) {
    return "true or false";
  } else if constexpr (std::is_integral_v<T>) {
    return std::is_unsigned_v<T> ? "a non-negative integer" : "an integer";
  } else if constexpr (std::is_floating_point_v<T>) {
    return "a number";
  } else {
    return "a string";
  }
}

template <typename T>
bool ConfigReader::convert(const YAML::Node& node, T& out, std::string& expected) {
  expected = describeType<T>();
  if constexpr (detail::IsOptional<T>::value) {
    if (node.IsNull()) {
      out.reset();
      return true;
    }
    typename T::value_type inner{};
    std::string ignored;
    if (!convert(node, inner, ignored)) return false;
    out = inner;
    return true;
  } else if constexpr (detail::IsVector<T>::value) {
    if (!node.IsSequence()) return false;
    T values;
    for (const auto& item : node) {
      typename T::value_type v{};
      std::string ignored;
      if (!convert(item, v, ignored)) return false;
      values.push_back(v);
    }
    out = std::move(values);
    return true;
  } else {
    if (!node.IsScalar()) return false;
    try {
      if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
        // Be strict: "1.5" or "-3" must not silently become an integer or wrap around.
        const auto& text = node.Scalar();
        if (text.find_first_of(".eE") != std::string::npos) return false;
        if (std::is_unsigned_v<T> && !text.empty() && text[0] == '-') return false;
      }
      out = node.as<T>();
      return true;
    } catch (const YAML::Exception&) {
      return false;
    }
  }
}

template <typename T>
bool ConfigReader::read(const std::string& key, T& value) const {
  const std::string full = path(key);
  if (!node_.IsMap()) return false;
  const YAML::Node child = node_[key];
  if (!child.IsDefined()) return false;
  state_->visited.insert(full);
  std::string expected;
  if (!convert(child, value, expected)) {
    std::string got = describeValue(child);
    if constexpr (detail::IsVector<T>::value) {
      // Name the first bad item rather than "got a list" for a list.
      for (std::size_t i = 0; child.IsSequence() && i < child.size(); ++i) {
        typename T::value_type item{};
        std::string ignored;
        if (!convert(child[i], item, ignored)) {
          got = describeValue(child[i]) + " at [" + std::to_string(i) + "]";
          break;
        }
      }
    }
    state_->errors.push_back(full + ": expected " + expected + ", got " + got);
    return false;
  }
  return true;
}

template <typename T>
bool ConfigReader::readChoice(const std::string& key, T& value,
                              const std::vector<std::pair<std::string, std::type_identity_t<T>>>& choices) const {
  std::vector<std::string> names;
  names.reserve(choices.size());
  for (const auto& choice : choices) names.push_back(choice.first);
  const std::optional<std::size_t> index = choiceIndex(key, names);
  if (!index) return false;
  value = choices[*index].second;
  return true;
}

}  // namespace farsight::config

namespace farsight::runtime {
using config::ConfigReader;  // services know it from the runtime
}  // namespace farsight::runtime

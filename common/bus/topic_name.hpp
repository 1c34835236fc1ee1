#pragma once
// ROS 2 topic naming on DDS: a ROS topic "/map" is the DDS topic "rt/map".

#include <string>
#include <string_view>

namespace farsight::bus {

// "map", "/map" and "rt/map" all give "rt/map".
inline std::string topicName(std::string_view name) {
  if (name.starts_with("rt/")) return std::string(name);
  while (name.starts_with('/')) name.remove_prefix(1);
  return "rt/" + std::string(name);
}

}  // namespace farsight::bus

#pragma once
// Conversions between clocks and builtin_interfaces/Time.

#include <chrono>
#include <cmath>
#include <cstdint>

#include "common/bus/messages.hpp"

namespace farsight::runtime {

// Seconds (sim or wall time) to a ROS Time; negative values clamp to 0.
inline msg::Time toTime(double seconds) {
  msg::Time t{};
  if (!(seconds > 0.0)) return t;
  const double whole = std::floor(seconds);
  t.sec = static_cast<std::int32_t>(whole);
  t.nanosec = static_cast<std::uint32_t>(std::min(999999999.0, std::round((seconds - whole) * 1e9)));
  return t;
}

inline double toSeconds(const msg::Time& t) { return t.sec + t.nanosec * 1e-9; }

inline msg::Time wallTimeNow() {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  msg::Time t{};
  t.sec = static_cast<std::int32_t>(std::chrono::duration_cast<std::chrono::seconds>(now).count());
  t.nanosec = static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() % 1000000000);
  return t;
}

}  // namespace farsight::runtime

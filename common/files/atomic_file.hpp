#pragma once
// Durable whole-file writes for state that must survive a crash (map
// snapshots, the geometry service's lethal threshold, exports): a reader
// sees the old file or the new one, never half of either.
#include <string>
#include <string_view>

#include "common/core/result.hpp"

namespace farsight::files {

// Writes bytes to path atomically: temporary file in the same directory,
// fsync, rename over path, fsync of the directory. Errors name the path and
// the system error. Thread safe for distinct paths.
Status writeFileAtomic(const std::string& path, std::string_view bytes);

}  // namespace farsight::files

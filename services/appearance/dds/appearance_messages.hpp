#pragma once
// Messages -> the appearance core's frame input (frame_assembly.hpp), free
// functions without a participant. Stateless; thread safe.

#include <optional>
#include <string>
#include <vector>

#include "common/bus/messages.hpp"
#include "services/appearance/core/frame_assembly.hpp"

namespace farsight::appearance {

// The geometry classifier's cells: index, cost and H's eight features.
std::vector<SupervisionCell> supervisionCellsFromMsg(const msg::CellFeatures& m);

// Stereo's ground plane in base_link; none when the message says it is not valid.
std::optional<BaseGroundPlane> groundPlaneFromMsg(const msg::GroundPlane& m);

// The head a CellFeatures sample belongs to: its source is "<instance>:<head>"
// (a source without a colon is the head's name itself).
std::string headOfCellSource(const std::string& source);

}  // namespace farsight::appearance

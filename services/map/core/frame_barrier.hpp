#pragma once
// FrameBarrier: the map's inputs in lock-step (MapServiceConfig::frame_sources).
// An input is held by its frame's stamp until every listed source has
// delivered that stamp (with or without an input); then every frame up to
// that stamp is released, frame by frame, each frame's inputs in the order
// of the sources list whatever order they arrived in. The stereo layer's
// confidence ties and the appearance layer's overwrites of cells both heads
// see then do not depend on which message came first, so a stepped run
// repeats. A source that stopped (or never started) does not make it hold
// every input: beyond max_pending frames the oldest is released as it is.
// With no sources listed, every input is released at once and no frame
// completes (the map then publishes on a timer). Not thread safe.

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "services/map/core/cell_layers.hpp"

namespace farsight::map {

// A layer's input from one source: geometry cells or an appearance grid.
using LayerInput = std::variant<GeometryFrame, CostPatch>;

class FrameBarrier {
 public:
  struct Released {
    std::vector<std::pair<std::string, LayerInput>> inputs;  // source and input, to apply in this order
    bool completed = false;  // the delivered stamp's frame completed: publish at it
    // The oldest frame, released incomplete (over max_pending): its stamp
    // [s] and the listed sources that never delivered it.
    std::optional<std::pair<double, std::vector<std::string>>> given_up;
  };

  explicit FrameBarrier(std::vector<std::string> sources = {}, std::size_t max_pending = 50);

  // Counts `source` as delivered for stamp_s [s], with its input if any.
  Released deliver(const std::string& source, double stamp_s, std::optional<LayerInput> input);

  std::size_t pendingFrames() const { return pending_.size(); }

 private:
  struct PendingFrame {
    std::set<std::string> delivered;                          // sources, with or without an input
    std::vector<std::pair<std::string, LayerInput>> inputs;  // in arrival order
  };
  // Appends the frame's inputs to `out`, in sources_ order.
  void release(PendingFrame& frame, std::vector<std::pair<std::string, LayerInput>>& out) const;
  bool complete(const PendingFrame& frame) const;

  std::vector<std::string> sources_;
  std::size_t max_pending_;
  std::map<double, PendingFrame> pending_;  // by stamp
};

}  // namespace farsight::map

#include "services/map/core/frame_barrier.hpp"

#include <algorithm>

namespace farsight::map {

FrameBarrier::FrameBarrier(std::vector<std::string> sources, std::size_t max_pending)
    : sources_(std::move(sources)), max_pending_(max_pending) {}

FrameBarrier::Released FrameBarrier::deliver(const std::string& source, double stamp_s,
                                             std::optional<LayerInput> input) {
  Released out;
  if (sources_.empty()) {
    if (input) out.inputs.emplace_back(source, std::move(*input));
    return out;
  }
  auto frame = pending_.try_emplace(stamp_s).first;
  frame->second.delivered.insert(source);
  if (input) frame->second.inputs.emplace_back(source, std::move(*input));
  if (pending_.size() > max_pending_) {
    // A listed source has stopped (or never started): release what the
    // oldest frame holds rather than hold every input from now on.
    auto oldest = pending_.begin();
    std::vector<std::string> missing;
    for (const auto& s : sources_) {
      if (oldest->second.delivered.count(s) == 0) missing.push_back(s);
    }
    out.given_up.emplace(oldest->first, std::move(missing));
    release(oldest->second, out.inputs);
    const bool delivered_oldest = oldest == frame;
    pending_.erase(oldest);
    if (delivered_oldest) return out;  // the delivered frame itself was given up
  }
  if (!complete(frame->second)) return out;
  // Everything up to this stamp is done (a frame a source never delivered is
  // given up, but what it did deliver is released): frame by frame.
  const auto last = pending_.upper_bound(stamp_s);
  for (auto it = pending_.begin(); it != last; ++it) release(it->second, out.inputs);
  pending_.erase(pending_.begin(), last);
  out.completed = true;
  return out;
}

bool FrameBarrier::complete(const PendingFrame& frame) const {
  return std::all_of(sources_.begin(), sources_.end(),
                     [&](const std::string& s) { return frame.delivered.count(s) > 0; });
}

void FrameBarrier::release(PendingFrame& frame, std::vector<std::pair<std::string, LayerInput>>& out) const {
  const auto rank = [this](const std::string& s) {
    return std::find(sources_.begin(), sources_.end(), s) - sources_.begin();
  };
  std::stable_sort(frame.inputs.begin(), frame.inputs.end(),
                   [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
  for (auto& entry : frame.inputs) out.push_back(std::move(entry));
}

}  // namespace farsight::map

#include "services/appearance/core/pyramid/balanced_ring_buffers.hpp"

#include <algorithm>
#include <numeric>

namespace farsight::appearance::pyramid {

BalancedRingBuffers::BalancedRingBuffers(int feature_dim, int capacity_per_class)
    : dim_(std::max(1, feature_dim)), capacity_(std::max(1, capacity_per_class)) {
  for (auto& d : data_) d.resize(static_cast<std::size_t>(capacity_) * static_cast<std::size_t>(dim_));
}

void BalancedRingBuffers::push(bool obstacle, const float* features) {
  const int c = obstacle ? 1 : 0;
  std::copy(features, features + dim_, data_[c].data() + next_[c] * static_cast<std::size_t>(dim_));
  next_[c] = (next_[c] + 1) % static_cast<std::size_t>(capacity_);
  count_[c] = std::min<std::size_t>(count_[c] + 1, static_cast<std::size_t>(capacity_));
  ++pushed_[c];
}

const float* BalancedRingBuffers::sample(bool obstacle, int i) const {
  const int c = obstacle ? 1 : 0;
  const std::size_t cap = static_cast<std::size_t>(capacity_);
  const std::size_t oldest = count_[c] == cap ? next_[c] : 0;
  const std::size_t slot = (oldest + static_cast<std::size_t>(i)) % cap;
  return data_[c].data() + slot * static_cast<std::size_t>(dim_);
}

void BalancedRingBuffers::clear() {
  for (int c = 0; c < 2; ++c) {
    next_[c] = 0;
    count_[c] = 0;
  }
}

void BalancedRingBuffers::epochOrder(std::mt19937& rng, int max_samples, std::vector<Ref>& out) const {
  out.clear();
  if (count_[0] == 0 || count_[1] == 0) return;
  std::size_t per_class = std::max(count_[0], count_[1]);
  if (max_samples > 0) per_class = std::min(per_class, static_cast<std::size_t>(std::max(1, max_samples / 2)));
  out.reserve(2 * per_class);
  std::vector<int> idx;
  for (int c = 0; c < 2; ++c) {
    idx.resize(count_[c]);
    std::iota(idx.begin(), idx.end(), 0);
    std::shuffle(idx.begin(), idx.end(), rng);
    for (std::size_t i = 0; i < per_class; ++i) out.push_back({c == 1, idx[i % idx.size()]});
  }
  std::shuffle(out.begin(), out.end(), rng);
}

}  // namespace farsight::appearance::pyramid

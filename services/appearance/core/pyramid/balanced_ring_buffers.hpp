#pragma once
// N §IV-C: "the stereo-labelled points and the query-extracted points are
// stored in 2 large ring buffers, one for traversable points, and one for
// non-traversable points. On each frame, the classifier trains on all the
// data in both ring buffers" - short-term memory that also keeps training
// balanced. epochOrder() gives every sample of the larger buffer once and
// cycles the smaller one to the same count, so each epoch trains on a 1:1
// ratio whatever the scene holds. Not thread safe.
#include <cstdint>
#include <random>
#include <vector>

namespace farsight::appearance::pyramid {

class BalancedRingBuffers {
 public:
  BalancedRingBuffers(int feature_dim, int capacity_per_class);

  // Appends a sample to its class's buffer, overwriting that class's oldest
  // when full.
  void push(bool obstacle, const float* features);
  int size(bool obstacle) const { return static_cast<int>(count_[obstacle ? 1 : 0]); }
  int capacity() const { return capacity_; }
  int featureDim() const { return dim_; }
  std::uint64_t pushed(bool obstacle) const { return pushed_[obstacle ? 1 : 0]; }
  // Sample i (0 = oldest) of one class.
  const float* sample(bool obstacle, int i) const;
  void clear();

  struct Ref {
    bool obstacle;
    int index;
  };
  // One balanced epoch: n = max(size(false), size(true)) samples of each
  // class, interleaved, in a shuffled order; capped to max_samples total
  // (each class keeps half, drawn without bias). Empty if either class is
  // empty.
  void epochOrder(std::mt19937& rng, int max_samples, std::vector<Ref>& out) const;

 private:
  int dim_;
  int capacity_;
  std::vector<float> data_[2];
  std::size_t next_[2] = {0, 0};
  std::size_t count_[2] = {0, 0};
  std::uint64_t pushed_[2] = {0, 0};
};

}  // namespace farsight::appearance::pyramid

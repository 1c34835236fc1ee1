#pragma once
// IndexedHeap: a binary min-heap of vertex ids 0..n-1 with a key each, that
// can find, re-key and remove any member in O(log n) (the priority queue
// operations D* Lite needs: U.Insert, U.Update, U.Remove, U.Top). Ties on the
// key go to the smaller id, so the order is deterministic.
// Not thread safe.

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace farsight::planner {

// Lexicographic pair key, as D* Lite's [k1; k2] (integer path costs, grid_graph.hpp).
struct HeapKey {
  std::int64_t k1 = 0;
  std::int64_t k2 = 0;
  friend bool operator<(const HeapKey& a, const HeapKey& b) { return a.k1 < b.k1 || (a.k1 == b.k1 && a.k2 < b.k2); }
};

class IndexedHeap {
 public:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFu;

  // Empties the heap and sizes it for ids 0..n-1. O(n).
  void reset(std::size_t n) {
    items_.clear();
    position_.assign(n, kAbsent);
  }
  // Empties the heap in O(size).
  void clear() {
    for (const Item& item : items_) position_[item.id] = kAbsent;
    items_.clear();
  }

  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  bool contains(std::uint32_t id) const { return position_[id] != kAbsent; }
  std::uint32_t top() const { return items_.front().id; }
  const HeapKey& topKey() const { return items_.front().key; }

  // Inserts `id`, or changes its key if present.
  void push(std::uint32_t id, const HeapKey& key) {
    if (contains(id)) {
      update(id, key);
      return;
    }
    position_[id] = static_cast<std::uint32_t>(items_.size());
    items_.push_back({key, id});
    siftUp(items_.size() - 1);
  }
  void update(std::uint32_t id, const HeapKey& key) {
    assert(contains(id));
    const std::size_t i = position_[id];
    const bool smaller = less({key, id}, items_[i]);
    items_[i].key = key;
    if (smaller) siftUp(i);
    else siftDown(i);
  }
  void remove(std::uint32_t id) {
    assert(contains(id));
    const std::size_t i = position_[id];
    position_[id] = kAbsent;
    const Item last = items_.back();
    items_.pop_back();
    if (i == items_.size()) return;
    items_[i] = last;
    position_[last.id] = static_cast<std::uint32_t>(i);
    siftUp(i);
    siftDown(position_[last.id]);
  }
  std::uint32_t pop() {
    const std::uint32_t id = top();
    remove(id);
    return id;
  }

 private:
  struct Item {
    HeapKey key;
    std::uint32_t id;
  };
  static bool less(const Item& a, const Item& b) {
    if (a.key < b.key) return true;
    if (b.key < a.key) return false;
    return a.id < b.id;
  }
  void place(std::size_t i, const Item& item) {
    items_[i] = item;
    position_[item.id] = static_cast<std::uint32_t>(i);
  }
  void siftUp(std::size_t i) {
    const Item item = items_[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!less(item, items_[parent])) break;
      place(i, items_[parent]);
      i = parent;
    }
    place(i, item);
  }
  void siftDown(std::size_t i) {
    const Item item = items_[i];
    const std::size_t n = items_.size();
    for (;;) {
      std::size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && less(items_[child + 1], items_[child])) ++child;
      if (!less(items_[child], item)) break;
      place(i, items_[child]);
      i = child;
    }
    place(i, item);
  }

  std::vector<Item> items_;
  std::vector<std::uint32_t> position_;
};

}  // namespace farsight::planner

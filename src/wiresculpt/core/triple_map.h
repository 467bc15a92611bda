// A hash table from three 64-bit integers to a non-negative int, open addressing in flat arrays:
// no allocation per entry. Node-based std::unordered_map and _set spent a fifth of repair on
// million-face inputs in allocation alone; this is what welding (grid cells), the duplicate-face
// check (sorted corner triples) and the STL reader (corner coordinates' bits) index with.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace ws {

class TripleMap {
 public:
  using Key = std::array<std::int64_t, 3>;
  // Room for `expected` entries before the table first doubles (it stays at most half full).
  explicit TripleMap(std::size_t expected = 0) {
    std::size_t cap = 16;
    while (cap < 2 * expected + 2) cap <<= 1;
    keys_.resize(cap);
    values_.assign(cap, -1);
    mask_ = cap - 1;
  }
  std::size_t size() const { return size_; }
  // The value under `key`, or nullptr.
  int* find(const Key& key) {
    for (std::size_t h = slot(key);; h = (h + 1) & mask_) {
      if (values_[h] < 0) return nullptr;
      if (keys_[h] == key) return &values_[h];
    }
  }
  // The value under `key` and false, or `value` (>= 0) newly stored under it and true.
  std::pair<int*, bool> emplace(const Key& key, int value) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    std::size_t h = slot(key);
    for (; values_[h] >= 0; h = (h + 1) & mask_)
      if (keys_[h] == key) return {&values_[h], false};
    keys_[h] = key, values_[h] = value, ++size_;
    return {&values_[h], true};
  }

 private:
  std::size_t slot(const Key& key) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::int64_t x : key)
      h ^= static_cast<std::uint64_t>(x) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    return static_cast<std::size_t>(h) & mask_;
  }
  void grow() {
    std::vector<Key> keys = std::move(keys_);
    std::vector<int> values = std::move(values_);
    keys_.assign(2 * keys.size(), Key{});
    values_.assign(2 * keys.size(), -1);
    mask_ = keys_.size() - 1;
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (values[i] >= 0) {
        std::size_t h = slot(keys[i]);
        while (values_[h] >= 0) h = (h + 1) & mask_;
        keys_[h] = keys[i], values_[h] = values[i];
      }
  }
  std::vector<Key> keys_;
  std::vector<int> values_;
  std::size_t mask_ = 0, size_ = 0;
};

// The key of a point's coordinates for TripleMap: equal for equal coordinates (-0 and +0 are the
// same point), different otherwise.
inline TripleMap::Key coordinate_key(double x, double y, double z) {
  TripleMap::Key key;
  const double c[3] = {x, y, z};
  for (int k = 0; k < 3; ++k) {
    const double v = c[k] == 0.0 ? 0.0 : c[k];
    std::memcpy(&key[k], &v, sizeof v);
  }
  return key;
}

}  // namespace ws

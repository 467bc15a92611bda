// Disjoint sets over the integers 0 .. n-1 (union by index, path halving): the one union-find
// used by mesh components, vertex links and landmark grouping.
#pragma once

#include <numeric>
#include <vector>

namespace ws {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(static_cast<std::size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  int size() const { return static_cast<int>(parent_.size()); }

  // The representative of x's set: the smallest element of the set.
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }

  // Joins the sets of a and b; returns false when they were one set already.
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a < b) std::swap(a, b);
    parent_[a] = b;  // the smaller index stays the representative
    return true;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace ws

// Union-find over node ids 0 .. n-1 as a parent array (parent[i] == i for a
// root), shared by the separators' and generators' component searches.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace coverwalk {

// The root of i's set, halving the path on the way (amortised near-constant
// time with union by smaller index as the callers do).
inline int32_t FindSetRoot(std::vector<int32_t>& parent, int32_t i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    int32_t& p = parent[static_cast<std::size_t>(i)];
    p = parent[static_cast<std::size_t>(p)];
    i = p;
  }
  return i;
}

}  // namespace coverwalk

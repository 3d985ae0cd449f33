#pragma once
// FNV-1a over a string: the identity of a scene in a checkpoint, the name of a kept state.
// Stable across runs and builds (not std::hash).
#include <cstdint>
#include <string>

namespace interlock {

inline std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s)
    h = (h ^ c) * 1099511628211ull;
  return h;
}

} // namespace interlock

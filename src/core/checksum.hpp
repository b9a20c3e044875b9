// FNV-1a, 64 bits: a fast checksum that any flipped bit changes (checkpoints,
// cached packings). Not cryptographic: it guards against damage, not intent.
#pragma once

#include <cstdint>
#include <string_view>

namespace rockdem {

inline std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = 1469598103934665603ull) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace rockdem

// FNV-1a, 64 bit:  h_0 = 14695981039346656037,  h_{i+1} = (h_i xor byte_i) * 1099511628211 (mod 2^64).
// The identity of a text or a file's bytes (sweep grids, robot models): not a cryptographic hash,
// a change detector for inputs that a user edits.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace tubempc {

inline std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The 16 hexadecimal digits of h.
inline std::string fingerprint_hex(std::uint64_t h) {
  static constexpr char digits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[size_t(i)] = digits[h & 15u];
  return s;
}

}  // namespace tubempc

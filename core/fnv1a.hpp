// FNV-1a, 64 bits, over bytes, and its value as 16 lower-case hex digits:
// the content keys of the grid's fingerprints (eval/grid/fingerprint.hpp)
// and of the simulator's output (Simulator::output_key). A key, not a
// checksum against tampering. Internal (not installed).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace bfar {

class Fnv1a {
 public:
  void add(const void* bytes, std::size_t n) noexcept {
    const auto* p = static_cast<const unsigned char*>(bytes);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
  }
  void add(std::string_view text) noexcept { add(text.data(), text.size()); }
  std::uint64_t value() const noexcept { return h_; }
  /// The value as 16 hex digits, most significant first.
  std::string hex() const {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string out(16, '0');
    std::uint64_t h = h_;
    for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = kDigits[h & 0xf];
    return out;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;  // the offset basis
};

}  // namespace bfar

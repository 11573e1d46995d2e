#include "bfar/odometry/scan_faults.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <type_traits>

#include "bfar/core/vector_loops.hpp"

namespace bfar::odometry {

namespace {

// 64-bit FNV-1a over 8-byte words, then a final avalanche (splitmix64's):
// cheap next to detection and enough to tell two recorded sweeps apart.
// FNV-1a-style mixing over four independent lanes of 8 bytes (one dependent
// multiply chain per lane instead of one for the whole scan: this check runs
// on every scan and must cost a fraction of detection), finalised with
// splitmix64. Only compared with the previous scan's value in the same run.
struct Hash64 {
  static constexpr std::uint64_t kPrime = 0x100000001b3ull;
  std::uint64_t lane[4] = {0xcbf29ce484222325ull, 0x84222325cbf29ce4ull, 0x9e3779b97f4a7c15ull,
                           0xbf58476d1ce4e5b9ull};
  void add(std::uint64_t word) noexcept { lane[0] = (lane[0] ^ word) * kPrime; }
  BFAR_VECTOR_LOOPS void add_bytes(const unsigned char* p, std::size_t n) noexcept {
    std::size_t i = 0;
    for (; i + 32 <= n; i += 32) {
      for (int k = 0; k < 4; ++k) {
        std::uint64_t w;
        std::memcpy(&w, p + i + 8 * k, 8);
        lane[k] = (lane[k] ^ w) * kPrime;
      }
    }
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      add(w);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + i, n - i);
    add(tail ^ (static_cast<std::uint64_t>(n - i) << 56));
  }
  std::uint64_t value() const noexcept {
    std::uint64_t z = lane[0] ^ (lane[1] * 3) ^ (lane[2] * 5) ^ (lane[3] * 7);
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
};

// The number of 255s in a uint8 row. Most rows hold none, which the row's
// maximum (a reduction that vectorises) shows without counting.
BFAR_VECTOR_LOOPS std::size_t full_scale_cells(const std::uint8_t* row, std::size_t n) noexcept {
  std::uint8_t most = 0;
  for (std::size_t b = 0; b < n; ++b) most = std::max(most, row[b]);
  if (most < 255) return 0;
  return static_cast<std::size_t>(std::count(row, row + n, std::uint8_t{255}));
}

template <class Step>
bool out_of_order(std::size_t n, bool either_way, Step step) noexcept {
  std::size_t up = 0, down = 0;
  for (std::size_t a = 1; a < n; ++a) {
    const double d = step(a);
    up += d > 0.0;
    down += d < 0.0;
  }
  const std::size_t against = either_way && up < down ? up : down;
  return static_cast<double>(against) > kOutOfOrderFraction * static_cast<double>(n);
}

double wrapped(double d) noexcept {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  d = std::fmod(d, two_pi);
  if (d > std::numbers::pi) d -= two_pi;
  if (d <= -std::numbers::pi) d += two_pi;
  return d;
}

}  // namespace

std::vector<std::string_view> ScanFaults::list() const {
  std::vector<std::string_view> out;
  const auto add = [&](bool set, std::string_view name) {
    if (set) out.push_back(name);
  };
  add(blank, "blank");
  add(saturated, "saturated");
  add(invalid_azimuths, "invalid_azimuths");
  add(azimuth_order, "azimuth_order");
  add(duplicate, "duplicate");
  return out;
}

std::string ScanFaults::names() const {
  std::string s;
  for (const std::string_view name : list()) {
    if (!s.empty()) s += ',';
    s += name;
  }
  return s;
}

template <class T>
BFAR_VECTOR_LOOPS ScanFaults find_scan_faults(const ScanView<T>& scan,
                                               std::uint64_t& content_hash) noexcept {
  ScanFaults f;
  Hash64 hash;
  hash.add(scan.azimuths);
  hash.add(scan.bins);
  const std::size_t cells = scan.azimuths * scan.bins;
  std::size_t full = 0;
  bool blank = cells > 0;
  const T first = cells > 0 ? scan.row(0)[0] : T{};
  for (std::size_t a = 0; a < scan.azimuths; ++a) {
    const T* row = scan.row(a);
    hash.add_bytes(reinterpret_cast<const unsigned char*>(row), scan.bins * sizeof(T));
    // Stops at the first cell off the constant (== as the cell type compares,
    // so a NaN never equals it): in a recorded scan, within row 0.
    blank = blank && std::all_of(row, row + scan.bins, [first](T v) { return v == first; });
    if constexpr (std::is_same_v<T, std::uint8_t>) full += full_scale_cells(row, scan.bins);
  }
  content_hash = hash.value() | 1;  // never 0, which FrameFeatures keeps for "not hashed"
  f.blank = blank;
  f.saturated = cells > 0 && static_cast<double>(full) >=
                                 kSaturatedFraction * static_cast<double>(cells);
  std::size_t invalid = 0;
  for (const std::uint8_t v : scan.valid) invalid += v == 0;
  f.invalid_azimuths = scan.azimuths > 0 && static_cast<double>(invalid) >=
                                               kInvalidAzimuthFraction *
                                                   static_cast<double>(scan.azimuths);
  const auto& angles = scan.angles_rad;
  const auto& stamps = scan.timestamps_us;
  f.azimuth_order =
      out_of_order(angles.size(), true, [&](std::size_t a) { return wrapped(angles[a] - angles[a - 1]); }) ||
      out_of_order(stamps.size(), false,
                   [&](std::size_t a) { return static_cast<double>(stamps[a] - stamps[a - 1]); });
  return f;
}

template ScanFaults find_scan_faults(const ScanViewU8&, std::uint64_t&) noexcept;
template ScanFaults find_scan_faults(const ScanViewF32&, std::uint64_t&) noexcept;

}  // namespace bfar::odometry

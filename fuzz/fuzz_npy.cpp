// NumPy .npy files (io/npy.hpp): the array reader and the scan reader.
#include "bfar/io/npy.hpp"

#include <cmath>
#include <variant>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  bfar::fuzz::expect_only_documented_errors([&] {
    const bfar::io::NpyArray array = bfar::io::decode_npy(bytes, "fuzz.npy");
    const std::size_t cells = array.rows * array.cols;
    const bool u8 = array.dtype == bfar::io::NpyDType::u8;
    bfar::fuzz::require(u8 ? array.u8.size() == cells && array.f32.empty()
                           : array.f32.size() == cells && array.u8.empty(),
                        "the array's elements are not rows x cols of its dtype");
  });
  bfar::fuzz::expect_only_documented_errors([&] {
    const bfar::io::AnyScan scan = bfar::io::decode_npy_scan(bytes, "fuzz.npy", 0.0438);
    std::visit([](const auto& s) { bfar::fuzz::check_scan(s); }, scan);
    if (const auto* f = std::get_if<bfar::ScanF32>(&scan))
      for (const float v : f->data) bfar::fuzz::require(std::isfinite(v), "a non-finite scan value");
  });
  return 0;
}

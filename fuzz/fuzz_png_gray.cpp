// Whole 8-bit grayscale PNGs (io/png_gray.hpp: MulRan, RADIATE, Boreas-RT
// images) and the size read from their header alone.
#include "bfar/io/png_gray.hpp"

#include "fuzz_support.hpp"
#include "png_crc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes = bfar::fuzz::with_png_crcs({data, size});
  bfar::fuzz::expect_only_documented_errors([&] {
    const bfar::io::PngSize header = bfar::io::png_size_of(bytes, "fuzz.png");
    const bfar::io::GrayImage image = bfar::io::decode_gray_png(bytes, "fuzz.png");
    bfar::fuzz::require(image.width > 0 && image.height > 0, "an empty image decoded");
    bfar::fuzz::require(image.pixels.size() == image.width * image.height,
                        "pixels are not width x height");
    bfar::fuzz::require(header.width == image.width && header.height == image.height,
                        "the header's size differs from the decoded image's");
  });
  return 0;
}

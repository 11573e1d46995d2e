// Oxford Radar RobotCar polar PNGs (io/oxford_png.hpp): the whole input is the file.
#include "bfar/io/oxford_png.hpp"

#include "fuzz_support.hpp"
#include "png_crc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> png = bfar::fuzz::with_png_crcs({data, size});
  bfar::fuzz::expect_only_documented_errors([&] {
    const bfar::ScanU8 scan = bfar::io::decode_oxford_png(png, "fuzz.png");
    bfar::fuzz::check_scan(scan);
    for (const std::uint8_t v : scan.valid) bfar::fuzz::require(v <= 1, "valid flag not 0 or 1");
  });
  return 0;
}

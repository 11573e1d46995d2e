// One dataset scan decoded by its preset (io/dataset_scan.hpp): the first
// byte picks Oxford, Boreas (before and after its 2021 upgrade), Boreas-RT
// (chirp flag byte), MulRan or RADIATE; the rest is the PNG file.
#include "bfar/io/dataset_scan.hpp"

#include "fuzz_support.hpp"
#include "png_crc.hpp"

namespace {

bfar::io::DatasetPreset preset_for(std::uint8_t selector) {
  using namespace bfar::io;
  switch (selector % 6) {
    case 0:
      return oxford_preset();
    case 1:
      return boreas_preset(kBoreasUpgradeUnixTime - 1);
    case 2:
      return boreas_preset(kBoreasUpgradeUnixTime);
    case 3:
      return boreas_rt_preset();
    case 4:
      return mulran_preset();
    default:
      return radiate_preset();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bfar::fuzz::Selected input = bfar::fuzz::select(data, size);
  const std::vector<std::uint8_t> content = bfar::fuzz::with_png_crcs(input.bytes);
  const bfar::io::DatasetPreset preset = preset_for(input.selector);
  bfar::fuzz::expect_only_documented_errors([&] {
    const bfar::io::DatasetScan out =
        bfar::io::decode_dataset_png(content, "fuzz.png", preset, 1547131046353776);
    bfar::fuzz::check_scan(out.scan);
    bfar::fuzz::require(out.chirp.empty() || out.chirp.size() == out.scan.azimuths,
                        "chirp is neither empty nor one per azimuth");
  });
  return 0;
}

// One scan of either generic format (io/scan_file.hpp): the first byte picks
// the format (automatic, Oxford, npy) and whether a bin count is expected.
#include "bfar/io/scan_file.hpp"

#include <variant>

#include "fuzz_support.hpp"
#include "png_crc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bfar::fuzz::Selected input = bfar::fuzz::select(data, size);
  const std::vector<std::uint8_t> content = bfar::fuzz::with_png_crcs(input.bytes);
  bfar::io::ScanReadOptions options;
  options.format = input.selector % 3 == 0   ? bfar::io::ScanFormat::automatic
                   : input.selector % 3 == 1 ? bfar::io::ScanFormat::oxford
                                       : bfar::io::ScanFormat::npy;
  if ((input.selector & 0x80) != 0) options.expected_bins = input.selector & 0x0f;
  bfar::fuzz::expect_only_documented_errors([&] {
    const bfar::io::AnyScan scan = bfar::io::decode_scan(content, "fuzz.scan", options);
    std::visit([](const auto& s) { bfar::fuzz::check_scan(s); }, scan);
    if (options.expected_bins)
      std::visit([&](const auto& s) { bfar::fuzz::require(s.bins == *options.expected_bins,
                                                          "expected_bins not enforced"); },
                 scan);
  });
  return 0;
}
